#pragma once
// The bad-input error and the exit codes every binary shares (DESIGN.md): 0 ok, 1 a check, a
// comparison or a run failed, 2 bad input or usage, with one line on stderr naming the file,
// channel or field at fault.

#include <exception>
#include <functional>
#include <stdexcept>
#include <string>

namespace zimp {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

// One line naming the file, channel or field at fault: "state.json: feet[2]: expected 3 numbers".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The one translation of an exception into an exit code. Bad input (InputError, core's
// ConfigError): "PROGRAM: what" on stderr, 2. Anything else: "PROGRAM: what", 1.
int report_error(const std::string& program, const std::exception_ptr& error);

// body's exit code, or report_error's for what it throws: a binary's main is
//   int main(...) { return zimp::run_reporting_errors("zimp-sim", [&] { ...; return zimp::kExitOk; }); }
int run_reporting_errors(const std::string& program, const std::function<int()>& body);

}  // namespace zimp
