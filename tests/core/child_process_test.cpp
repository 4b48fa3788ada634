// The child-process core shared by the external planners and the server's task workers: real
// processes (/bin/sh) behind real pipes. No test waits a fixed time: each waits for a state (a
// line, the end of the output) with a generous deadline that only a broken mechanism reaches.
#include "mpbench/core/child_process.hpp"

#include <signal.h>

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace mpb {
namespace {

constexpr double kGenerousMs = 30000;  // a loaded machine may be slow to start a shell

ChildSpawn shell(const std::string& script) {
  return {{"sh", "-c", script}, "", "", /*search_path=*/true, /*nonblocking=*/true};
}

TEST(ChildProcess, LinesGoBothWaysAndTheExitStatusIsKept) {
  ChildProcess child;
  std::string why;
  ASSERT_TRUE(child.start(shell("read a; echo \"got $a\"; read b; echo \"$b$b\"; exit 3"), why))
      << why;
  EXPECT_TRUE(child.running());
  ASSERT_TRUE(child.write_line("one", kGenerousMs, why)) << why;
  std::string line;
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  EXPECT_EQ(line, "got one");
  ASSERT_TRUE(child.write_line("ab", kGenerousMs, why)) << why;
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  EXPECT_EQ(line, "abab");
  EXPECT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::closed);
  const auto exit = child.reap_within(kGenerousMs);
  ASSERT_TRUE(exit.has_value());
  EXPECT_TRUE(exit->exited());
  EXPECT_EQ(exit->exit_code(), 3);
  EXPECT_EQ(exit->describe(), "exited with status 3");
  EXPECT_FALSE(child.running());
}

TEST(ChildProcess, AQuietChildTimesOutAndIsKilledAndReaped) {
  ChildProcess child;
  std::string why;
  ASSERT_TRUE(child.start(shell("exec sleep 3600"), why)) << why;
  std::string line;
  EXPECT_EQ(child.read_line(line, 20, 1024), ChildProcess::Read::timeout);
  EXPECT_FALSE(child.reap_within(0).has_value());  // still running
  child.kill_now();
  const ChildExit exit = child.reap();
  EXPECT_TRUE(exit.signaled());
  EXPECT_EQ(exit.signal(), SIGKILL);
  EXPECT_EQ(exit.describe(), "killed by signal 9 (Killed)");
  EXPECT_EQ(child.pid(), -1);
}

TEST(ChildProcess, AKillFromAnotherThreadEndsABlockedRead) {
  ChildProcess child;
  std::string why;
  ASSERT_TRUE(child.start(shell("echo ready; exec sleep 3600"), why)) << why;
  std::string line;
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  std::thread killer([&] { child.kill_now(); });
  EXPECT_EQ(child.read_line(line, 10 * kGenerousMs, 1024), ChildProcess::Read::closed);
  killer.join();
  EXPECT_EQ(child.reap().signal(), SIGKILL);
}

TEST(ChildProcess, ALineLongerThanTheLimitIsRefusedBeforeItIsStored) {
  ChildProcess child;
  std::string why;
  ASSERT_TRUE(child.start(shell("head -c 5000 /dev/zero | tr '\\0' x; echo"), why)) << why;
  std::string line;
  EXPECT_EQ(child.read_line(line, kGenerousMs, 100), ChildProcess::Read::too_long);
  child.stop();
  EXPECT_FALSE(child.running());
}

TEST(ChildProcess, WritingToAChildThatLeftFailsWithoutSigpipe) {
  ChildProcess child;
  std::string why;
  ASSERT_TRUE(child.start(shell("exec 0<&-; echo closed; exec sleep 3600"), why)) << why;
  std::string line;
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  // Its stdin has no reader: the write fails with EPIPE, and the SIGPIPE does not end us.
  EXPECT_FALSE(child.write_line("anyone?", kGenerousMs, why));
  EXPECT_EQ(why, "the planner closed its input");
  child.stop();
  EXPECT_FALSE(child.write_line("anyone?", kGenerousMs, why));
  EXPECT_EQ(why, "not running");
}

TEST(ChildProcess, AnExecutableThatDoesNotExistIsNamed) {
  ChildProcess child;
  std::string why;
  EXPECT_FALSE(child.start({{"/nonexistent/planner"}, "", "", false, true}, why));
  EXPECT_NE(why.find("/nonexistent/planner"), std::string::npos) << why;
  EXPECT_FALSE(child.running());
  EXPECT_FALSE(child.start({}, why));
}

TEST(ChildProcess, TheChildRunsInItsDirectoryUnderItsName) {
  ChildProcess child;
  std::string why;
  ChildSpawn s = shell("pwd; echo $0");
  s.directory = "/tmp";
  s.name = "planner-name";
  ASSERT_TRUE(child.start(s, why)) << why;
  std::string line;
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  EXPECT_EQ(line, "/tmp");
  ASSERT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::line);
  EXPECT_EQ(line, "planner-name");  // sh -c without operands: $0 is the shell's argv[0]
}

TEST(ChildProcess, HowAChildThatClosedItsOutputEndedIsSaid) {
  ChildProcess child;
  EXPECT_EQ(child.ended_how(0), "not running");
  std::string why;
  ASSERT_TRUE(child.start(shell("exit 4"), why)) << why;
  std::string line;
  EXPECT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::closed);
  EXPECT_EQ(child.ended_how(kGenerousMs), "exited with status 4");
  EXPECT_FALSE(child.running());
  // One that closes its output but lives on is killed.
  ASSERT_TRUE(child.start(shell("exec 1>&-; exec sleep 3600"), why)) << why;
  EXPECT_EQ(child.read_line(line, kGenerousMs, 1024), ChildProcess::Read::closed);
  EXPECT_EQ(child.ended_how(0), "closed its output and was killed");
  EXPECT_FALSE(child.running());
}

TEST(DescribeSignal, NamesTheSignalAndSaysWhatItIs) {
  EXPECT_EQ(describe_signal(SIGSEGV), "SIGSEGV (Segmentation fault)");
}

}  // namespace
}  // namespace mpb
