#pragma once
// `zimp analyze zmp|bode|modes|advise`: the stability maths of core/ as commands.

namespace CLI {
class App;
}

namespace zimp::cli {

// Adds the `analyze` verb group with its sub-verbs to `app`. Other folders add more
// (`fft` in controller/, `tf-validate` in sim/) through the returned group.
CLI::App* register_analyze_verbs(CLI::App& app, int& exit_code);

// `zimp analyze solvers`: the MPC problems of a session log, solved by both MPC solvers
// (analyze_solvers.cpp; it needs the controller and the log library, so it is a library apart).
void register_analyze_solvers(CLI::App& analyze, int& exit_code);

}  // namespace zimp::cli
