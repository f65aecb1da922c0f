// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "flyco/platform/param_file.hpp"

namespace flyco::platform {
namespace {

struct Values {
  double period_s = 0;
  std::int64_t count = 0;
};

class ParamFileTest : public ::testing::Test {
 protected:
  ParamFileTest() {
    block.add_double("period_s", v.period_s, 1.0, 0.1, 10.0, "s", "Period.");
    block.add_int("count", v.count, 3, 0, 10, "", "Count.");
    registry.add(block);
  }

  Status parse(const std::string& text) {
    std::vector<ParamOverride> overrides;
    Status s = parse_param_overrides(text, "drone.toml", overrides);
    if (!s) return s;
    return registry.apply(overrides);
  }

  Values v;
  ParamBlock block{"health"};
  ParamRegistry registry;
};

TEST_F(ParamFileTest, AppliesAValidFile) {
  ASSERT_TRUE(parse("# field settings\n[health]\nperiod_s = 2.5\ncount = 4\n"));
  EXPECT_DOUBLE_EQ(v.period_s, 2.5);
  EXPECT_EQ(v.count, 4);
}

TEST_F(ParamFileTest, EmptyFileKeepsDefaults) {
  ASSERT_TRUE(parse(""));
  EXPECT_DOUBLE_EQ(v.period_s, 1.0);
}

TEST_F(ParamFileTest, ErrorsNameFileLineAndKey) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"[health]\nperiod_s = 2.0\nperiod = 3.0\n", "drone.toml:3:10: [health] period: unknown key 'period'"},
      {"[health]\ncount = \"four\"\n", "drone.toml:2:9: [health] count: expected int"},
      {"[health]\n\ncount = 11\n", "drone.toml:3:9: [health] count: value 11 outside [0, 10]"},
      {"[helth]\ncount = 1\n", "drone.toml:2:9: [helth] count: unknown module 'helth'"},
      {"count = 1\n", "drone.toml:1:9: count: parameters must be inside a module table"},
      {"[health.inner]\nx = 1\n", "[health] inner: a table is not a parameter value"},
      {"[health]\ncount = [1, 2]\n", "drone.toml:2:9: [health] count: a array is not a parameter value"},
      {"[health]\ncount = 1\ncount = 2\n", "drone.toml:3:"},       // duplicate key
      {"[health]\nperiod_s = \n", "drone.toml:2:"},                // truncated value
      {"[health\nperiod_s = 1.0\n", "drone.toml:1:"},              // truncated header
      {"[health]\nperiod_s = 1.0.0\n", "drone.toml:2:"},           // malformed number
  };
  for (const auto& c : cases) {
    const Status s = parse(c.text);
    ASSERT_FALSE(s) << c.text;
    EXPECT_NE(s.message().find(c.expected), std::string::npos)
        << "for:\n" << c.text << "got: " << s.message();
  }
  EXPECT_DOUBLE_EQ(v.period_s, 1.0);
  EXPECT_EQ(v.count, 3);
}

TEST_F(ParamFileTest, MissingFileIsAClearError) {
  const Status s = load_param_file("/nonexistent/flyco.toml", registry);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("/nonexistent/flyco.toml: cannot open"), std::string::npos) << s.message();
}

TEST_F(ParamFileTest, LoadsFromDisk) {
  char path[] = "/tmp/flyco-params-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    std::ofstream out(path);
    out << "[health]\ncount = 9\n";
  }
  const Status s = load_param_file(path, registry);
  std::remove(path);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(v.count, 9);
}

}  // namespace
}  // namespace flyco::platform
