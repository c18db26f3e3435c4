#pragma once
// What every `zimp` verb shares: the exit-code contract and small I/O helpers.
// Exit codes (DESIGN.md): 0 ok, 1 a check or comparison failed, 2 bad input or usage.
// Verbs throw InputError for bad input; main prints its one line and exits 2.

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace zimp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

// One line naming the file, channel or field at fault: "state.json: feet[2]: expected 3 numbers".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The exit code a verb's callback sets; main returns it. Verbs register with
//   sub->callback([&result, opts] { result.code = run_x(*opts); });
struct VerbResult {
  int code = kExitOk;
};

// Whole file as text; InputError "PATH: cannot read (reason)" otherwise.
std::string read_text_file(const std::string& path);
// Parses JSON text; InputError "SOURCE: malformed JSON at byte N" otherwise.
nlohmann::json parse_json(const std::string& text, const std::string& source);
// Writes text atomically (temp file + rename) so a crash never leaves half a file.
void write_text_file(const std::string& path, const std::string& text);
void make_directories(const std::string& path);

// The repository's datasets/configs folder: $ZIMP_CONFIG_DIR, else found from the binary's
// location (build tree or install), else ./datasets/configs.
std::string default_config_dir();

// Prints a JSON document on stdout (the --json contract: one document, nothing else on stdout).
void print_json(const nlohmann::json& doc);

}  // namespace zimp::cli
