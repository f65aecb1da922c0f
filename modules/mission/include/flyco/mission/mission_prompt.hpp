// SPDX-License-Identifier: Apache-2.0
#pragma once
// The user's prompt as the ground station sends it: a sentence and a box and/or clicks on the
// first camera frame (pixels of that frame). Checked before anything flies: a bad prompt is
// refused on the ground with a message that says what was wrong.
#include <array>
#include <string>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::mission {

struct MissionPrompt {
  std::string text;
  std::vector<std::array<float, 4>> boxes;   // px: x0, y0, x1, y1 (x1 > x0, y1 > y0)
  std::vector<std::array<float, 2>> clicks;  // px: x, y
};

struct PromptLimits {
  std::size_t max_text = 512;  // the prediction request's text limit
  std::size_t max_boxes = 4;
  std::size_t max_clicks = 16;
};

// Refuses: text empty or only blanks, longer than the limit, or not valid UTF-8; no box and no
// click; a box or click not finite, a box with no area or not inside the image, a click outside.
platform::Status check_prompt(const MissionPrompt& p, int image_width, int image_height, const PromptLimits& limits = {});

}  // namespace flyco::mission
