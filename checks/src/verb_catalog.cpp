// zimp catalog DIR [--db FILE] [--no-check] [--query SQL] [--json]
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>

#include "verbs_internal.hpp"
#include "zimp/checks/catalog.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::checks {
namespace {

struct CatalogVerbOptions {
  std::string dir;
  std::string db;
  bool no_check = false;
  std::string query;
  bool json = false;
};

constexpr const char* kDefaultQuery =
    "SELECT path, scenario, controller, regime, payload_kg, terrain, pass, violation_percent, min_margin_m, fell, error "
    "FROM sessions ORDER BY path";

void print_rows(const nlohmann::ordered_json& rows) {
  if (rows.empty()) {
    std::cout << "(no rows)\n";
    return;
  }
  std::vector<std::string> cols;
  for (auto it = rows[0].begin(); it != rows[0].end(); ++it) cols.push_back(it.key());
  auto cell = [](const nlohmann::ordered_json& v) {
    if (v.is_null()) return std::string("-");
    if (v.is_string()) return v.get<std::string>();
    std::ostringstream s;
    s << std::setprecision(4) << (v.is_number_float() ? v.get<double>() : static_cast<double>(v.get<long long>()));
    return s.str();
  };
  std::vector<std::size_t> width(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    width[c] = cols[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], cell(r[cols[c]]).size());
  }
  for (std::size_t c = 0; c < cols.size(); ++c) std::cout << std::left << std::setw(static_cast<int>(width[c] + 2)) << cols[c];
  std::cout << "\n";
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < cols.size(); ++c) std::cout << std::left << std::setw(static_cast<int>(width[c] + 2)) << cell(r[cols[c]]);
    std::cout << "\n";
  }
}

int run_catalog(const CatalogVerbOptions& o) {
  CatalogOptions co;
  co.dir = o.dir;
  co.db_path = o.db;
  co.config_dir = default_config_dir();
  co.check = !o.no_check;
  const CatalogUpdate u = update_catalog(co);
  const nlohmann::ordered_json rows = query_catalog(u.db_path, o.query.empty() ? kDefaultQuery : o.query);
  if (o.json) {
    print_json({{"db", u.db_path},
                     {"logs", u.logs},
                     {"indexed", u.indexed},
                     {"unchanged", u.unchanged},
                     {"unreadable", u.unreadable},
                     {"rows", nlohmann::json::parse(rows.dump())}});
  } else {
    std::cout << u.db_path << ": " << u.logs << " logs (" << u.indexed << " indexed, " << u.unchanged << " unchanged, "
              << u.unreadable << " unreadable)\n";
    print_rows(rows);
  }
  return kExitOk;
}

}  // namespace

void register_catalog(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CatalogVerbOptions>();
  CLI::App* sub = app.add_subcommand("catalog", "SQLite index of the session logs under a folder: what each was and its verdict");
  sub->add_option("dir", o->dir, "folder of session logs (searched recursively)")->required();
  sub->add_option("--db", o->db, "catalog file (default DIR/catalog.sqlite)");
  sub->add_flag("--no-check", o->no_check, "do not check logs that have no verdict.json beside them");
  sub->add_option("--query", o->query, "SQL over the `sessions` table (default: a listing)");
  sub->add_flag("--json", o->json, "print one JSON document");
  sub->callback([o, &exit_code] { exit_code = run_catalog(*o); });
}

}  // namespace zimp::checks
