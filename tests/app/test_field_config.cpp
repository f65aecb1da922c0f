// SPDX-License-Identifier: Apache-2.0
// flash/onboard.toml is the drone's field configuration and documents every key: it must load
// cleanly and name every parameter the app declares.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "flyco/platform/param_file.hpp"
#include "onboard_params.hpp"

namespace flyco::onboard {
namespace {

const std::string kFieldConfig = std::string(FLYCO_SOURCE_DIR) + "/flash/onboard.toml";

TEST(FieldConfig, LoadsCleanly) {
  OnboardParams params;
  platform::ParamRegistry registry;
  params.register_all(registry);
  const platform::Status s = platform::load_param_file(kFieldConfig, registry);
  EXPECT_TRUE(s) << s.message();
}

TEST(FieldConfig, SetsEveryKeyToItsDefault) {
  OnboardParams params;
  platform::ParamRegistry registry;
  params.register_all(registry);
  std::ifstream in(kFieldConfig);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<platform::ParamOverride> overrides;
  ASSERT_TRUE(platform::parse_param_overrides(text.str(), kFieldConfig, overrides));
  for (const platform::ParamBlock* block : registry.blocks()) {
    for (const auto& spec : block->specs()) {
      const auto it = std::find_if(overrides.begin(), overrides.end(), [&](const auto& o) {
        return o.module == block->module() && o.key == spec.name;
      });
      ASSERT_NE(it, overrides.end()) << "[" << block->module() << "] " << spec.name
                                     << " is not documented in flash/onboard.toml";
      // Integers written for real-valued keys are fine; compare after the same conversion.
      std::string file_value = platform::format_value(it->value);
      if (spec.type == platform::ParamType::kDouble && std::holds_alternative<std::int64_t>(it->value))
        file_value = platform::format_value(static_cast<double>(std::get<std::int64_t>(it->value)));
      EXPECT_EQ(file_value, platform::format_value(spec.default_value))
          << "[" << block->module() << "] " << spec.name << " in the field file differs from the default";
    }
  }
}

}  // namespace
}  // namespace flyco::onboard
