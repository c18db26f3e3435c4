// The process runner: how a child ended, what it said, stopping it, and that it never outlives
// the process that started it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "zimp/common/error.hpp"
#include "zimp/common/process.hpp"

namespace zimp {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("zimp_process_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const char state = stat[stat.rfind(')') + 2];
  return state != 'Z' && state != 'X';
}

TEST(Process, ExitCodesSignalsAndTheLastLinesOfStderr) {
  const std::string dir = scratch("exit");
  Process p = Process::start({"talker", {"/bin/sh", "-c", "echo out; echo one >&2; echo two >&2; echo three >&2; exit 3"},
                              dir + "/out", dir + "/err"});
  const ExitStatus st = p.wait();
  EXPECT_EQ(st.code, 3);
  EXPECT_EQ(st.shell_code(), 3);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.describe(), "exited with code 3");
  EXPECT_EQ(p.last_stderr_lines(2), "two\nthree");
  Process k = Process::start({"sleeper", {"sleep", "30"}, "", ""});  // from PATH
  EXPECT_TRUE(k.running());
  k.signal(SIGKILL);
  const ExitStatus killed = k.wait();
  EXPECT_EQ(killed.shell_code(), 128 + SIGKILL);
  EXPECT_EQ(killed.describe(), "killed by signal 9 (SIGKILL)");
}

TEST(Process, AProgramThatCannotStartIsBadInputNamingIt) {
  try {
    Process::start({"controller", {"/no/such/zimp-controller"}, "", ""});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "controller: cannot start '/no/such/zimp-controller' (not found or not executable)");
  }
  EXPECT_THROW(Process::start({"x", {"no-such-program-anywhere"}, "", ""}), InputError);
}

TEST(Process, StopEscalatesToSigkillAndSeesAStoppedChild) {
  // Ignores SIGINT (the disposition survives exec): stop() has to kill it.
  Process stubborn = Process::start({"stubborn", {"/bin/sh", "-c", "trap '' INT; exec sleep 30"}, "", ""});
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(stubborn.stop(0.3).signal, SIGKILL);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  Process polite = Process::start({"polite", {"sleep", "30"}, "", ""});
  polite.signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(polite.kernel_state(), 'T');
  EXPECT_EQ(polite.stop(5.0).signal, SIGINT);  // SIGCONT first: a stopped child still takes SIGINT
}

TEST(Process, AChildDiesWithTheProcessThatStartedIt) {
  const std::string dir = scratch("orphan");
  // A parent of our own that starts `sleep 30` through the runner, says its pid, and is then
  // killed with -9: the parent-death signal must take the sleep with it.
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    Process child = Process::start({"sleep", {"sleep", "30"}, "", ""});
    std::ofstream(dir + "/pid") << child.pid() << "\n";
    ::pause();
    ::_exit(0);
  }
  pid_t child = -1;
  for (int i = 0; i < 200 && child <= 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream(dir + "/pid") >> child;
  }
  ASSERT_GT(child, 0);
  EXPECT_TRUE(alive(child));
  ::kill(parent, SIGKILL);
  ::waitpid(parent, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = !alive(child);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "pid " << child << " outlived its parent";
}

TEST(Process, AnInheritedDescriptorKeepsAnFlockWithTheChild) {
  const std::string dir = scratch("lock");
  const std::string lock = dir + "/run.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ProcessSpec spec{"holder", {"sleep", "30"}, "", ""};
  spec.inherited_fds.push_back(fd);
  Process holder = Process::start(spec);
  ::close(fd);  // ours is gone; the child's copy still holds the lock
  const int other = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
  EXPECT_NE(::flock(other, LOCK_EX | LOCK_NB), 0);
  holder.signal(SIGKILL);
  holder.wait();
  EXPECT_EQ(::flock(other, LOCK_EX | LOCK_NB), 0);
  ::close(other);
}

}  // namespace
}  // namespace zimp
