// `zimp operator`: the operator's terminal beside a live session (operator_console.hpp): one
// status line from the bus, and the keyboard's start, stop and e-stop as ZIMP_TELEOP. On a
// terminal the keys act at once (raw mode, restored on every exit); from a pipe they are read
// as they come, and the end of the pipe ends the terminal.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "zimp/channels.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/deploy/operator_console.hpp"
#include "zimp/deploy/verbs.hpp"

namespace zimp::deploy {
namespace {

volatile std::sig_atomic_t g_stop = 0;  // SIGINT / SIGTERM: leave the loop, restore the terminal
void on_signal(int) { g_stop = 1; }

// The terminal in raw mode (keys without Enter, no echo) while it lives.
class RawTerminal {
 public:
  RawTerminal() {
    if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  bool active() const { return active_; }

 private:
  termios saved_{};
  bool active_ = false;
};

struct OperatorOptions {
  std::string lcm_url;
  std::vector<double> velocity = {0.1, 0.0, 0.0};
  double refresh_s = 0.2;
};

int run_operator(const OperatorOptions& o) {
  lcm::LCM lcm(o.lcm_url);
  if (!lcm.good()) throw InputError("zimp operator: cannot open LCM at " + o.lcm_url);
  OperatorStatus status;
  CheckedSubscription<aliengo_state_t> states(lcm, channel::kAliengoState,
                                              [&](const lcm::ReceiveBuffer&, const aliengo_state_t& m) { observe_state(status, m); });
  CheckedSubscription<aliengo_command_t> commands(
      lcm, channel::kAliengoCommand, [&](const lcm::ReceiveBuffer&, const aliengo_command_t& m) { observe_command(status, m); });
  CheckedSubscription<plan_t> plans(lcm, channel::kPlan, [&](const lcm::ReceiveBuffer&, const plan_t& m) { observe_plan(status, m); });
  CheckedSubscription<event_t> events(lcm, channel::kEvent, [&](const lcm::ReceiveBuffer&, const event_t& m) { observe_event(status, m); });
  using Clock = std::chrono::steady_clock;
  Clock::time_point recorder_heard{};
  CheckedSubscription<event_t> recorder(lcm, channel::kRecorderStatus, [&](const lcm::ReceiveBuffer&, const event_t& m) {
    observe_recorder(status, m);
    recorder_heard = Clock::now();
  });

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const RawTerminal terminal;
  const bool tty_out = isatty(STDOUT_FILENO) != 0;
  std::cerr << "zimp operator on " << o.lcm_url << ": s start, x stop, e or space e-stop, q quit\n";
  const Eigen::Vector3d velocity(o.velocity[0], o.velocity[1], o.velocity[2]);
  auto next_print = Clock::now();
  bool input_open = true;
  while (!g_stop) {
    lcm.handleTimeout(10);
    if (input_open) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (poll(&p, 1, 0) > 0) {
        char buf[64];
        const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
        if (n <= 0 && !terminal.active()) input_open = false;  // the pipe ended
        for (ssize_t i = 0; i < n; ++i) {
          const OperatorKey key = operator_key(buf[i]);
          if (key == OperatorKey::Quit) g_stop = 1;
          if (const auto t = teleop_for(status, key, velocity)) {
            lcm.publish(channel::kTeleop, &*t);
            std::cerr << "\nzimp operator: sent " << (key == OperatorKey::Estop ? "E-STOP" : key == OperatorKey::Start ? "start" : "stop")
                      << " (ZIMP_TELEOP seq " << t->seq << ")\n";
          }
        }
      }
      if (!input_open) break;
    }
    if (Clock::now() >= next_print) {
      if (!status.recorder.empty()) status.recorder_silent_s = std::chrono::duration<double>(Clock::now() - recorder_heard).count();
      // On a terminal one line redrawn in place; into a file or pipe one line a second.
      std::cout << (tty_out ? "\r\033[K" : "") << status_line(status) << (tty_out ? "" : "\n") << std::flush;
      next_print = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(tty_out ? o.refresh_s : 1.0));
    }
  }
  if (tty_out) std::cout << "\n";
  return kExitOk;
}

}  // namespace

void register_operator(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<OperatorOptions>();
  o->lcm_url = default_lcm_url();
  CLI::App* sub = app.add_subcommand(
      "operator", "the operator's terminal beside a live session: mode, tilt, the plan's margin, faults and events from the bus; "
                  "keys s start, x stop, e or space e-stop (ZIMP_TELEOP, the bridge's supervisor acts on it), q quit");
  sub->add_option("--lcm-url", o->lcm_url, "LCM URL of the session's bus")->capture_default_str();
  sub->add_option("--velocity", o->velocity, "what s starts: forward, lateral m/s, yaw rate rad/s")->expected(3)->capture_default_str();
  sub->add_option("--refresh", o->refresh_s, "s between status lines on a terminal")->check(CLI::PositiveNumber)->capture_default_str();
  sub->callback([o, &exit_code] { exit_code = run_operator(*o); });
}

}  // namespace zimp::deploy
