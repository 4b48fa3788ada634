#pragma once
// A child process behind a pipe pair: its stdin and stdout are ours, its stderr is shared (so its
// diagnostics reach the operator's terminal or the server's log). Started with default signals
// and nothing else of ours open; killed and reaped on demand; reads and writes of lines bounded
// by deadlines. The one process mechanism of the external planners (frontend/external*,
// backend/external*) and of the server's task workers (server/src/api/task_process.cpp).
#include <sys/types.h>

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace mpb {

struct ChildSpawn {
  std::vector<std::string> argv;  // argv[0] is the executable
  std::string name;               // argv[0] as the child sees it ("" = argv[0])
  std::string directory;          // working directory ("" = ours)
  bool search_path = false;       // look argv[0] up on PATH when it has no '/'
  // Non-blocking pipes, for the deadline-bounded line I/O below; blocking ones suit callers that
  // poll the descriptors themselves (the task workers' frames).
  bool nonblocking = false;
};

// How a reaped child ended (the waitpid status).
struct ChildExit {
  int status = 0;
  bool exited() const;
  int exit_code() const;  // when exited()
  bool signaled() const;
  int signal() const;  // when signaled()
  // "exited with status 3", "killed by signal 11 (Segmentation fault)".
  std::string describe() const;
};

// "SIGSEGV (Segmentation fault)".
std::string describe_signal(int sig);

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() { stop(); }

  // Stops a running child first. False with the reason when it cannot start.
  bool start(const ChildSpawn& spawn, std::string& why);
  pid_t pid() const { return pid_.load(); }  // -1 when none; safe from any thread
  bool running() const { return pid() > 0; }
  int input_fd() const { return to_child_; }     // the child's stdin
  int output_fd() const { return from_child_; }  // the child's stdout

  // SIGKILL, not reaped: safe from another thread while the owner waits on the pipes, as long as
  // the owner has not reaped the child (it must not kill a reused pid).
  void kill_now() const;
  // Waits for the child to end, reaps it and closes the pipes.
  ChildExit reap();
  // Waits at most `timeout_ms` for the child to end by itself and reaps it; nothing when it is
  // still running then (it is left running).
  std::optional<ChildExit> reap_within(double timeout_ms);
  // Kills (SIGKILL) and reaps the child; the next start() begins afresh.
  void stop();
  // After the child closed its output: how it ended ("exited with status 3", "killed by signal
  // 11 (Segmentation fault)"), waiting at most `timeout_ms` for it to end; "closed its output and
  // was killed" when it did not, "not running" when there was none. It is reaped either way.
  std::string ended_how(double timeout_ms);

  // Writes `line` and a newline within `timeout_ms` (non-blocking pipes). False with the reason on
  // a dead or stuck child; no SIGPIPE reaches the process.
  bool write_line(const std::string& line, double timeout_ms, std::string& why);

  enum class Read { line, closed, timeout, too_long };
  // Reads one line (without its newline) of at most `max_bytes` within `timeout_ms`
  // (non-blocking pipes).
  Read read_line(std::string& line, double timeout_ms, size_t max_bytes);

 private:
  void close_pipes();

  std::atomic<pid_t> pid_{-1};
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buffer_;  // bytes read past the last line
};

}  // namespace mpb
