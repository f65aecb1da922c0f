// SPDX-License-Identifier: Apache-2.0
// A child process from an argument vector: the arguments reach it as they are (no shell parses
// them), its output lands in the named file, a missing binary is a clear start failure and a
// child that outlives its wait is killed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "flyco/platform/child_process.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

std::string temp_file(const char* stem) { return std::string("/tmp/flyco-child-") + stem + "-" + std::to_string(getpid()); }

std::string contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ChildProcess, PassesArgumentsUnparsedAndWritesBothStreamsToTheLog) {
  const std::string log = temp_file("log");
  {
    // A shell would read the quote and the $; here they are one argument each.
    ChildProcess child("sh", {"-c", "printf '%s|' \"$0\" \"$1\"; echo oops >&2; exit 3", "it's", "$HOME"}, {log, {}});
    ASSERT_TRUE(child.spawned());
    EXPECT_EQ(child.wait(10s), 3);
  }
  EXPECT_EQ(contents(log), "it's|$HOME|oops\n");
  std::remove(log.c_str());
}

TEST(ChildProcess, RunsInTheGivenDirectory) {
  const std::string log = temp_file("cwd");
  {
    ChildProcess child("pwd", {}, {log, {}}, "/");
    ASSERT_TRUE(child.spawned());
    EXPECT_EQ(child.wait(10s), 0);
  }
  EXPECT_EQ(contents(log), "/\n");
  std::remove(log.c_str());
}

TEST(ChildProcess, AMissingBinaryFailsToStartWithItsError) {
  const std::string log = temp_file("missing");
  ChildProcess child("/nonexistent/flyco-no-such-binary", {}, {log, {}});
  EXPECT_FALSE(child.spawned());
  EXPECT_EQ(child.spawn_error(), ENOENT);
  EXPECT_EQ(child.wait(1s), -1);
  std::remove(log.c_str());
}

TEST(ChildProcess, AChildThatOutlivesItsWaitIsKilled) {
  const std::string log = temp_file("slow");
  ChildProcess child("sleep", {"30"}, {log, {}});
  ASSERT_TRUE(child.spawned());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(child.wait(100ms), -1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  std::remove(log.c_str());
}

}  // namespace
}  // namespace flyco::platform
