#include "mpbench/core/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>

extern char** environ;

namespace mpb {
namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point deadline_after(double ms) {
  return Clock::now() + std::chrono::microseconds(static_cast<int64_t>(ms * 1000.0));
}

// Milliseconds left until `deadline` for poll(2): never negative, rounded up.
int poll_ms(Clock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now()).count();
  if (left <= 0) return 0;
  return static_cast<int>(std::min<int64_t>((left + 999) / 1000, 1 << 30));
}

// Writing to a child that has exited raises SIGPIPE; it is blocked in this thread for the write
// and a pending one is consumed, so neither the CLI nor the server changes its signal handling.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlocked() {
    if (!was_pending_) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_, nullptr, &zero) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

 private:
  sigset_t pipe_, old_;
  bool was_pending_ = false;
};

}  // namespace

bool ChildExit::exited() const {
  return WIFEXITED(status);
}
int ChildExit::exit_code() const {
  return WEXITSTATUS(status);
}
bool ChildExit::signaled() const {
  return WIFSIGNALED(status);
}
int ChildExit::signal() const {
  return WTERMSIG(status);
}

std::string ChildExit::describe() const {
  if (exited()) return "exited with status " + std::to_string(exit_code());
  if (signaled()) {
    const char* name = sigdescr_np(signal());
    return "killed by signal " + std::to_string(signal()) +
           (name ? std::string(" (") + name + ")" : "");
  }
  return "ended";
}

std::string describe_signal(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* text = ::strsignal(sig);
  return std::string(abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig)) +
         (text ? std::string(" (") + text + ")" : "");
}

bool ChildProcess::start(const ChildSpawn& spawn, std::string& why) {
  stop();
  if (spawn.argv.empty()) {
    why = "no command";
    return false;
  }
  int down[2], up[2];  // parent -> child, child -> parent
  if (::pipe2(down, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  if (::pipe2(up, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    ::close(down[0]);
    ::close(down[1]);
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, down[0], 0);
  posix_spawn_file_actions_adddup2(&actions, up[1], 1);
  // Nothing else of ours (sockets, the database, other children's pipes) reaches the child.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  if (!spawn.directory.empty())
    posix_spawn_file_actions_addchdir_np(&actions, spawn.directory.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The server blocks SIGINT/SIGTERM in every thread and ignores SIGPIPE; the child starts with
  // default signals, so SIGXCPU (a CPU limit) and SIGTERM end it.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigfillset(&defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string name = spawn.name.empty() ? spawn.argv[0] : spawn.name;
  std::vector<char*> args{name.data()};
  for (size_t i = 1; i < spawn.argv.size(); ++i)
    args.push_back(const_cast<char*>(spawn.argv[i].c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const char* file = spawn.argv[0].c_str();
  const int rc = spawn.search_path
                     ? ::posix_spawnp(&pid, file, &actions, &attr, args.data(), environ)
                     : ::posix_spawn(&pid, file, &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(down[0]);
  ::close(up[1]);
  if (rc != 0) {
    ::close(down[1]);
    ::close(up[0]);
    why = "cannot start '" + spawn.argv[0] + "'" +
          (spawn.directory.empty() ? "" : " in " + spawn.directory) + ": " + std::strerror(rc);
    return false;
  }
  to_child_ = down[1];
  from_child_ = up[0];
  if (spawn.nonblocking) {
    ::fcntl(to_child_, F_SETFL, ::fcntl(to_child_, F_GETFL) | O_NONBLOCK);
    ::fcntl(from_child_, F_SETFL, ::fcntl(from_child_, F_GETFL) | O_NONBLOCK);
  }
  buffer_.clear();
  pid_ = pid;
  return true;
}

void ChildProcess::kill_now() const {
  const pid_t pid = pid_.load();
  if (pid > 0) ::kill(pid, SIGKILL);
}

void ChildProcess::close_pipes() {
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
  to_child_ = from_child_ = -1;
  buffer_.clear();
}

ChildExit ChildProcess::reap() {
  ChildExit out;
  const pid_t pid = pid_.load();
  while (pid > 0 && ::waitpid(pid, &out.status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  close_pipes();
  return out;
}

std::optional<ChildExit> ChildProcess::reap_within(double timeout_ms) {
  const pid_t pid = pid_.load();
  if (pid <= 0) return std::nullopt;
  const auto deadline = deadline_after(timeout_ms);
  ChildExit out;
  for (;;) {
    const pid_t r = ::waitpid(pid, &out.status, WNOHANG);
    if (r == pid) {
      pid_ = -1;
      close_pipes();
      return out;
    }
    if (r < 0 && errno != EINTR) return std::nullopt;
    if (Clock::now() >= deadline) return std::nullopt;
    const timespec pause{0, 2'000'000};  // 2 ms: a process that closed its output ends soon
    ::nanosleep(&pause, nullptr);
  }
}

void ChildProcess::stop() {
  close_pipes();
  if (pid_.load() > 0) {
    kill_now();
    reap();
  }
}

std::string ChildProcess::ended_how(double timeout_ms) {
  if (!running()) return "not running";
  if (auto exit = reap_within(timeout_ms)) return exit->describe();
  stop();
  return "closed its output and was killed";
}

bool ChildProcess::write_line(const std::string& line, double timeout_ms, std::string& why) {
  if (to_child_ < 0) {
    why = "not running";
    return false;
  }
  const SigpipeBlocked guard;
  const auto deadline = deadline_after(timeout_ms);
  const std::string data = line + "\n";
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(to_child_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      why = errno == EPIPE ? "the planner closed its input" : std::strerror(errno);
      return false;
    }
    pollfd p{to_child_, POLLOUT, 0};
    const int ready = ::poll(&p, 1, poll_ms(deadline));
    if (ready == 0) {
      why = "the planner did not read its input within " + std::to_string(timeout_ms) + " ms";
      return false;
    }
    if (ready < 0 && errno != EINTR) {
      why = std::strerror(errno);
      return false;
    }
  }
  return true;
}

ChildProcess::Read ChildProcess::read_line(std::string& line, double timeout_ms, size_t max_bytes) {
  const auto deadline = deadline_after(timeout_ms);
  size_t scanned = 0;
  for (;;) {
    const size_t newline = buffer_.find('\n', scanned);
    if (newline != std::string::npos) {
      if (newline > max_bytes) return Read::too_long;
      line.assign(buffer_, 0, newline);
      buffer_.erase(0, newline + 1);
      return Read::line;
    }
    scanned = buffer_.size();
    if (buffer_.size() > max_bytes) return Read::too_long;
    if (from_child_ < 0) return Read::closed;
    char chunk[65536];
    const ssize_t n = ::read(from_child_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) return Read::closed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN) return Read::closed;
    pollfd p{from_child_, POLLIN, 0};
    const int ready = ::poll(&p, 1, poll_ms(deadline));
    if (ready == 0) return Read::timeout;
  }
}

}  // namespace mpb
