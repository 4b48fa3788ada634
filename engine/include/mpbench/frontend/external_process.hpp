#pragma once
// A child process spoken to in lines over its stdin/stdout, with deadlines on every read and
// write (the external front-end's transport, and the server's tuning child). Its stderr is ours,
// so a planner's own diagnostics reach the operator's terminal or the server's log.
#include <sys/types.h>

#include <string>
#include <vector>

namespace mpb::external {

class LineProcess {
 public:
  LineProcess() = default;
  LineProcess(const LineProcess&) = delete;
  LineProcess& operator=(const LineProcess&) = delete;
  ~LineProcess() { stop(); }

  // Starts argv (argv[0] looked up on PATH when it has no '/') in `directory` ("" = ours).
  bool start(const std::vector<std::string>& argv, const std::string& directory, std::string& why);
  bool running() const { return pid_ > 0; }
  // Kills (SIGKILL) and reaps the process; the next start() begins afresh.
  void stop();

  // Writes `line` and a newline within `timeout_ms`. False with the reason on a dead or stuck
  // child (no SIGPIPE reaches the process).
  bool write_line(const std::string& line, double timeout_ms, std::string& why);

  enum class Read { line, closed, timeout, too_long };
  // Reads one line (without its newline) of at most `max_bytes` within `timeout_ms`.
  Read read_line(std::string& line, double timeout_ms, size_t max_bytes);

  // After `closed`: how the process ended ("exited with status 3", "killed by signal 11 (...)"),
  // waiting at most `timeout_ms` for it to end; the process is reaped either way.
  std::string ended_how(double timeout_ms);

 private:
  pid_t pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buffer_;  // bytes read past the last line
};

}  // namespace mpb::external
