// SPDX-License-Identifier: Apache-2.0
#pragma once
// The four checksums FlyCo's wire formats use, parameterised with Boost.CRC (Rocksoft model:
// width, poly, init, xorout, refin, refout). Test vectors are in tests/unit/hal/test_checksums.cpp.
#include <cstdint>
#include <span>

namespace flyco::hal {

// Livox SDK2 command header: CRC-16/CCITT-FALSE (0x1021, init 0xFFFF, no reflection).
std::uint16_t crc16_livox(std::span<const std::uint8_t> bytes);
// Livox SDK2 command data and point packets: CRC-32/ISO-HDLC (the zlib CRC).
std::uint32_t crc32_livox(std::span<const std::uint8_t> bytes);
// DJI R SDK frame header: poly 0x8005, init 0xC55C, reflected, no final xor.
std::uint16_t crc16_dji(std::span<const std::uint8_t> bytes);
// DJI R SDK whole frame: poly 0x04C11DB7, init 0xC55C0000, reflected, no final xor.
std::uint32_t crc32_dji(std::span<const std::uint8_t> bytes);

}  // namespace flyco::hal
