// The promotion record: hashes, its JSON, where it lives, matching (promotion.hpp).
#include "zimp/deploy/promotion.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "zimp/common/config_files.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"
#include "zimp/common/sha256.hpp"

namespace zimp::deploy {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "zimp-promotion-record";
constexpr int kVersion = 1;

std::string normalized(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

FileHash hash_file(const std::string& path) { return {normalized(path), sha256_file(path)}; }

nlohmann::json to_json(const FileHash& f) { return {{"path", f.path}, {"sha256", f.sha256}}; }

nlohmann::json to_json(const std::vector<FileHash>& files) {
  nlohmann::json a = nlohmann::json::array();
  for (const FileHash& f : files) a.push_back(to_json(f));
  return a;
}

// Typed reads that name the record file and the field.
const nlohmann::json& field(const nlohmann::json& j, const std::string& key, const std::string& where,
                            const std::string& source) {
  if (!j.is_object() || !j.contains(key)) throw InputError(source + ": " + where + key + ": missing (not a promotion record?)");
  return j.at(key);
}

std::string text(const nlohmann::json& j, const std::string& key, const std::string& where, const std::string& source) {
  const nlohmann::json& v = field(j, key, where, source);
  if (!v.is_string()) throw InputError(source + ": " + where + key + ": expected a string");
  return v.get<std::string>();
}

bool flag(const nlohmann::json& j, const std::string& key, const std::string& where, const std::string& source) {
  const nlohmann::json& v = field(j, key, where, source);
  if (!v.is_boolean()) throw InputError(source + ": " + where + key + ": expected true or false");
  return v.get<bool>();
}

FileHash file_from_json(const nlohmann::json& j, const std::string& where, const std::string& source) {
  FileHash f{text(j, "path", where, source), text(j, "sha256", where, source)};
  if (f.sha256.size() != 64) throw InputError(source + ": " + where + "sha256: expected 64 hex digits");
  return f;
}

std::vector<FileHash> files_from_json(const nlohmann::json& j, const std::string& key, const std::string& source) {
  const nlohmann::json& a = field(j, key, "", source);
  if (!a.is_array()) throw InputError(source + ": " + key + ": expected a list");
  std::vector<FileHash> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(file_from_json(a[i], key + "[" + std::to_string(i) + "].", source));
  return out;
}

std::string shell_quoted(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string("/._-+=:,@%").find(c) != std::string::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::vector<FileHash> files_named_by(const std::string& config_path) {
  std::vector<FileHash> out;
  for (const std::string& p : config_files_named_by(config_path)) out.push_back(hash_file(p));  // sorted
  return out;
}

PromotionSubject hash_subject(const std::string& binary, const std::string& config) {
  const std::optional<std::string> bin = find_program(binary);
  std::error_code ec;
  if (!bin || !fs::is_regular_file(*bin, ec)) throw InputError(binary + ": not an executable file");
  if (!fs::is_regular_file(config, ec)) throw InputError(config + ": cannot read (no such file)");
  PromotionSubject s;
  s.binary = hash_file(*bin);
  s.config = hash_file(config);
  s.config_files = files_named_by(config);
  return s;
}

std::vector<FileHash> hash_tree(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {hash_file(path)};
  if (!fs::is_directory(path, ec)) throw InputError(path + ": no such file or folder");
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(path)) {
    if (e.is_regular_file()) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<FileHash> out;
  for (const std::string& f : files) out.push_back(hash_file(f));
  return out;
}

nlohmann::json PromotionRecord::to_json() const {
  nlohmann::json verdict_list = nlohmann::json::array();
  for (const Verdict& v : verdicts) verdict_list.push_back({{"name", v.name}, {"pass", v.pass}, {"detail", v.detail}});
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"passed", passed},
                      {"created_utc", created_utc},
                      {"controller", deploy::to_json(subject.binary)},
                      {"config", deploy::to_json(subject.config)},
                      {"config_files", deploy::to_json(subject.config_files)},
                      {"datasets", deploy::to_json(datasets)},
                      {"verdicts", verdict_list}};
  for (const auto& [k, v] : extra.items()) {
    if (!j.contains(k)) j[k] = v;
  }
  return j;
}

PromotionRecord record_from_json(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object() || doc.value("format", "") != kFormat) {
    throw InputError(source + ": format: not \"" + std::string(kFormat) + "\" (not a promotion record)");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() != kVersion) {
    throw InputError(source + ": version: expected " + std::to_string(kVersion));
  }
  PromotionRecord r;
  r.passed = flag(doc, "passed", "", source);
  r.created_utc = text(doc, "created_utc", "", source);
  r.subject.binary = file_from_json(field(doc, "controller", "", source), "controller.", source);
  r.subject.config = file_from_json(field(doc, "config", "", source), "config.", source);
  r.subject.config_files = files_from_json(doc, "config_files", source);
  r.datasets = files_from_json(doc, "datasets", source);
  const nlohmann::json& vs = field(doc, "verdicts", "", source);
  if (!vs.is_array()) throw InputError(source + ": verdicts: expected a list");
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string where = "verdicts[" + std::to_string(i) + "].";
    r.verdicts.push_back({text(vs[i], "name", where, source), flag(vs[i], "pass", where, source), text(vs[i], "detail", where, source)});
  }
  // A record that says it passed must show it: every verdict passed, at least one.
  const bool all = !r.verdicts.empty() && std::all_of(r.verdicts.begin(), r.verdicts.end(), [](const Verdict& v) { return v.pass; });
  if (r.passed && !all) throw InputError(source + ": passed: true, but not every verdict passed");
  for (const auto& [k, v] : doc.items()) {
    static const std::set<std::string> known = {"format", "version", "passed", "created_utc", "controller",
                                                "config", "config_files", "datasets", "verdicts"};
    if (!known.count(k)) r.extra[k] = v;
  }
  return r;
}

std::string default_records_dir() {
  if (const char* x = std::getenv("XDG_DATA_HOME"); x != nullptr && *x == '/') return std::string(x) + "/zimp/promotions";
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') return std::string(h) + "/.local/share/zimp/promotions";
  throw InputError("zimp: neither XDG_DATA_HOME nor HOME is set: give --records DIR");
}

std::string record_path(const std::string& records_dir, const PromotionSubject& subject) {
  return (fs::path(records_dir) / (subject.binary.sha256.substr(0, 16) + "-" + subject.config.sha256.substr(0, 16) + ".json"))
      .string();
}

void write_record(const std::string& records_dir, const PromotionRecord& record) {
  make_directories(records_dir);
  write_text_file(record_path(records_dir, record.subject), record.to_json().dump(2) + "\n");
}

PromotionRecord read_record(const std::string& path) {
  const std::string what = " (a corrupt promotion record: delete it and run zimp promote again)";
  try {
    return record_from_json(parse_json(read_text_file(path), path), path);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + what);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what() + what);
  }
}

RecordMatch match_record(const std::string& records_dir, const PromotionSubject& subject) {
  RecordMatch m;
  m.record = record_path(records_dir, subject);
  std::error_code ec;
  if (!fs::exists(m.record, ec)) {
    m.status = MatchStatus::NoRecord;
    m.reason = "no promotion record of this controller build (sha256 " + subject.binary.sha256.substr(0, 12) +
               ") with this config (sha256 " + subject.config.sha256.substr(0, 12) + ") in " + records_dir;
    return m;
  }
  const PromotionRecord r = read_record(m.record);
  if (r.subject.binary.sha256 != subject.binary.sha256 || r.subject.config.sha256 != subject.config.sha256) {
    throw InputError(m.record + ": its hashes are not the ones its name says (a corrupt promotion record: delete it and run "
                     "zimp promote again)");
  }
  std::map<std::string, std::string> then, now;
  for (const FileHash& f : r.subject.config_files) then[f.path] = f.sha256;
  for (const FileHash& f : subject.config_files) now[f.path] = f.sha256;
  for (const auto& [path, sha] : now) {
    const auto it = then.find(path);
    if (it == then.end() || it->second != sha) {
      m.status = MatchStatus::FilesChanged;
      m.reason = path + (it == then.end() ? ": named by the config now, not when it was promoted" : ": changed since its promotion") +
                 " (" + m.record + ")";
      return m;
    }
  }
  for (const auto& [path, sha] : then) {
    if (!now.count(path)) {
      m.status = MatchStatus::FilesChanged;
      m.reason = path + ": named by the config when it was promoted, not now (" + m.record + ")";
      return m;
    }
  }
  if (!r.passed) {
    std::string failed;
    for (const Verdict& v : r.verdicts) {
      if (!v.pass) failed += (failed.empty() ? "" : ", ") + v.name;
    }
    m.status = MatchStatus::Failed;
    m.reason = "its promotion on " + r.created_utc + " failed (" + (failed.empty() ? "no checks ran" : failed) + "; " + m.record + ")";
    return m;
  }
  m.status = MatchStatus::Passed;
  m.reason = "promoted " + r.created_utc + " (" + m.record + ")";
  return m;
}

std::string promote_command(const std::string& binary, const std::string& config, const std::string& records_dir) {
  return "zimp promote --controller " + shell_quoted(binary) + " --config " + shell_quoted(config) + " --records " +
         shell_quoted(records_dir);
}

}  // namespace zimp::deploy
