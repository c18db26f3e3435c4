#pragma once
// `zimp record` and `zimp log info|cut|filter|merge|verify|repair|export`.

namespace CLI {
class App;
}

namespace zimp::recorder {

void register_verbs(CLI::App& app, int& exit_code);

}  // namespace zimp::recorder
