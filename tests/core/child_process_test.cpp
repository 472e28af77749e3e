// ChildProcess: waiting with a time limit, and ending a child by SIGTERM or, when it ignores
// that, by SIGKILL after the grace period — on real processes (/bin/sh).
#include "core/child_process.h"

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace zs {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point start) {
  return std::chrono::duration<double>(clock::now() - start).count();
}

TEST(ChildProcess, WaitReturnsTheExitStatus) {
  ChildProcess child("/bin/sh", {"sh", "-c", "exit 7"});
  const auto status = child.wait_for(30);
  ASSERT_TRUE(status);
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 7);
}

// With SIGCHLD ignored (inherited, say) the kernel would reap the child and its status would be
// lost; starting a child sets SIGCHLD back to its default.
TEST(ChildProcess, AnIgnoredSigchldDoesNotLoseTheStatus) {
  signal(SIGCHLD, SIG_IGN);
  ChildProcess child("/bin/sh", {"sh", "-c", "exit 3"});
  const auto status = child.wait_for(30);
  signal(SIGCHLD, SIG_DFL);
  ASSERT_TRUE(status);
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 3);
}

TEST(ChildProcess, WaitTimesOutAndTerminateEndsTheChildBySigterm) {
  ChildProcess child("/bin/sh", {"sh", "-c", "exec sleep 30"});
  const auto start = clock::now();
  EXPECT_FALSE(child.wait_for(0.3));
  EXPECT_GE(seconds_since(start), 0.3);
  const int status = child.terminate();
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(child.killed());
  EXPECT_LT(seconds_since(start), 10);
}

TEST(ChildProcess, AChildIgnoringSigtermIsKilledAfterTheGrace) {
  // The shell ignores SIGTERM and says so; its sleep is what keeps it running.
  ChildProcess child("/bin/sh", {"sh", "-c", "trap '' TERM; while :; do sleep 1; done"});
  EXPECT_FALSE(child.wait_for(0.2));
  const auto start = clock::now();
  const int status = child.terminate(0.5);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  EXPECT_TRUE(child.killed());
  EXPECT_GE(seconds_since(start), 0.5);
}

TEST(ChildProcess, AProgramThatCannotStartIsARuntimeError) {
  try {
    ChildProcess child("/nonexistent/program", {"program"});
    ADD_FAILURE() << "started";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::runtime);
    EXPECT_NE(e.message().find("cannot start a process"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace zs
