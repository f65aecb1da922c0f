// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/checksums.hpp"

#include <boost/crc.hpp>

namespace flyco::hal {
namespace {

template <class Crc>
auto compute(std::span<const std::uint8_t> bytes) {
  Crc crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace

std::uint16_t crc16_livox(std::span<const std::uint8_t> bytes) {
  return compute<boost::crc_optimal<16, 0x1021, 0xFFFF, 0x0000, false, false>>(bytes);
}

std::uint32_t crc32_livox(std::span<const std::uint8_t> bytes) {
  return compute<boost::crc_32_type>(bytes);
}

std::uint16_t crc16_dji(std::span<const std::uint8_t> bytes) {
  return compute<boost::crc_optimal<16, 0x8005, 0xC55C, 0x0000, true, true>>(bytes);
}

std::uint32_t crc32_dji(std::span<const std::uint8_t> bytes) {
  return compute<boost::crc_optimal<32, 0x04C11DB7, 0xC55C0000, 0x00000000, true, true>>(bytes);
}

}  // namespace flyco::hal
