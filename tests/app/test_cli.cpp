// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vector>

#include "cli.hpp"

namespace flyco::onboard {
namespace {

platform::Status parse(std::vector<const char*> args, CliOptions& out) {
  args.insert(args.begin(), "flyco-onboard");
  return parse_cli(static_cast<int>(args.size()), args.data(), out);
}

TEST(Cli, ParsesEveryOption) {
  CliOptions o;
  ASSERT_TRUE(parse({"--config", "f.toml", "--sim", "5", "--no-realtime", "--fold-cpus"}, o));
  EXPECT_EQ(o.config_path, "f.toml");
  ASSERT_TRUE(o.sim_seconds);
  EXPECT_DOUBLE_EQ(*o.sim_seconds, 5.0);
  EXPECT_TRUE(o.no_realtime);
  EXPECT_TRUE(o.fold_cpus);
  CliOptions p;
  ASSERT_TRUE(parse({"--print-topology", "--duration", "0.5"}, p));
  EXPECT_TRUE(p.print_topology);
  EXPECT_DOUBLE_EQ(*p.run_seconds, 0.5);
}

TEST(Cli, RejectsBadInputWithTheReason) {
  struct Case {
    std::vector<const char*> args;
    const char* expected;
  };
  const Case cases[] = {
      {{"--bogus"}, "unknown option '--bogus'"},
      {{"--sim"}, "--sim: missing value"},
      {{"--sim", "abc"}, "--sim: expected a positive number of seconds, got 'abc'"},
      {{"--sim", "-1"}, "expected a positive number"},
      {{"--sim", "nan"}, "expected a positive number"},
      {{"--duration", "3x"}, "got '3x'"},
      {{"--sim", "1", "--duration", "1"}, "exclude each other"},
  };
  for (const auto& c : cases) {
    CliOptions o;
    const platform::Status s = parse(c.args, o);
    ASSERT_FALSE(s) << c.expected;
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace flyco::onboard
