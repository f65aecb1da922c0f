// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "flyco/hal/socketcan/linux_can_bus.hpp"

namespace flyco::hal::socketcan {
namespace {

using namespace std::chrono_literals;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.fd = fd;
  f.length = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

TEST(SocketpairCan, CarriesClassicAndFdFrames) {
  auto [a, b] = SocketpairCanBus::make_pair();
  ASSERT_TRUE(a->open());
  ASSERT_TRUE(a->send(frame(0x223, {1, 2, 3})));
  std::vector<std::uint8_t> sixty(60, 0xAB);
  CanFrame fd;
  fd.id = 0x1ABCDE;
  fd.extended = true;
  fd.fd = true;
  fd.length = 60;
  std::copy(sixty.begin(), sixty.end(), fd.data.begin());
  ASSERT_TRUE(a->send(fd));
  CanFrame got;
  ASSERT_TRUE(b->receive(got, 100ms));
  EXPECT_EQ(got.id, 0x223U);
  EXPECT_FALSE(got.fd);
  EXPECT_EQ(got.length, 3);
  EXPECT_EQ(got.data[2], 3);
  ASSERT_TRUE(b->receive(got, 100ms));
  EXPECT_TRUE(got.extended);
  EXPECT_TRUE(got.fd);
  EXPECT_EQ(got.id, 0x1ABCDEU);
  EXPECT_EQ(got.length, 60);
  EXPECT_FALSE(b->receive(got, 10ms)) << "nothing more: times out";
}

TEST(SocketpairCan, FiltersAndOversizedFrames) {
  auto [a, b] = SocketpairCanBus::make_pair();
  const CanFilter only_gimbal[] = {{0x222, 0x7FF}};
  ASSERT_TRUE(b->set_filters(only_gimbal));
  ASSERT_TRUE(a->send(frame(0x100, {9})));
  ASSERT_TRUE(a->send(frame(0x222, {7})));
  CanFrame got;
  ASSERT_TRUE(b->receive(got, 100ms));
  EXPECT_EQ(got.id, 0x222U);
  CanFrame too_long = frame(0x1, {});
  too_long.length = 9;
  const platform::Status s = a->send(too_long);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("9 data bytes"), std::string::npos) << s.message();
}

TEST(SocketpairCan, ErrorFramesDriveTheErrorState) {
  auto [a, b] = SocketpairCanBus::make_pair();
  EXPECT_EQ(b->error_state(), CanErrorState::kActive);
  ASSERT_TRUE(a->inject_error(CanErrorState::kPassive));
  ASSERT_TRUE(a->inject_error(CanErrorState::kBusOff));
  CanFrame got;
  EXPECT_FALSE(b->receive(got, 20ms));  // error frames are not data
  EXPECT_EQ(b->error_state(), CanErrorState::kBusOff);
  EXPECT_EQ(b->error_frames(), 2U);
  EXPECT_FALSE(b->send(frame(0x223, {1}))) << "no transmission while bus-off";
  ASSERT_TRUE(a->inject_error(CanErrorState::kActive));  // controller restarted
  EXPECT_FALSE(b->receive(got, 20ms));
  EXPECT_EQ(b->error_state(), CanErrorState::kActive);
}

TEST(SocketCan, FailsToOpenWithAClearReason) {
  // On this machine the kernel has no AF_CAN; on a machine with it there is no such interface.
  SocketCanBus bus({.interface = "flycotest9", .fd = false});
  const platform::Status s = bus.open();
  ASSERT_FALSE(s);
  const bool clear = s.message().find("no AF_CAN support") != std::string::npos ||
                     s.message().find("no interface 'flycotest9'") != std::string::npos;
  EXPECT_TRUE(clear) << s.message();
}

}  // namespace
}  // namespace flyco::hal::socketcan
