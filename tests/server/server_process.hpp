#pragma once
// Starts the real `mpbench serve` (MPBENCH_BINARY) as a child process on a free port and
// talks to it over 127.0.0.1, so tests cover the CLI, signals and the on-disk database.
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

// Eigen first: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <Eigen/Dense>
// (keep this order)
#include <httplib.h>

#include <nlohmann/json.hpp>

extern char** environ;

namespace mpb::testing_support {

inline double process_rss_mb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    std::getline(in, key);
  }
  return 0;
}

// Waits (up to `seconds`, generous: it only keeps a regression from hanging) until process `pid`
// has ended; true if it did. With `zombie_ended` a zombie counts as ended too: an orphan's new
// parent need not reap it.
inline bool process_ended(pid_t pid, int seconds = 60, bool zombie_ended = false) {
  const auto zombie = [pid] {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat;
    if (!std::getline(in, stat)) return false;
    const auto close = stat.rfind(')');  // the command name may hold spaces and parentheses
    return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z';
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (::kill(pid, 0) != 0 || (zombie_ended && zombie())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the poll of a state wait
  }
  return false;
}

class ServerProcess {
 public:
  // extra: more CLI arguments (e.g. {"--token-file", f}); env: NAME=value pairs added to the
  // server's environment (e.g. TMPDIR).
  ServerProcess(const std::string& db, std::vector<std::string> extra = {}, int workers = 2,
                std::vector<std::string> env = {}) {
    std::vector<std::string> args = {MPBENCH_BINARY, "serve", "--db",      db,
                                     "--port",       "0",     "--workers", std::to_string(workers)};
    args.insert(args.end(), extra.begin(), extra.end());
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (auto& e : env) envp.push_back(e.data());
    for (char** e = environ; *e; ++e) envp.push_back(*e);
    envp.push_back(nullptr);
    // fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a test process that dies
    // without running this destructor (a sanitizer report aborts it) takes its server with it.
    // An orphaned server would keep the test's stderr open, and ctest would wait for it until
    // its timeout. The child calls only async-signal-safe functions before exec. The signal
    // follows the thread that forked, so construct a ServerProcess on a thread that outlives it.
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // the test died before prctl took effect
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::close(out[1]);
      ::execve(MPBENCH_BINARY, argv.data(), envp.data());
      ::_exit(127);
    }
    close(out[1]);
    out_ = out[0];
    try {
      port_ = read_port();
    } catch (...) {  // no destructor runs for a constructor that throws
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      close(out_);
      throw;
    }
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Resident memory of the server process (VmRSS), in MB; its task workers are not counted.
  double rss_mb() const { return process_rss_mb(pid_); }
  // The server's child processes (its task workers).
  std::vector<pid_t> children() const {
    std::vector<pid_t> out;
    std::error_code ec;
    for (const auto& t :
         std::filesystem::directory_iterator("/proc/" + std::to_string(pid_) + "/task", ec)) {
      std::ifstream in(t.path() / "children");
      pid_t p = 0;
      while (in >> p) out.push_back(p);
    }
    return out;
  }
  // Waits (up to `seconds`, generous) for the process to exit by itself; its exit status, or -1.
  int wait_exit(int seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }
  bool alive() {
    if (pid_ <= 0) return false;
    return waitpid(pid_, nullptr, WNOHANG) == 0;
  }
  // Sends `sig` and waits; returns the exit status (or 128 + signal).
  int stop(int sig = SIGTERM) {
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  int read_port() {
    std::string text;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, 200) > 0) {
        char buf[256];
        const ssize_t n = read(out_, buf, sizeof buf);
        if (n <= 0) break;
        text.append(buf, static_cast<size_t>(n));
        const auto at = text.find("http://127.0.0.1:");
        if (at != std::string::npos) {
          const auto end = text.find('/', at + 17);
          if (end != std::string::npos) return std::stoi(text.substr(at + 17, end - at - 17));
        }
      }
    }
    throw std::runtime_error("the server did not print its URL; output: " + text);
  }
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = 0;
};

// A raw TCP connection to 127.0.0.1:port, for clients httplib cannot play (slow, broken, huge).
class RawSocket {
 public:
  explicit RawSocket(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  bool send(const std::string& bytes) {
    size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += static_cast<size_t>(n);
    }
    return true;
  }
  // Everything until the server closes (or `seconds` pass: a generous bound, not a timing).
  std::string read_all(int seconds = 60) {
    receive_until([] { return false; }, seconds);
    return std::move(got_);
  }
  // Reads until `needle` has arrived (or the server closed, or `seconds` passed).
  std::string read_until(const std::string& needle, int seconds = 60) {
    receive_until([&] { return got_.find(needle) != std::string::npos; }, seconds);
    return got_;
  }
  int fd() const { return fd_; }

 private:
  template <typename Done>
  void receive_until(Done done, int seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      got_.append(buf, static_cast<size_t>(n));
    }
  }
  int fd_ = -1;
  std::string got_;
};

inline nlohmann::json body_json(const httplib::Result& r) {
  if (!r) throw std::runtime_error("no response: " + httplib::to_string(r.error()));
  return nlohmann::json::parse(r->body);
}

// Polls GET /api/experiments/{id} until it reaches a final status (or the deadline).
inline nlohmann::json wait_final(httplib::Client& c, int64_t id, int seconds = 120) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  nlohmann::json e;
  while (std::chrono::steady_clock::now() < deadline) {
    e = body_json(c.Get(("/api/experiments/" + std::to_string(id)).c_str()));
    const std::string s = e["status"];
    if (s == "done" || s == "failed" || s == "cancelled") return e;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return e;
}

// Polls GET /api/health until the answer warmer has stored `count` experiments' first answers;
// false if it never did within the polls.
inline bool wait_warmed(httplib::Client& c, int count = 1, int max_polls = 600000) {
  for (int polls = 0; body_json(c.Get("/api/health"))["warmed_experiments"] < count; ++polls) {
    if (polls >= max_polls) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Every trial of an experiment, through the paged API.
inline std::vector<nlohmann::json> all_trials(httplib::Client& c, int64_t id) {
  std::vector<nlohmann::json> out;
  int64_t after = 0;
  for (;;) {
    auto page = body_json(c.Get(("/api/experiments/" + std::to_string(id) +
                                 "/trials?limit=1000&after=" + std::to_string(after))
                                    .c_str()));
    for (auto& t : page["trials"]) out.push_back(t);
    if (page["trials"].size() < 1000) break;
    after = out.back()["id"];
  }
  return out;
}

// A tiny experiment: small mazes, iteration budgets, the registered planners the brief names.
inline nlohmann::json small_spec(const std::string& name, int maps, int problems,
                                 std::vector<std::string> backends = {"gcopter"}) {
  return {{"name", name},
          {"seed", 7},
          {"maps",
           {{{"kind", "maze"},
             {"count", maps},
             {"params", {{"size_x", 10}, {"size_y", 6}, {"size_z", 3}}}}}},
          {"problems_per_map", problems},
          {"min_problem_distance", 4},
          {"frontends", {"jps"}},
          {"backends", backends},
          {"budget_iters", 100000}};  // JPS expansions: one-cell jumps need more than 5,000
}

}  // namespace mpb::testing_support
