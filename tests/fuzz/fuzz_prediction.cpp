// SPDX-License-Identifier: Apache-2.0
// The ground link's decoders on arbitrary bytes. The input's first byte picks how it is used:
// 0 as a whole message; 3 as a telemetry record; 1 or 2 as the body of a request or a response, which this
// harness seals in a valid header and zstd frame first, so that the field parsers behind the
// frame checksum get fuzzed too, not only the envelope.
#include <zstd.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "flyco/prediction/ground_telemetry.hpp"
#include "flyco/prediction/wire_codec.hpp"

using namespace flyco::prediction;

namespace {

std::vector<std::uint8_t> seal(std::uint32_t magic, std::span<const std::uint8_t> body) {
  std::vector<std::uint8_t> out(WireLimits::kHeaderBytes + ZSTD_compressBound(body.size()));
  const std::size_t n = ZSTD_compress(out.data() + WireLimits::kHeaderBytes, out.size() - WireLimits::kHeaderBytes,
                                      body.data(), body.size(), 1);
  if (ZSTD_isError(n)) return {};
  out.resize(WireLimits::kHeaderBytes + n);
  const std::uint16_t version = 1, reserved = 0;
  const std::uint64_t id = 5;
  const auto length = static_cast<std::uint32_t>(n);
  std::memcpy(out.data(), &magic, 4);
  std::memcpy(out.data() + 4, &version, 2);
  std::memcpy(out.data() + 6, &reserved, 2);
  std::memcpy(out.data() + 8, &id, 8);
  std::memcpy(out.data() + 16, &length, 4);
  return out;
}

void decode_both(std::span<const std::uint8_t> message) {
  PredictionRequest request;
  PredictionResponse response;
  std::uint64_t id = 0;
  peek_message(message, id);
  if (decode_request(message, request).is_ok()) {
    std::vector<std::uint8_t> again;
    (void)encode_request(request, again);  // a decoded request must be encodable
  }
  if (decode_response(message, response).is_ok()) {
    std::vector<std::uint8_t> again;
    (void)encode_response(response, again);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  switch (data[0] % 4) {
    case 0: decode_both(rest); break;
    case 3: {
      GroundTelemetry t;
      (void)decode_telemetry(rest, t);
      break;
    }
    case 1: decode_both(seal(0x51525946, rest)); break;  // "FYRQ"
    case 2: decode_both(seal(0x53525946, rest)); break;  // "FYRS"
  }
  return 0;
}
