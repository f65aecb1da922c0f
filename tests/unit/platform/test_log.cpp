// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "flyco/platform/log.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

std::string drain_to_string(Logger& logger) {
  std::FILE* f = std::tmpfile();
  logger.drain(f);
  std::rewind(f);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  std::fclose(f);
  return out;
}

TEST(Logger, RecordsCarryTimeLevelTagAndText) {
  SimClock clock;
  clock.advance_to(1234ms);
  Logger logger(clock, 16);
  logger.log(LogLevel::kWarn, "mapping", "voxel %d of %s", 7, "map");
  const std::string out = drain_to_string(logger);
  EXPECT_NE(out.find("1.234]"), std::string::npos) << out;
  EXPECT_NE(out.find("warn"), std::string::npos) << out;
  EXPECT_NE(out.find("mapping"), std::string::npos) << out;
  EXPECT_NE(out.find("voxel 7 of map"), std::string::npos) << out;
}

TEST(Logger, LevelFiltersAtTheCaller) {
  SimClock clock;
  Logger logger(clock, 16);
  logger.set_level(LogLevel::kWarn);
  logger.log(LogLevel::kInfo, "t", "hidden");
  logger.log(LogLevel::kError, "t", "shown");
  const std::string out = drain_to_string(logger);
  EXPECT_EQ(out.find("hidden"), std::string::npos);
  EXPECT_NE(out.find("shown"), std::string::npos);
}

TEST(Logger, FullQueueDropsAndCountsInsteadOfBlocking) {
  SimClock clock;
  Logger logger(clock, 4);
  for (int i = 0; i < 10; ++i) logger.log(LogLevel::kInfo, "t", "record %d", i);
  EXPECT_EQ(logger.dropped(), 6U);
  const std::string out = drain_to_string(logger);
  EXPECT_NE(out.find("record 3"), std::string::npos);
  EXPECT_EQ(out.find("record 4"), std::string::npos);
  EXPECT_NE(out.find("6 records dropped"), std::string::npos) << out;
}

TEST(Logger, LongTextIsTruncatedVisibly) {
  SimClock clock;
  Logger logger(clock, 4);
  const std::string long_text(1000, 'x');
  logger.log(LogLevel::kInfo, "a-very-long-module-tag", "%s", long_text.c_str());
  const std::string out = drain_to_string(logger);
  EXPECT_NE(out.find("x..."), std::string::npos);
  EXPECT_LT(out.size(), 300U);
}

TEST(Logger, ConcurrentWritersAndTheWriterThread) {
  SimClock clock;
  Logger logger(clock, 1024);
  std::atomic<bool> stop{false};
  std::FILE* sink = std::tmpfile();
  std::thread writer([&] { run_log_writer(logger, stop, sink, 1ms); });
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p) {
    producers.emplace_back([&logger, p] {
      for (int i = 0; i < 2000; ++i) {
        logger.log(LogLevel::kInfo, "stress", "p%d i%d", p, i);
        if (i % 64 == 0) std::this_thread::sleep_for(100us);
      }
    });
  }
  for (auto& t : producers) t.join();
  stop = true;
  writer.join();
  std::rewind(sink);
  int lines = 0;
  char buf[512];
  while (std::fgets(buf, sizeof buf, sink))
    if (std::string(buf).find("stress") != std::string::npos) ++lines;
  std::fclose(sink);
  EXPECT_EQ(static_cast<std::uint64_t>(lines) + logger.dropped(), 6000U);
}

}  // namespace
}  // namespace flyco::platform
