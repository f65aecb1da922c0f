// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scene every HIL test flies in: the bundled default scene (hal/sim/scenes/default).
#include <string>

namespace flyco::test {

inline const std::string kSceneDir = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default";

}  // namespace flyco::test
