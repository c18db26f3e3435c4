// zimp VERB ...: the offline tool. A dispatcher only; each verb lives with the part that owns it.
// cli/ is the top of the tree: it links every part's verbs and nothing links it.
#include <CLI/CLI.hpp>
#include <iostream>

#include "zimp/cli/analyze.hpp"
#include "zimp/cli/session_in_process.hpp"
#include "zimp/common/build_id.hpp"
#include "zimp/common/error.hpp"

// Each part that owns verbs exposes `register_verbs(CLI::App&, int& exit_code)` (and, for
// `analyze` sub-verbs, `register_analyze_verbs(CLI::App& analyze, int& exit_code)`) in
// zimp/<part>/verbs.hpp. Parts still being built are picked up as soon as their header exists.
#if __has_include("zimp/recorder/verbs.hpp")
#include "zimp/recorder/verbs.hpp"
#define ZIMP_HAS_RECORDER_VERBS 1
#endif
#if __has_include("zimp/sim/verbs.hpp")
#include "zimp/sim/verbs.hpp"
#define ZIMP_HAS_SIM_VERBS 1
#endif
#if __has_include("zimp/checks/verbs.hpp")
#include "zimp/checks/verbs.hpp"
#define ZIMP_HAS_CHECKS_VERBS 1
#endif
#if __has_include("zimp/replay/verbs.hpp")
#include "zimp/replay/verbs.hpp"
#define ZIMP_HAS_REPLAY_VERBS 1
#endif
#if __has_include("zimp/deploy/verbs.hpp")
#include "zimp/deploy/verbs.hpp"
#define ZIMP_HAS_DEPLOY_VERBS 1
#endif

int main(int argc, char** argv) {
  using namespace zimp;
  CLI::App app{"zimp: record, replay, check and analyse Aliengo + passive-arm sessions"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(project_version()));
  int exit_code = kExitOk;  // what the verb that ran returns
  CLI::App* analyze = cli::register_analyze_verbs(app, exit_code);
  cli::register_analyze_solvers(*analyze, exit_code);
#ifdef ZIMP_HAS_RECORDER_VERBS
  recorder::register_verbs(app, exit_code);
#endif
#ifdef ZIMP_HAS_SIM_VERBS
  sim::register_analyze_verbs(*analyze, exit_code);
#endif
#ifdef ZIMP_HAS_CHECKS_VERBS
  checks::register_verbs(app, exit_code);
  checks::register_analyze_verbs(*analyze, exit_code);
#endif
#ifdef ZIMP_HAS_REPLAY_VERBS
  replay::register_verbs(app, exit_code, &cli::run_session_in_process);
#endif
#ifdef ZIMP_HAS_DEPLOY_VERBS
  deploy::register_verbs(app, exit_code);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // An unknown verb surfaces as "a subcommand is required"; name the word instead.
    const auto extra = app.remaining(true);
    if (!extra.empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
      std::cerr << "zimp: unknown verb '" << extra.front() << "' (see --help)\n";
    } else {
      std::cerr << "zimp: " << e.what() << " (see --help)\n";
    }
    return kExitBadInput;
  } catch (...) {
    return report_error("zimp", std::current_exception());
  }
  return exit_code;
}
