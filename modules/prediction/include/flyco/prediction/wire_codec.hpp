// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bytes that cross the 4G link: one request or response per message, compact enough for a
// cellular uplink (goal: a request <= 40 KB).
//
// Layout, little-endian:
//   u32 magic ("FYRQ" request, "FYRS" response) | u16 version (1) | u16 reserved (0)
//   u64 request id | u32 body length | body: one zstd frame with its content size and checksum
// The request id sits outside the compressed body so a receiver can log which message it
// threw away. Inside the body, point sets are quantised to 16 bits per axis over a fixed range
// (1 for request points, which lie in the unit ball; 4 for responses), sorted along a Morton
// curve and delta-coded, so neighbouring points give small numbers that zstd packs well; the
// image is the masked crop as JPEG and the mask a bitmap.
//
// Decoding never trusts the bytes: every length is checked against the remaining input and the
// limits in prediction_request.hpp / predicted_surface.hpp, every float must be finite, and an
// error names the message, the field and the byte offset. On error the output is untouched.
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/platform/status.hpp"
#include "flyco/prediction/predicted_surface.hpp"
#include "flyco/prediction/prediction_request.hpp"

namespace flyco::prediction {

struct WireLimits {
  static constexpr std::size_t kMaxRequestBytes = 256 * 1024;        // on the wire
  static constexpr std::size_t kMaxResponseBytes = 4 * 1024 * 1024;  // on the wire
  static constexpr std::size_t kMaxRequestBody = 1024 * 1024;        // decompressed
  static constexpr std::size_t kMaxResponseBody = 8 * 1024 * 1024;   // decompressed
  static constexpr std::size_t kHeaderBytes = 20;
};

enum class MessageKind : std::uint8_t { kUnknown, kRequest, kResponse };

struct EncodeOptions {
  int jpeg_quality = 80;  // of the masked crop
  int zstd_level = 3;
};

// `out` is cleared first; an error names what could not be encoded (a limit exceeded, a
// non-finite value) and leaves `out` empty.
platform::Status encode_request(const PredictionRequest& request, std::vector<std::uint8_t>& out,
                                const EncodeOptions& options = {});
platform::Status decode_request(std::span<const std::uint8_t> bytes, PredictionRequest& out);

platform::Status encode_response(const PredictionResponse& response, std::vector<std::uint8_t>& out,
                                 const EncodeOptions& options = {});
platform::Status decode_response(std::span<const std::uint8_t> bytes, PredictionResponse& out);

// Width and height from a JPEG's start-of-frame segment, found by walking its marker segments
// (false when there is none before the scan data, or a segment runs past the end). The decoder
// checks them against the request header before decoding, so that a tiny file that claims a
// gigapixel image never reaches the JPEG decoder's allocation.
bool jpeg_frame_size(std::span<const std::uint8_t> jpeg, int& width, int& height);

// The kind and request id of a message from its header alone, for logging a rejected one;
// kUnknown when the header itself is bad.
MessageKind peek_message(std::span<const std::uint8_t> bytes, std::uint64_t& request_id);

}  // namespace flyco::prediction
