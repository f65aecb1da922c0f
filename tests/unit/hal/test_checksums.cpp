// SPDX-License-Identifier: Apache-2.0
// Check values from the CRC catalogue and the frames in ../shared/reference/hal-protocols.md.
#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "flyco/hal/checksums.hpp"

namespace flyco::hal {
namespace {

std::vector<std::uint8_t> bytes(std::string_view s) { return {s.begin(), s.end()}; }

TEST(Checksums, CatalogueCheckValues) {
  const auto check = bytes("123456789");
  EXPECT_EQ(crc16_livox(check), 0x29B1);     // CRC-16/CCITT-FALSE
  EXPECT_EQ(crc32_livox(check), 0xCBF43926U);  // CRC-32/ISO-HDLC
}

TEST(Checksums, DjiRSdkSampleFrameFromThePdf) {
  // Position control sample frame of the R SDK v2.2 PDF, section 3.3.
  const std::vector<std::uint8_t> frame = {0xAA, 0x1A, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x22,
                                           0x11, 0xA2, 0x42, 0x0E, 0x00, 0x20, 0x00, 0x30, 0x00,
                                           0x40, 0x00, 0x01, 0x14, 0x7B, 0x40, 0x97, 0xBE};
  EXPECT_EQ(crc16_dji(std::span(frame).first(10)), 0x42A2);
  EXPECT_EQ(crc32_dji(std::span(frame).first(22)), 0xBE97407BU);
}

TEST(Checksums, LivoxDiscoveryHeader) {
  const std::vector<std::uint8_t> header = {0xaa, 0x00, 0x18, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                                            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(crc16_livox(header), 0x64C8);
}

}  // namespace
}  // namespace flyco::hal
