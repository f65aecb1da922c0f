// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission's parameter block ("mission"): every MissionConfig field with its default,
// range, unit and description, bound to the struct so an override file writes it directly.
#include "flyco/mission/mission_config.hpp"
#include "flyco/platform/params.hpp"

namespace flyco::mission {

class MissionParams {
 public:
  MissionParams();
  MissionParams(const MissionParams&) = delete;
  MissionParams& operator=(const MissionParams&) = delete;

  platform::ParamBlock& block() { return block_; }
  MissionConfig config;

 private:
  platform::ParamBlock block_{"mission"};
};

}  // namespace flyco::mission
