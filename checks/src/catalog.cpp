#include "zimp/checks/catalog.hpp"

#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "zimp/checks/log_check.hpp"
#include "zimp/checks/log_events.hpp"
#include "zimp/safe_decode.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/core/config.hpp"

namespace zimp::checks {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS sessions (
  path TEXT PRIMARY KEY,       -- relative to the catalogued folder
  bytes INTEGER, mtime INTEGER,
  session_id TEXT, source TEXT, robot TEXT, scenario TEXT,
  controller TEXT, regime TEXT, payload_kg REAL, terrain TEXT, gait TEXT, forward_speed REAL,
  duration_s REAL, pass INTEGER, violation_percent REAL, min_margin_m REAL, mean_margin_m REAL,
  rms_pitch_deg REAL, rms_roll_deg REAL, grf_effort_n REAL, fell INTEGER,
  verdict TEXT,                -- the check's JSON
  error TEXT                   -- why the log could not be read or checked, NULL when it was
);)sql";

struct Db {
  sqlite3* db = nullptr;
  std::string path;
  ~Db() { sqlite3_close(db); }
  void exec(const std::string& sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(path + ": " + msg);
    }
  }
};

std::unique_ptr<Db> open_db(const std::string& path, bool create) {
  auto d = std::make_unique<Db>();
  d->path = path;
  const int flags = create ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &d->db, flags, nullptr) != SQLITE_OK) {
    throw InputError(path + ": cannot open the catalog (" + std::string(sqlite3_errmsg(d->db)) + ")");
  }
  return d;
}

// The scenario's parameters as sim/'s schema names them (empty when absent).
struct ScenarioFacts {
  std::string controller = "", regime = "", terrain = "", gait = "";
  double payload = NAN, speed = NAN;
};
ScenarioFacts scenario_facts(const std::string& text) {
  ScenarioFacts f;
  if (text.empty()) return f;
  try {
    const ConfigReader root(text, "scenario");
    if (!root.has("scenario")) return f;
    const ConfigReader s = root.child("scenario");
    f.controller = fs::path(s.text_or("controller", "")).stem().string();
    f.regime = s.text_or("regime", "");
    f.gait = fs::path(s.text_or("gait", "")).stem().string();
    if (s.has("payload")) f.payload = s.number("payload");
    f.speed = s.number_or("forward_speed", NAN);
    if (s.has("terrain")) f.terrain = s.child("terrain").text_or("type", "");
  } catch (const std::exception&) {
  }
  return f;
}

void bind_text(sqlite3_stmt* st, int i, const std::string& v) {
  if (v.empty()) {
    sqlite3_bind_null(st, i);
  } else {
    sqlite3_bind_text(st, i, v.c_str(), -1, SQLITE_TRANSIENT);
  }
}
void bind_real(sqlite3_stmt* st, int i, const nlohmann::json& v) {
  if (v.is_number()) {
    sqlite3_bind_double(st, i, v.get<double>());
  } else if (v.is_boolean()) {
    sqlite3_bind_int(st, i, v.get<bool>());
  } else {
    sqlite3_bind_null(st, i);
  }
}

}  // namespace

CatalogUpdate update_catalog(const CatalogOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec)) throw InputError(o.dir + ": not a folder");
  CatalogUpdate u;
  u.db_path = o.db_path.empty() ? (fs::path(o.dir) / "catalog.sqlite").string() : o.db_path;
  const auto db = open_db(u.db_path, true);
  db->exec(kSchema);
  db->exec("BEGIN");

  sqlite3_stmt* known = nullptr;
  sqlite3_prepare_v2(db->db, "SELECT bytes, mtime FROM sessions WHERE path = ?", -1, &known, nullptr);
  sqlite3_stmt* put = nullptr;
  sqlite3_prepare_v2(db->db,
                     "INSERT OR REPLACE INTO sessions VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)", -1, &put, nullptr);
  for (const auto& entry : fs::recursive_directory_iterator(o.dir, fs::directory_options::skip_permission_denied, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || !(name.ends_with(".lcmlog") || name.ends_with(".lcmlog.zst"))) continue;
    ++u.logs;
    const std::string rel = fs::relative(entry.path(), o.dir).string();
    const auto bytes = static_cast<sqlite3_int64>(entry.file_size());
    const auto mtime = static_cast<sqlite3_int64>(entry.last_write_time().time_since_epoch().count());
    sqlite3_reset(known);
    sqlite3_bind_text(known, 1, rel.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(known) == SQLITE_ROW && sqlite3_column_int64(known, 0) == bytes && sqlite3_column_int64(known, 1) == mtime) {
      ++u.unchanged;
      continue;
    }
    ++u.indexed;
    // The verdict: a campaign's verdict.json beside the log, else a fresh check.
    nlohmann::json verdict;
    SessionInfo info;
    std::string error;
    const fs::path beside = entry.path().parent_path() / "verdict.json";
    try {
      LogCheckOptions lo;
      lo.log_path = entry.path().string();
      lo.config_dir = o.config_dir;
      if (fs::exists(entry.path().parent_path() / "scenario.yaml")) lo.scenario_path = (entry.path().parent_path() / "scenario.yaml").string();
      if (fs::exists(beside) || !o.check) {
        // Only the session header is needed.
        session_t s;
        for_each_log_event(lo.log_path, [&](const RawEvent& e) {
          if (e.channel == channel::kSession && safe_decode(e.data, static_cast<std::size_t>(e.size), s)) {
            info.session_id = s.session_id;
            info.scenario = s.scenario;
            info.source = s.source == session_t::SOURCE_SIM ? "sim" : s.source == session_t::SOURCE_HARDWARE ? "hardware" : "other";
            for (const config_file_t& c : s.configs) {
              if (c.text.find("scenario:") != std::string::npos) info.scenario_text = c.text;
            }
          }
          return false;  // ZIMP_SESSION is the first event
        });
        if (fs::exists(beside)) verdict = nlohmann::json::parse(read_text_file(beside.string()));
        if (lo.scenario_path) info.scenario_text = read_text_file(*lo.scenario_path);
      } else {
        const LogCheckResult r = check_log(lo);
        verdict = to_json(r.verdict);
        info = r.session;
      }
    } catch (const std::exception& e) {
      error = e.what();
      ++u.unreadable;
    }
    const ScenarioFacts f = scenario_facts(info.scenario_text);
    const nlohmann::json m = verdict.is_object() ? verdict.value("metrics", nlohmann::json::object()) : nlohmann::json::object();
    auto metric = [&m](const char* k) { return m.contains(k) ? m[k] : nlohmann::json(nullptr); };
    sqlite3_reset(put);
    int i = 1;
    sqlite3_bind_text(put, i++, rel.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(put, i++, bytes);
    sqlite3_bind_int64(put, i++, mtime);
    bind_text(put, i++, info.session_id);
    bind_text(put, i++, info.source);
    bind_text(put, i++, "aliengo");
    bind_text(put, i++, info.scenario);
    bind_text(put, i++, f.controller);
    bind_text(put, i++, f.regime);
    bind_real(put, i++, std::isfinite(f.payload) ? nlohmann::json(f.payload) : nlohmann::json(nullptr));
    bind_text(put, i++, f.terrain);
    bind_text(put, i++, f.gait);
    bind_real(put, i++, std::isfinite(f.speed) ? nlohmann::json(f.speed) : nlohmann::json(nullptr));
    bind_real(put, i++, metric("duration_s"));
    bind_real(put, i++, verdict.is_object() && verdict.contains("pass") ? verdict["pass"] : nlohmann::json(nullptr));
    for (const char* k : {"violation_percent", "min_margin_m", "mean_margin_m", "rms_pitch_deg", "rms_roll_deg", "grf_effort_n", "fell"}) {
      bind_real(put, i++, metric(k));
    }
    bind_text(put, i++, verdict.is_null() ? "" : verdict.dump());
    bind_text(put, i++, error);
    if (sqlite3_step(put) != SQLITE_DONE) throw InputError(u.db_path + ": " + sqlite3_errmsg(db->db));
  }
  sqlite3_finalize(known);
  sqlite3_finalize(put);
  db->exec("COMMIT");
  return u;
}

nlohmann::ordered_json query_catalog(const std::string& db_path, const std::string& sql) {
  if (!fs::exists(db_path)) throw InputError(db_path + ": no catalog (run zimp catalog DIR first)");
  const auto db = open_db(db_path, false);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db->db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    throw InputError(db_path + ": query: " + sqlite3_errmsg(db->db));
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const std::string name = sqlite3_column_name(st, c);
      switch (sqlite3_column_type(st, c)) {
        case SQLITE_INTEGER: row[name] = sqlite3_column_int64(st, c); break;
        case SQLITE_FLOAT: row[name] = sqlite3_column_double(st, c); break;
        case SQLITE_NULL: row[name] = nullptr; break;
        default: row[name] = reinterpret_cast<const char*>(sqlite3_column_text(st, c));
      }
    }
    rows.push_back(row);
  }
  const std::string err = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db->db);
  sqlite3_finalize(st);
  if (!err.empty()) throw InputError(db_path + ": query: " + err);
  return rows;
}

}  // namespace zimp::checks
