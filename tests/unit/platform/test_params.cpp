// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/platform/params.hpp"

namespace flyco::platform {
namespace {

struct MapperParams {
  double voxel_m = 0;
  std::int64_t window = 0;
  bool labels = false;
  std::string mode;
};

class ParamsTest : public ::testing::Test {
 protected:
  ParamsTest() {
    block.add_double("voxel_m", p.voxel_m, 0.1, 0.02, 1.0, "m", "Voxel edge.");
    block.add_int("window", p.window, 30, 1, 100, "frames", "Memory window.");
    block.add_bool("labels", p.labels, true, "Keep labels.");
    block.add_choice("mode", p.mode, "fast", {"fast", "exact"}, "Update mode.");
    registry.add(block);
  }

  static ParamOverride at(std::string module, std::string key, ParamValue v, std::uint32_t line) {
    return ParamOverride{std::move(module), std::move(key), std::move(v), {"field.toml", line, 1}};
  }

  MapperParams p;
  ParamBlock block{"mapping"};
  ParamRegistry registry;
};

TEST_F(ParamsTest, DefaultsAreWrittenWhenDeclared) {
  EXPECT_DOUBLE_EQ(p.voxel_m, 0.1);
  EXPECT_EQ(p.window, 30);
  EXPECT_TRUE(p.labels);
  EXPECT_EQ(p.mode, "fast");
}

TEST_F(ParamsTest, ValidOverridesAreApplied) {
  const Status s = registry.apply({at("mapping", "voxel_m", 0.2, 2), at("mapping", "window", std::int64_t{7}, 3),
                                   at("mapping", "labels", false, 4),
                                   at("mapping", "mode", std::string("exact"), 5)});
  ASSERT_TRUE(s) << s.message();
  EXPECT_DOUBLE_EQ(p.voxel_m, 0.2);
  EXPECT_EQ(p.window, 7);
  EXPECT_FALSE(p.labels);
  EXPECT_EQ(p.mode, "exact");
}

TEST_F(ParamsTest, IntegerIsAcceptedForADouble) {
  ASSERT_TRUE(registry.apply({at("mapping", "voxel_m", std::int64_t{1}, 2)}));
  EXPECT_DOUBLE_EQ(p.voxel_m, 1.0);
}

struct BadCase {
  const char* what;
  ParamOverride o;
  const char* expect_in_message;
};

TEST_F(ParamsTest, EveryErrorClassIsRefusedWithFileLineAndKey) {
  const BadCase cases[] = {
      {"unknown module", at("mapper", "voxel_m", 0.2, 3), "field.toml:3:1: [mapper] voxel_m: unknown module 'mapper'"},
      {"unknown key", at("mapping", "voxel", 0.2, 4), "field.toml:4:1: [mapping] voxel: unknown key 'voxel'"},
      {"double for int", at("mapping", "window", 2.5, 5), "field.toml:5:1: [mapping] window: expected int, got 2.5"},
      {"string for double", at("mapping", "voxel_m", std::string("0.2"), 6), "[mapping] voxel_m: expected double, got \"0.2\""},
      {"int for bool", at("mapping", "labels", std::int64_t{1}, 7), "[mapping] labels: expected bool, got 1"},
      {"below min", at("mapping", "voxel_m", 0.001, 8), "field.toml:8:1: [mapping] voxel_m: value 0.001 outside [0.02, 1] m"},
      {"above max", at("mapping", "window", std::int64_t{101}, 9), "[mapping] window: value 101 outside [1, 100] frames"},
      {"not a choice", at("mapping", "mode", std::string("slow"), 10), "[mapping] mode: value \"slow\" is not one of: fast, exact"},
      {"not finite", at("mapping", "voxel_m", std::numeric_limits<double>::infinity(), 11), "is not finite"},
      {"nan", at("mapping", "voxel_m", std::nan(""), 12), "is not finite"},
  };
  for (const auto& c : cases) {
    const Status s = registry.apply({c.o});
    ASSERT_FALSE(s) << c.what;
    EXPECT_NE(s.message().find(c.expect_in_message), std::string::npos)
        << c.what << ": got '" << s.message() << "'";
  }
  EXPECT_DOUBLE_EQ(p.voxel_m, 0.1);
  EXPECT_EQ(p.window, 30);
}

TEST_F(ParamsTest, AllOrNothingAndEveryErrorListed) {
  const Status s = registry.apply({at("mapping", "voxel_m", 0.5, 2), at("mapping", "window", std::int64_t{0}, 3),
                                   at("mapping", "nope", true, 4)});
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("field.toml:3:1"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("field.toml:4:1"), std::string::npos) << s.message();
  EXPECT_DOUBLE_EQ(p.voxel_m, 0.1) << "a valid entry must not be applied when another is bad";
}

TEST_F(ParamsTest, DescribeListsEveryParameter) {
  const std::string text = registry.describe();
  for (const char* expected : {"[mapping]", "voxel_m = 0.1", "range [0.02, 1]", "Voxel edge.",
                               "window = 30", "labels = true", "mode = \"fast\"", "one of fast exact"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << " missing in\n" << text;
  }
}

}  // namespace
}  // namespace flyco::platform
