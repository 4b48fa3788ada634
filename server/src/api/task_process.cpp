#include "task_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "task_protocol.hpp"

extern char** environ;

namespace mpb::server {

std::string describe_signal(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* text = ::strsignal(sig);
  return std::string(abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig)) +
         (text ? std::string(" (") + text + ")" : "");
}

TaskProcess::TaskProcess(std::vector<std::string> argv) : argv_(std::move(argv)) {}

TaskProcess::~TaskProcess() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pid_ > 0) ::kill(pid_, SIGKILL);
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
  if (pid_ > 0) ::waitpid(pid_, nullptr, 0);
}

pid_t TaskProcess::pid() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pid_;
}

bool TaskProcess::start(std::string& why) {
  int down[2], up[2];  // queue -> worker, worker -> queue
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
  // Nothing else of the server (sockets, the database) reaches the worker.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The server blocks SIGINT/SIGTERM in every thread and ignores SIGPIPE; the worker starts
  // with default signals, so SIGXCPU (its CPU limit) and SIGTERM end it.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigfillset(&defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string name = "mpbench";
  std::vector<char*> args{name.data()};
  for (size_t i = 1; i < argv_.size(); ++i) args.push_back(argv_[i].data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, argv_[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(down[0]);
  ::close(up[1]);
  if (rc != 0) {
    ::close(down[1]);
    ::close(up[0]);
    why = "cannot start " + argv_[0] + ": " + std::strerror(rc);
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pid_ = pid;
  to_child_ = down[1];
  from_child_ = up[0];
  known_.clear();
  return true;
}

std::string TaskProcess::reap(bool* over_cpu_limit) {
  pid_t pid = -1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pid = pid_;
  }
  int status = 0;
  while (pid > 0 && ::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pid_ = -1;
  ::close(to_child_);
  ::close(from_child_);
  to_child_ = from_child_ = -1;
  known_.clear();
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU) {
      if (over_cpu_limit) *over_cpu_limit = true;
      return "it used up its CPU time limit";
    }
    return "the task worker process died of " + describe_signal(sig);
  }
  if (WIFEXITED(status))
    return "the task worker process exited with status " + std::to_string(WEXITSTATUS(status));
  return "the task worker process ended";
}

void TaskProcess::arm() {
  std::lock_guard<std::mutex> lock(mutex_);
  aborted_ = false;
}

void TaskProcess::kill() {
  std::lock_guard<std::mutex> lock(mutex_);
  aborted_ = true;
  if (running_ && pid_ > 0) ::kill(pid_, SIGKILL);
}

void TaskProcess::stop_running() {
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = false;
  planning_ = false;
}

TaskOutcome TaskProcess::run(const nlohmann::json& request,
                             std::chrono::duration<double> wall_limit) {
  TaskOutcome out;
  if (pid() <= 0 && !start(out.reason)) return out;  // no_worker
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (aborted_) {
      out.kind = TaskOutcome::Kind::killed;
      return out;
    }
    running_ = true;
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(wall_limit);
  bool ok = write_frame(to_child_, request);
  while (ok) {
    nlohmann::json message;
    const FrameStatus s = read_frame(from_child_, deadline, message);
    if (s == FrameStatus::ok && message.contains("phase")) {
      const std::string phase = message.value("phase", std::string());
      out.preparing_map = phase == "map";
      planning_ = phase == "task";
      continue;
    }
    if (s == FrameStatus::ok && message.contains("ok")) {
      stop_running();
      out.kind = TaskOutcome::Kind::answered;
      out.response = std::move(message);
      return out;
    }
    if (s == FrameStatus::timeout) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        running_ = false;
        planning_ = false;
        ::kill(pid_, SIGKILL);
      }
      reap();
      out.kind = TaskOutcome::Kind::timed_out;
      out.reason = "it went past its wall-clock limit of " +
                   std::to_string(static_cast<long long>(wall_limit.count())) + " s";
      return out;
    }
    ok = false;  // closed, or a frame that makes no sense: the worker is gone or broken
  }
  bool killed = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
    planning_ = false;
    killed = aborted_;
    ::kill(pid_, SIGKILL);  // a broken pipe or frame: make sure it is gone
  }
  out.reason = reap(&out.over_cpu_limit);
  out.kind = killed ? TaskOutcome::Kind::killed : TaskOutcome::Kind::died;
  return out;
}

}  // namespace mpb::server
