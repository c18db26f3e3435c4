#pragma once
// The promotion record (README.md "Promotion"): what `zimp promote` proved of one controller
// build and config, and how `zimp live` finds a record that matches what it is about to run.
// No process runs here: hashing, the record's JSON, where records live, matching.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace zimp::deploy {

struct FileHash {
  std::string path;    // absolute, normalized
  std::string sha256;  // lower-case hex of the file's bytes
};

// What a record is about: the controller binary, its config and every file the config names
// (the robot and gait files, and what they name in turn).
struct PromotionSubject {
  FileHash binary;
  FileHash config;
  std::vector<FileHash> config_files;  // sorted by path
};

// The files a YAML config names: every string value that is the path of an existing file
// relative to the config's folder (or absolute), and the YAML files among them walked the same
// way; sorted by path, each once, the config itself left out. InputError naming a bad file.
std::vector<FileHash> files_named_by(const std::string& config_path);

// Hashes the binary (resolved on PATH when it has no '/'), the config and the files it names.
// InputError "PATH: cannot read ..." (or "not an executable file") for bad input.
PromotionSubject hash_subject(const std::string& binary, const std::string& config);

// Every regular file under `path` (or `path` itself), sorted, hashed.
std::vector<FileHash> hash_tree(const std::string& path);

struct Verdict {
  std::string name;    // "replay_suite", "campaign/<run id>"
  bool pass = false;
  std::string detail;  // one line: what was run and what it found
};

struct PromotionRecord {
  PromotionSubject subject;
  std::vector<FileHash> datasets;  // the golden suite's files, the campaign file, its scenario
  std::vector<Verdict> verdicts;
  bool passed = false;             // every verdict passed (and there is at least one)
  std::string created_utc;         // the record's own clock, metadata only ("2026-12-16T21:40:00Z")
  nlohmann::json extra = nlohmann::json::object();  // commands run, work folder, builds: metadata

  nlohmann::json to_json() const;
};

// Parses a record; InputError "SOURCE: ..." naming the field for a corrupt or foreign file.
PromotionRecord record_from_json(const nlohmann::json& doc, const std::string& source);

// $XDG_DATA_HOME/zimp/promotions, else $HOME/.local/share/zimp/promotions.
std::string default_records_dir();
// RECORDS/<binary sha256 16>-<config sha256 16>.json: one record per build and config, the
// latest promotion's.
std::string record_path(const std::string& records_dir, const PromotionSubject& subject);
void write_record(const std::string& records_dir, const PromotionRecord& record);
// InputError "PATH: ..." when the file is not a promotion record (malformed JSON, missing field).
PromotionRecord read_record(const std::string& path);

enum class MatchStatus {
  Passed,        // a passing record with these exact hashes
  NoRecord,      // never promoted (this binary and config)
  Failed,        // promoted, and a check failed
  FilesChanged,  // a file the config names changed (or is new, or gone) since the promotion
};

struct RecordMatch {
  MatchStatus status = MatchStatus::NoRecord;
  std::string record;  // the record file looked at
  std::string reason;  // one line
};

// Looks for the record of `subject` in `records_dir` and compares every hash. Throws InputError
// (through read_record) for a corrupt record file.
RecordMatch match_record(const std::string& records_dir, const PromotionSubject& subject);

// The command that promotes them, quoted for a shell: "zimp promote --controller B --config C --records D".
std::string promote_command(const std::string& binary, const std::string& config, const std::string& records_dir);

}  // namespace zimp::deploy
