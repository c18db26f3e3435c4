// zimp log export LOG --csv --channel NAME [--out FILE]: one channel's decoded fields as CSV.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <unordered_map>

#include "verbs_internal.hpp"
#include "zimp/lcm_schema.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/zimp_message.hpp"
#include "zimp/common/error.hpp"

namespace zimp::recorder {
namespace {

struct ExportOptions {
  std::string path, channel, out;
  bool csv = false;
};

std::string csv_cell(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

int run_export(const ExportOptions& opt) {
  if (!opt.csv) throw zimp::InputError("export: --csv is the one format (say --csv)");
  std::ofstream file;
  if (!opt.out.empty()) {
    file.open(opt.out, std::ios::trunc);
    if (!file) throw zimp::InputError(opt.out + ": cannot write");
  }
  std::ostream& os = opt.out.empty() ? std::cout : file;
  LogReader reader(opt.path);
  std::vector<std::string> header;
  std::unordered_map<std::string, std::size_t> column;
  std::uint64_t rows = 0, left_out = 0, undecodable = 0;
  std::vector<std::string> row;
  while (const LogEvent* ev = reader.next()) {
    if (ev->channel != opt.channel) continue;
    const auto stamp = zimp_stamp(ev->data, ev->size);
    if (!stamp) throw zimp::InputError(opt.path + ": " + opt.channel + ": not a zimp type, cannot decode");
    std::vector<std::pair<std::string, std::string>> fields;
    try {
      fields = zimp_schemas().decode(stamp->type_name, ev->data, ev->size);
    } catch (const std::runtime_error&) {
      ++undecodable;
      continue;
    }
    if (header.empty()) {  // columns from the first message; variable-length arrays may vary later
      header.push_back("timestamp_us");
      for (const auto& f : fields) header.push_back(f.first);
      for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
      for (std::size_t i = 0; i < header.size(); ++i) os << (i ? "," : "") << csv_cell(header[i]);
      os << "\n";
    }
    row.assign(header.size(), "");
    row[0] = std::to_string(ev->timestamp_us);
    for (auto& [name, value] : fields) {
      const auto it = column.find(name);
      if (it == column.end()) {
        ++left_out;
      } else {
        row[it->second] = std::move(value);
      }
    }
    for (std::size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << csv_cell(row[i]);
    os << "\n";
    ++rows;
  }
  os.flush();
  if (rows == 0 && undecodable == 0) throw zimp::InputError(opt.path + ": " + opt.channel + ": no messages on this channel");
  std::cerr << "zimp log export: " << rows << " rows of " << opt.channel;
  if (left_out) std::cerr << ", " << left_out << " values outside the first message's columns left out";
  if (undecodable) std::cerr << ", " << undecodable << " messages that do not decode skipped";
  if (reader.damaged_bytes()) std::cerr << ", " << reader.damaged_bytes() << " damaged bytes skipped";
  std::cerr << "\n";
  return zimp::kExitOk;
}

}  // namespace

void register_export_verb(CLI::App& log, int& exit_code) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* sub = log.add_subcommand("export", "one channel's decoded fields as CSV (for plotting elsewhere)");
  sub->add_option("LOG", opt->path, "LCM log")->required();
  sub->add_flag("--csv", opt->csv, "CSV: timestamp_us, then one column per field (q[0], inputs[0].seq, ...)");
  sub->add_option("--channel", opt->channel, "channel to export")->required();
  sub->add_option("--out,-o", opt->out, "CSV file (default: stdout)");
  sub->callback([opt, &exit_code] { exit_code = run_export(*opt); });
}

}  // namespace zimp::recorder
