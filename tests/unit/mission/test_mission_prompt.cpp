// SPDX-License-Identifier: Apache-2.0
// Bad prompts are refused on the ground with a message that says what was wrong.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/mission/mission_prompt.hpp"

namespace flyco::mission {
namespace {

MissionPrompt good() { return {"the red-brick building", {{100, 80, 400, 300}}, {}}; }

void expect_refused(const MissionPrompt& p, const std::string& says) {
  const platform::Status s = check_prompt(p, 640, 360);
  ASSERT_FALSE(s.is_ok()) << says;
  EXPECT_NE(s.message().find(says), std::string::npos) << s.message();
}

TEST(MissionPrompt, AcceptsTextWithABoxOrClicks) {
  EXPECT_TRUE(check_prompt(good(), 640, 360).is_ok());
  MissionPrompt clicks{"the water tower", {}, {{320, 180}, {330, 150}}};
  EXPECT_TRUE(check_prompt(clicks, 640, 360).is_ok());
  MissionPrompt whole{"the station, Zürich", {{0, 0, 640, 360}}, {}};
  EXPECT_TRUE(check_prompt(whole, 640, 360).is_ok()) << "the whole frame and non-ASCII text are fine";
}

TEST(MissionPrompt, RefusesEmptyLongOrMalformedText) {
  MissionPrompt p = good();
  p.text = "";
  expect_refused(p, "text is empty");
  p.text = "  \t ";
  expect_refused(p, "text is empty");
  p.text = std::string(513, 'a');
  expect_refused(p, "513 bytes");
  p.text = "bad \xC3";
  expect_refused(p, "UTF-8");
  p.text = "bad \xFF\xFE";
  expect_refused(p, "UTF-8");
}

TEST(MissionPrompt, RefusesMissingOrBadMarks) {
  MissionPrompt p = good();
  p.boxes.clear();
  expect_refused(p, "no box and no click");
  p = good();
  p.boxes[0] = {500, 80, 700, 300};
  expect_refused(p, "box 0 (500.0, 80.0)-(700.0, 300.0) is not inside the 640 x 360 px image");
  p.boxes[0] = {-5, 0, 10, 10};
  expect_refused(p, "not inside");
  p.boxes[0] = {100, 100, 100, 200};
  expect_refused(p, "no area");
  p.boxes[0] = {100, 100, std::nanf(""), 200};
  expect_refused(p, "not finite");
  p = good();
  p.clicks = {{10, 10}, {640, 10}};
  expect_refused(p, "click 1 is not inside");
  p.clicks = {{std::nanf(""), 10}};
  expect_refused(p, "click 0");
  p = good();
  p.boxes.assign(5, {1, 1, 2, 2});
  expect_refused(p, "5 boxes");
}

}  // namespace
}  // namespace flyco::mission
