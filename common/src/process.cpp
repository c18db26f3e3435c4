#include "zimp/common/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <utility>

#include "zimp/common/error.hpp"

extern char** environ;

namespace zimp {
namespace {

using Clock = std::chrono::steady_clock;

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// The child's side between fork and exec: only async-signal-safe calls. Reports a failure to
// the parent through `report` (errno), then exits 127.
[[noreturn]] void exec_child(const char* path, char* const* argv, const char* out, const char* err, const std::vector<int>& keep,
                             pid_t parent, int report, int death_signal, bool own_group) {
  ::prctl(PR_SET_PDEATHSIG, death_signal);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
  // Signals as a fresh program expects them: nothing blocked, SIGINT and SIGTERM default.
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigaction(SIGINT, &dfl, nullptr);
  ::sigaction(SIGTERM, &dfl, nullptr);
  ::sigaction(SIGPIPE, &dfl, nullptr);
  auto fail = [report]() {
    const int e = errno;
    (void)!::write(report, &e, sizeof e);
    ::_exit(127);
  };
  if (own_group && ::setpgid(0, 0) != 0) fail();
  const int in_fd = ::open("/dev/null", O_RDONLY);
  if (in_fd < 0 || ::dup2(in_fd, STDIN_FILENO) < 0) fail();
  const int out_fd = ::open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out_fd < 0 || ::dup2(out_fd, STDOUT_FILENO) < 0) fail();
  if (err != nullptr) {
    const int err_fd = ::open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err_fd < 0 || ::dup2(err_fd, STDERR_FILENO) < 0) fail();
  } else if (::dup2(STDOUT_FILENO, STDERR_FILENO) < 0) {
    fail();
  }
  for (const int fd : keep) {
    if (::fcntl(fd, F_SETFD, 0) != 0) fail();  // no close-on-exec
  }
  ::execve(path, argv, environ);
  fail();
  ::_exit(127);
}

ExitStatus from_wait_status(int status) {
  ExitStatus s;
  if (WIFSIGNALED(status)) {
    s.signal = WTERMSIG(status);
  } else {
    s.code = WEXITSTATUS(status);
  }
  return s;
}

}  // namespace

std::string ExitStatus::describe() const {
  if (signal == 0) return "exited with code " + std::to_string(code);
  const char* name = sigabbrev_np(signal);
  return "killed by signal " + std::to_string(signal) + (name != nullptr ? " (SIG" + std::string(name) + ")" : "");
}

std::optional<std::string> find_program(const std::string& argv0) {
  if (argv0.find('/') != std::string::npos) {
    if (is_executable_file(argv0)) return argv0;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + argv0;
    if (is_executable_file(candidate)) return candidate;
  }
  return std::nullopt;
}

Process Process::start(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw InputError(spec.name + ": no command to start");
  const std::optional<std::string> path = find_program(spec.argv[0]);
  if (!path) throw InputError(spec.name + ": cannot start '" + spec.argv[0] + "' (not found or not executable)");
  // Everything the child needs, made before fork: it may not allocate.
  std::vector<char*> argv;
  for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string out = spec.stdout_path.empty() ? "/dev/null" : spec.stdout_path;
  const char* err = spec.stderr_path.empty() ? nullptr : spec.stderr_path.c_str();
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw InputError(spec.name + ": cannot start (pipe: " + std::strerror(errno) + ")");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(report[0]);
    ::close(report[1]);
    throw InputError(spec.name + ": cannot start '" + spec.argv[0] + "' (fork: " + std::strerror(e) + ")");
  }
  if (pid == 0) {
    exec_child(path->c_str(), argv.data(), out.c_str(), err, spec.inherited_fds, parent, report[1], spec.parent_death_signal,
               spec.own_process_group);
  }
  ::close(report[1]);
  // The pipe closes on exec (nothing to read) or carries the errno of what failed before it.
  int child_errno = 0;
  ssize_t got = 0;
  while ((got = ::read(report[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  Process p(spec, pid);
  if (got == static_cast<ssize_t>(sizeof child_errno)) {
    p.wait();
    throw InputError(spec.name + ": cannot start '" + spec.argv[0] + "' (" + std::strerror(child_errno) + ")");
  }
  return p;
}

Process::Process(Process&& other) noexcept
    : spec_(std::move(other.spec_)), pid_(std::exchange(other.pid_, -1)), status_(other.status_) {}

Process& Process::operator=(Process&& other) noexcept {
  if (this != &other) {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    spec_ = std::move(other.spec_);
    pid_ = std::exchange(other.pid_, -1);
    status_ = other.status_;
  }
  return *this;
}

Process::~Process() {
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    wait();
  }
}

std::optional<ExitStatus> Process::poll() {
  if (status_ || pid_ <= 0) return status_;
  int status = 0;
  pid_t r = 0;
  while ((r = ::waitpid(pid_, &status, WNOHANG)) < 0 && errno == EINTR) {
  }
  if (r == pid_) status_ = from_wait_status(status);
  return status_;
}

std::optional<ExitStatus> Process::wait_for(double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (!poll()) {
    if (Clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

ExitStatus Process::wait() {
  if (status_ || pid_ <= 0) return status_.value_or(ExitStatus{});
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) return status_.emplace(ExitStatus{});
  }
  return status_.emplace(from_wait_status(status));
}

void Process::signal(int sig) {
  if (pid_ > 0 && !poll()) ::kill(pid_, sig);
}

ExitStatus Process::stop(double grace_s) {
  if (poll()) return *status_;
  signal(SIGCONT);  // a stopped child would never see the SIGINT
  signal(SIGINT);
  if (auto s = wait_for(grace_s)) return *s;
  signal(SIGKILL);
  return wait();
}

std::string Process::last_stderr_lines(int n) const {
  const std::string& path = spec_.stderr_path.empty() ? spec_.stdout_path : spec_.stderr_path;
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.push_back(line);
    if (lines.size() > static_cast<std::size_t>(n)) lines.erase(lines.begin());
  }
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

char Process::kernel_state() const {
  if (pid_ <= 0 || status_) return '?';
  std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const std::size_t paren = stat.rfind(')');  // the command name may hold spaces and parentheses
  return paren != std::string::npos && paren + 2 < stat.size() ? stat[paren + 2] : '?';
}

CapturedRun run_captured(const std::string& name, const std::vector<std::string>& argv, double timeout_s) {
  static std::atomic<int> counter{0};
  const std::string stem = (std::filesystem::temp_directory_path() /
                            ("zimp-" + name + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                               .string();
  CapturedRun r;
  {
    Process p = Process::start({name, argv, stem + ".out", stem + ".err"});
    std::optional<ExitStatus> st = timeout_s > 0 ? p.wait_for(timeout_s) : std::optional<ExitStatus>(p.wait());
    r.status = st ? *st : p.stop(1.0);
    r.last_error_line = p.last_stderr_lines(1);
  }
  std::ifstream in(stem + ".out");
  std::stringstream text;
  text << in.rdbuf();
  r.out = text.str();
  std::error_code ec;
  std::filesystem::remove(stem + ".out", ec);
  std::filesystem::remove(stem + ".err", ec);
  return r;
}

}  // namespace zimp
