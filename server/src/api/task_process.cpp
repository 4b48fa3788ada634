#include "task_process.hpp"

#include <signal.h>

#include "task_protocol.hpp"

namespace mpb::server {

TaskProcess::TaskProcess(std::vector<std::string> argv) : argv_(std::move(argv)) {}

TaskProcess::~TaskProcess() {
  std::lock_guard<std::mutex> lock(mutex_);
  child_.stop();
}

pid_t TaskProcess::pid() const {
  return child_.pid();
}

bool TaskProcess::start(std::string& why) {
  // Blocking pipes: the frames are read with their own deadline (task_protocol.hpp). The
  // process is named "mpbench".
  if (!child_.start({argv_, "mpbench", "", false, false}, why)) return false;
  known_.clear();
  return true;
}

std::string TaskProcess::reap(bool* over_cpu_limit) {
  const ChildExit exit = child_.reap();
  known_.clear();
  if (exit.signaled()) {
    const int sig = exit.signal();
    if (sig == SIGXCPU) {
      if (over_cpu_limit) *over_cpu_limit = true;
      return "it used up its CPU time limit";
    }
    return "the task worker process died of " + describe_signal(sig);
  }
  if (exit.exited())
    return "the task worker process exited with status " + std::to_string(exit.exit_code());
  return "the task worker process ended";
}

void TaskProcess::arm() {
  std::lock_guard<std::mutex> lock(mutex_);
  aborted_ = false;
}

void TaskProcess::kill() {
  std::lock_guard<std::mutex> lock(mutex_);
  aborted_ = true;
  if (running_) child_.kill_now();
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
  bool ok = write_frame(child_.input_fd(), request);
  while (ok) {
    nlohmann::json message;
    const FrameStatus s = read_frame(child_.output_fd(), deadline, message);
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
        child_.kill_now();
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
    child_.kill_now();  // a broken pipe or frame: make sure it is gone
  }
  out.reason = reap(&out.over_cpu_limit);
  out.kind = killed ? TaskOutcome::Kind::killed : TaskOutcome::Kind::died;
  return out;
}

}  // namespace mpb::server
