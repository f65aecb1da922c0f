// SPDX-License-Identifier: Apache-2.0
#include "flyco/mission/mission_prompt.hpp"

#include <cmath>
#include <cstdio>

namespace flyco::mission {
namespace {

using platform::Status;

bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    i += n;
  }
  return true;
}

std::string box_text(const std::array<float, 4>& b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f)-(%.1f, %.1f)", double(b[0]), double(b[1]), double(b[2]), double(b[3]));
  return buf;
}

}  // namespace

Status check_prompt(const MissionPrompt& p, int w, int h, const PromptLimits& limits) {
  if (p.text.find_first_not_of(" \t\r\n") == std::string::npos)
    return Status::error("prompt: the text is empty; say what to scan, e.g. \"the red-brick building\"");
  if (p.text.size() > limits.max_text)
    return Status::error("prompt: the text has " + std::to_string(p.text.size()) + " bytes, at most " +
                         std::to_string(limits.max_text));
  if (!valid_utf8(p.text)) return Status::error("prompt: the text is not valid UTF-8");
  if (p.boxes.empty() && p.clicks.empty())
    return Status::error("prompt: no box and no click; mark the target on the first camera frame");
  if (p.boxes.size() > limits.max_boxes)
    return Status::error("prompt: " + std::to_string(p.boxes.size()) + " boxes, at most " + std::to_string(limits.max_boxes));
  if (p.clicks.size() > limits.max_clicks)
    return Status::error("prompt: " + std::to_string(p.clicks.size()) + " clicks, at most " + std::to_string(limits.max_clicks));
  const std::string image = std::to_string(w) + " x " + std::to_string(h) + " px image";
  for (std::size_t i = 0; i < p.boxes.size(); ++i) {
    const auto& b = p.boxes[i];
    const std::string which = "prompt: box " + std::to_string(i) + " " + box_text(b);
    if (!(std::isfinite(b[0]) && std::isfinite(b[1]) && std::isfinite(b[2]) && std::isfinite(b[3])))
      return Status::error(which + " is not finite");
    if (!(b[2] > b[0] && b[3] > b[1])) return Status::error(which + " has no area (corners must be top-left, bottom-right)");
    if (b[0] < 0 || b[1] < 0 || b[2] > float(w) || b[3] > float(h))
      return Status::error(which + " is not inside the " + image);
  }
  for (std::size_t i = 0; i < p.clicks.size(); ++i) {
    const auto& c = p.clicks[i];
    if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && c[0] >= 0 && c[1] >= 0 && c[0] < float(w) && c[1] < float(h)))
      return Status::error("prompt: click " + std::to_string(i) + " is not inside the " + image);
  }
  return Status::ok();
}

}  // namespace flyco::mission
