// SPDX-License-Identifier: Apache-2.0
// Runs the real flyco-onboard binary: topology listing, a simulated run, a real-time run whose
// thread scheduling is read back from /proc while it runs, a clean stop on SIGTERM and SIGINT,
// and refusal of a bad override file.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "flyco/platform/realtime.hpp"

namespace {

using namespace std::chrono_literals;

// The onboard binary as a child process.
class Child : public flyco::test::Child {
 public:
  explicit Child(std::vector<std::string> args) : flyco::test::Child(FLYCO_ONBOARD_BINARY, std::move(args)) {}
};
using flyco::test::read_file;
using flyco::test::temp_path;

struct TaskSched {
  std::string comm;
  int policy = -1;
  int rt_priority = -1;
  std::string cpus_allowed;
};

// Reads every thread of `pid` from /proc: name, policy and priority (fields 41 and 40 of stat,
// see proc(5)), and the allowed CPUs from status.
std::vector<TaskSched> read_tasks(pid_t pid) {
  std::vector<TaskSched> tasks;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return tasks;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const std::string base = dir + "/" + e->d_name;
    TaskSched t;
    t.comm = read_file(base + "/comm");
    if (!t.comm.empty() && t.comm.back() == '\n') t.comm.pop_back();
    const std::string stat = read_file(base + "/stat");
    const auto close_paren = stat.rfind(')');
    if (close_paren == std::string::npos) continue;
    std::istringstream fields(stat.substr(close_paren + 2));
    std::vector<std::string> f;
    for (std::string x; fields >> x;) f.push_back(x);
    // f[0] is field 3 (state); field n is f[n - 3].
    if (f.size() > 38) {
      t.rt_priority = std::stoi(f[40 - 3]);
      t.policy = std::stoi(f[41 - 3]);
    }
    std::istringstream status(read_file(base + "/status"));
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("Cpus_allowed_list:", 0) == 0) {
        t.cpus_allowed = line.substr(line.find_first_not_of(" \t", 18));
      }
    }
    tasks.push_back(t);
  }
  closedir(d);
  return tasks;
}

int host_cpu_count() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  int highest = 0;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) highest = c;
  return highest + 1;
}

TEST(OnboardBinary, PrintsTheTopology) {
  Child app({"--print-topology"});
  ASSERT_TRUE(app.spawned());
  ASSERT_EQ(app.wait(), 0) << app.err();
  const std::string out = app.out();
  for (const char* expected : {"health", "FIFO", "10", "7", "10.0 Hz", "2.0 ms", "log-writer", "OTHER"}) {
    EXPECT_NE(out.find(expected), std::string::npos) << expected << " missing:\n" << out;
  }
}

TEST(OnboardBinary, SimulatedRunIsExactAndFasterThanRealTime) {
  Child app({"--sim", "5", "--no-realtime"});
  ASSERT_TRUE(app.spawned());
  ASSERT_EQ(app.wait(20s), 0) << app.err();
  const std::string out = app.out();
  const std::string err = app.err();
  EXPECT_NE(err.find("real-time scheduling DISABLED by --no-realtime"), std::string::npos) << err;
  EXPECT_NE(err.find("boot: start"), std::string::npos) << err;
  EXPECT_NE(err.find("teardown: construct"), std::string::npos) << err;
  EXPECT_NE(err.find("stopped cleanly"), std::string::npos) << err;
  EXPECT_NE(err.find("simulated 5.000 s"), std::string::npos) << err;
  // 5 s of a 10 Hz loop that starts one period in: releases at 0.1, 0.2, ... 5.0 s. The step
  // released at 5.0 s ends after its (measured, charged) compute, past the end of the run, so
  // 49 cycles complete.
  const auto row = out.find("  health ", out.find("loop timing"));
  ASSERT_NE(row, std::string::npos) << out;
  std::istringstream fields(out.substr(row));
  std::string name;
  unsigned cycles = 0;
  fields >> name >> cycles;
  EXPECT_EQ(cycles, 49U) << out;
  EXPECT_NE(out.find("loop timing"), std::string::npos) << out;
}

TEST(OnboardBinary, RealtimeRunAppliesTheTableAndStopsOnSigterm) {
  if (!flyco::platform::fifo_permitted()) GTEST_SKIP() << "SCHED_FIFO not permitted here (needs root or CAP_SYS_NICE)";
  Child app({"--fold-cpus"});
  ASSERT_TRUE(app.spawned());
  // The app prints its applied scheduling once every thread has passed the start barrier.
  for (int i = 0; i < 500 && app.out().find("applied scheduling") == std::string::npos; ++i)
    std::this_thread::sleep_for(10ms);
  TaskSched health, writer;
  for (const auto& t : read_tasks(app.pid())) {
    if (t.comm == "health") health = t;
    if (t.comm == "log-writer") writer = t;
  }
  app.signal(SIGTERM);
  const int code = app.wait();
  ASSERT_EQ(code, 0) << app.err();
  EXPECT_EQ(health.policy, SCHED_FIFO);
  EXPECT_EQ(health.rt_priority, 10);
  // The table pins health to CPU 7 of the Orin NX; folded onto this host: 7 mod n.
  EXPECT_EQ(health.cpus_allowed, std::to_string(7 % host_cpu_count()));
  EXPECT_EQ(writer.policy, SCHED_OTHER);
  EXPECT_EQ(writer.cpus_allowed, "0");
  EXPECT_NE(app.err().find("received SIGTERM"), std::string::npos) << app.err();
  EXPECT_NE(app.out().find("applied scheduling"), std::string::npos) << app.out();
  EXPECT_NE(app.out().find("loop timing"), std::string::npos) << app.out();
}

TEST(OnboardBinary, SigintStopsCleanly) {
  Child app({"--no-realtime"});
  ASSERT_TRUE(app.spawned());
  std::this_thread::sleep_for(300ms);
  app.signal(SIGINT);
  ASSERT_EQ(app.wait(), 0) << app.err();
  EXPECT_NE(app.err().find("received SIGINT"), std::string::npos) << app.err();
  EXPECT_NE(app.err().find("stopped cleanly"), std::string::npos) << app.err();
}

TEST(OnboardBinary, CpuPlanWithoutFoldingFailsLoudlyOnASmallHost) {
  if (host_cpu_count() > 7) GTEST_SKIP() << "this host has CPU 7";
  Child app({"--duration", "1"});
  ASSERT_TRUE(app.spawned());
  EXPECT_EQ(app.wait(), 1);
  const std::string err = app.err();
  EXPECT_NE(err.find("boot failed in phase"), std::string::npos) << err;
  EXPECT_NE(err.find("thread 'health'"), std::string::npos) << err;
}

TEST(OnboardBinary, BadOverrideFileIsRefusedWithFileLineAndKey) {
  const std::string path = temp_path("bad.toml");
  {
    std::ofstream f(path);
    f << "[health]\nreport_period_s = 1.0\nreport_periods = 2.0\n\n[log]\nlevel = 3\n";
  }
  Child app({"--sim", "1", "--no-realtime", "--config", path});
  ASSERT_TRUE(app.spawned());
  EXPECT_EQ(app.wait(), 1);
  std::remove(path.c_str());
  const std::string err = app.err();
  EXPECT_NE(err.find("boot failed in phase 'load parameters'"), std::string::npos) << err;
  EXPECT_NE(err.find(path + ":3:18: [health] report_periods: unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find(path + ":6:9: [log] level: expected string, got 3"), std::string::npos) << err;
  EXPECT_NE(err.find("teardown: construct"), std::string::npos) << "teardown must mirror boot\n" << err;
}

TEST(OnboardBinary, UnknownOptionIsAUsageError) {
  Child app({"--frobnicate"});
  ASSERT_TRUE(app.spawned());
  EXPECT_EQ(app.wait(), 2);
  EXPECT_NE(app.err().find("unknown option '--frobnicate'"), std::string::npos) << app.err();
}

}  // namespace
