#include "zimp/common/error.hpp"

#include <iostream>

#include "zimp/core/config.hpp"

namespace zimp {

int report_error(const std::string& program, const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ConfigError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitFailed;
  } catch (...) {
    std::cerr << program << ": unknown error\n";
    return kExitFailed;
  }
}

int run_reporting_errors(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (...) {
    return report_error(program, std::current_exception());
  }
}

}  // namespace zimp
