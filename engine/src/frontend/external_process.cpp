#include "mpbench/frontend/external_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

extern char** environ;

namespace mpb::external {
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

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigdescr_np(sig);
    return "killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  return "ended";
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

bool LineProcess::start(const std::vector<std::string>& argv, const std::string& directory,
                        std::string& why) {
  stop();
  if (argv.empty()) {
    why = "no command";
    return false;
  }
  int down[2], up[2];  // mpbench -> planner, planner -> mpbench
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
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  if (!directory.empty()) posix_spawn_file_actions_addchdir_np(&actions, directory.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigfillset(&defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, argv[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(down[0]);
  ::close(up[1]);
  if (rc != 0) {
    ::close(down[1]);
    ::close(up[0]);
    why = "cannot start '" + argv[0] + "'" + (directory.empty() ? "" : " in " + directory) + ": " +
          std::strerror(rc);
    return false;
  }
  pid_ = pid;
  to_child_ = down[1];
  from_child_ = up[0];
  ::fcntl(to_child_, F_SETFL, ::fcntl(to_child_, F_GETFL) | O_NONBLOCK);
  ::fcntl(from_child_, F_SETFL, ::fcntl(from_child_, F_GETFL) | O_NONBLOCK);
  buffer_.clear();
  return true;
}

void LineProcess::stop() {
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
  to_child_ = from_child_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  buffer_.clear();
}

bool LineProcess::write_line(const std::string& line, double timeout_ms, std::string& why) {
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

LineProcess::Read LineProcess::read_line(std::string& line, double timeout_ms, size_t max_bytes) {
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

std::string LineProcess::ended_how(double timeout_ms) {
  if (pid_ <= 0) return "not running";
  const auto deadline = deadline_after(timeout_ms);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      pid_ = -1;
      stop();
      return describe_status(status);
    }
    if (r < 0 && errno != EINTR) break;
    if (Clock::now() >= deadline) break;
    const timespec pause{0, 2'000'000};  // 2 ms: a process that closed its output ends soon
    ::nanosleep(&pause, nullptr);
  }
  stop();
  return "closed its output and was killed";
}

}  // namespace mpb::external
