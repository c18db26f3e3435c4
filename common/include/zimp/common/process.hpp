#pragma once
// The one process runner: every child a part starts (nodes of a session, campaign sessions,
// gnuplot, Slurm's commands) goes through it.
//
//   zimp::Process p = zimp::Process::start({"controller", {"zimp-controller", "--config", f}, out, err});
//   while (!p.poll()) ...;        // or p.wait_for(seconds), p.wait()
//   p.stop(2.0);                   // SIGINT, then SIGKILL after the grace period
//
// A child never outlives its parent: it gets SIGKILL when the thread that started it ends (the
// kernel's parent-death signal; so start children from a thread that waits for them), kill -9 of
// the parent included. A Process destroyed while its child runs kills and reaps it.

#include <sys/types.h>

#include <csignal>
#include <optional>
#include <string>
#include <vector>

namespace zimp {

struct ProcessSpec {
  std::string name;               // for messages: "controller"
  std::vector<std::string> argv;  // argv[0] without a '/' is looked up on PATH
  std::string stdout_path;        // empty: /dev/null
  std::string stderr_path;        // empty: the same file as stdout
  std::vector<int> inherited_fds = {};  // open descriptors the child keeps (a lock it must hold too)
  // What the child gets when this process dies: SIGKILL, or SIGINT for one that must stop in
  // order (a bridge lies the robot down first; it still never outlives its parent for long).
  int parent_death_signal = SIGKILL;
  // In a process group of its own: a terminal's Ctrl-C reaches only this process, which then
  // stops its children one signal each (a second SIGINT would end a lying-down bridge at once).
  bool own_process_group = false;
};

struct ExitStatus {
  int code = 0;    // exit code when it exited
  int signal = 0;  // the signal that ended it, 0 when it exited
  // The exit code a shell would report: code, or 128 + signal.
  int shell_code() const { return signal != 0 ? 128 + signal : code; }
  bool ok() const { return signal == 0 && code == 0; }
  std::string describe() const;  // "exited with code 3" / "killed by signal 9 (SIGKILL)"
};

class Process {
 public:
  // Throws InputError "NAME: cannot start 'ARGV0' (reason)" (not found, not executable, ...).
  static Process start(const ProcessSpec& spec);

  Process(Process&& other) noexcept;
  Process& operator=(Process&& other) noexcept;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process();

  const ProcessSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  pid_t pid() const { return pid_; }

  // The status once it has ended (and it is reaped), nullopt while it runs. Never blocks.
  std::optional<ExitStatus> poll();
  // Waits up to `seconds` for it to end.
  std::optional<ExitStatus> wait_for(double seconds);
  ExitStatus wait();
  bool running() { return !poll().has_value(); }

  void signal(int sig);
  // SIGINT, up to `grace_s` to end, then SIGKILL. Returns how it ended.
  ExitStatus stop(double grace_s);

  // The last `n` lines of its stderr file (stdout's when they share one), for error messages.
  std::string last_stderr_lines(int n) const;
  // The kernel's one-letter state of a running child (R, S, D, T stopped, ...), '?' when gone.
  char kernel_state() const;

 private:
  Process(ProcessSpec spec, pid_t pid) : spec_(std::move(spec)), pid_(pid) {}
  ProcessSpec spec_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

// The path argv0 runs from: itself when it has a '/', else the first executable on PATH; nullopt
// when there is none.
std::optional<std::string> find_program(const std::string& argv0);

// A short-lived child run to its end for what it prints (`--describe`, `--describe-io`): its
// stdout, how it ended, its last stderr line. Stopped (SIGINT, then SIGKILL) after `timeout_s` if
// positive. Throws InputError when it cannot start.
struct CapturedRun {
  ExitStatus status;
  std::string out;
  std::string last_error_line;
};
CapturedRun run_captured(const std::string& name, const std::vector<std::string>& argv, double timeout_s = -1.0);

}  // namespace zimp
