// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/wire_codec.hpp"

#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>

#include "wire_io.hpp"

namespace flyco::prediction {
namespace {

using platform::Status;

constexpr std::uint32_t kRequestMagic = 0x51525946;   // "FYRQ" read as little-endian bytes
constexpr std::uint32_t kResponseMagic = 0x53525946;  // "FYRS"
constexpr std::uint16_t kVersion = 1;
constexpr float kRequestRange = 1.0F;   // request points lie in the unit ball (Eq. 5)
constexpr float kResponseRange = 4.0F;  // completions may reach past the observed radius
constexpr float kQuantMax = 32767.0F;

// --- point sets -------------------------------------------------------------------------------

std::uint64_t spread_bits(std::uint64_t v) {  // 16 bits -> every third of 48
  std::uint64_t x = v & 0xFFFF;
  x = (x | (x << 16)) & 0x0000FF0000FFULL;
  x = (x | (x << 8)) & 0x00F00F00F00FULL;
  x = (x | (x << 4)) & 0x0C30C30C30C3ULL;
  x = (x | (x << 2)) & 0x249249249249ULL;
  return x;
}

struct Quantised {
  std::int16_t q[3];
};

// Writes `points` quantised over [-range, range]; `order` gets the position each input point
// took in the written (Morton-sorted) sequence, for remapping mesh indices.
Status put_points(wire::Writer& w, std::span<const Eigen::Vector3f> points, float range, const char* what,
                  std::vector<std::uint32_t>* order = nullptr) {
  std::vector<Quantised> q(points.size());
  std::vector<std::uint64_t> key(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const float v = points[i][a];
      if (!std::isfinite(v)) return Status::error(std::string(what) + ": point " + std::to_string(i) + " is not finite");
      if (std::abs(v) > range) {
        return Status::error(std::string(what) + ": point " + std::to_string(i) + " lies outside the quantisation range +-" +
                             std::to_string(range));
      }
      q[i].q[a] = static_cast<std::int16_t>(std::lround(v / range * kQuantMax));
    }
    key[i] = spread_bits(std::uint16_t(q[i].q[0] + 32768)) | (spread_bits(std::uint16_t(q[i].q[1] + 32768)) << 1) |
             (spread_bits(std::uint16_t(q[i].q[2] + 32768)) << 2);
  }
  std::vector<std::uint32_t> sorted(points.size());
  std::iota(sorted.begin(), sorted.end(), 0U);
  std::stable_sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  if (order != nullptr) {
    order->assign(points.size(), 0);
    for (std::uint32_t k = 0; k < sorted.size(); ++k) (*order)[sorted[k]] = k;
  }
  w.put(static_cast<std::uint32_t>(points.size()));
  std::int16_t previous[3] = {0, 0, 0};
  for (std::uint32_t index : sorted) {
    for (int a = 0; a < 3; ++a) {
      // Wrap-around difference: lossless in 16 bits, small for neighbours.
      w.put(static_cast<std::int16_t>(static_cast<std::uint16_t>(q[index].q[a]) - static_cast<std::uint16_t>(previous[a])));
      previous[a] = q[index].q[a];
    }
  }
  return Status::ok();
}

bool get_points(wire::Reader& r, std::size_t limit, float range, std::vector<Eigen::Vector3f>& out, const char* field) {
  std::uint32_t n = 0;
  if (!r.count(n, limit, field)) return false;
  if (std::size_t(n) * 6 > r.remaining()) return r.fail(field, "point data truncated");
  out.resize(n);
  std::uint16_t running[3] = {0, 0, 0};
  for (std::uint32_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      std::int16_t d = 0;
      r.get(d, field);
      running[a] = static_cast<std::uint16_t>(running[a] + static_cast<std::uint16_t>(d));
      const auto q = static_cast<std::int16_t>(running[a]);
      if (q < -32767) return r.fail(field, "quantised value -32768 is outside the code range");
      out[i][a] = float(q) / kQuantMax * range;
    }
  }
  return r.ok();
}

void put_floats(wire::Writer& w, std::initializer_list<double> values) {
  for (double v : values) w.put(static_cast<float>(v));
}

Status check_finite(std::initializer_list<double> values, const char* what) {
  for (double v : values) {
    if (!std::isfinite(v)) return Status::error(std::string(what) + " is not finite");
  }
  return Status::ok();
}

void put_text(wire::Writer& w, const std::string& s) {
  w.put(static_cast<std::uint16_t>(s.size()));
  w.bytes({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

bool get_text(wire::Reader& r, std::size_t limit, std::string& out, const char* field) {
  std::uint16_t n = 0;
  std::span<const std::uint8_t> b;
  if (!r.count(n, limit, field) || !r.bytes(n, b, field)) return false;
  out.assign(b.begin(), b.end());
  return true;
}

void put_normalisation(wire::Writer& w, const Normalisation& n) {
  w.put(n.centroid.x());
  w.put(n.centroid.y());
  w.put(n.centroid.z());
  w.put(n.scale);
}

bool get_normalisation(wire::Reader& r, Normalisation& n) {
  r.get(n.centroid.x(), "normalisation.centroid");
  r.get(n.centroid.y(), "normalisation.centroid");
  r.get(n.centroid.z(), "normalisation.centroid");
  r.get(n.scale, "normalisation.scale");
  if (r.ok() && !(n.scale > 1e-6 && n.scale < 1e6)) return r.fail("normalisation.scale", "must lie in (1e-6, 1e6) m");
  return r.ok();
}

// --- cameras, silhouettes, free space ----------------------------------------------------------

Status put_camera(wire::Writer& w, const RequestCamera& cam, int width, int height, const char* what) {
  const auto& k = cam.intrinsics;
  const Eigen::Quaterniond q(cam.local_from_camera.rotation());
  const Eigen::Vector3d t = cam.local_from_camera.translation();
  if (Status s = check_finite({k.fx, k.fy, k.cx, k.cy, q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()}, what); !s.is_ok()) {
    return s;
  }
  w.put(static_cast<std::uint16_t>(width));
  w.put(static_cast<std::uint16_t>(height));
  put_floats(w, {k.fx, k.fy, k.cx, k.cy, q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()});
  return Status::ok();
}

bool get_camera(wire::Reader& r, int max_side, RequestCamera& cam, const char* field) {
  std::uint16_t width = 0, height = 0;
  r.count(width, std::size_t(max_side), field);
  r.count(height, std::size_t(max_side), field);
  float c[11] = {};
  for (float& v : c) r.get(v, field);
  if (!r.ok()) return false;
  // A request without an image carries an empty camera; any other needs a real one.
  if ((width != 0 || height != 0) && !(c[0] > 0 && c[1] > 0)) return r.fail(field, "focal lengths must be positive");
  const Eigen::Quaterniond q(c[4], c[5], c[6], c[7]);
  if (std::abs(q.norm() - 1.0) > 1e-3) return r.fail(field, "rotation is not a unit quaternion");
  cam.intrinsics = {width, height, c[0], c[1], c[2], c[3]};
  cam.local_from_camera = Eigen::Isometry3d::Identity();
  cam.local_from_camera.linear() = q.normalized().toRotationMatrix();
  cam.local_from_camera.translation() = Eigen::Vector3d(c[8], c[9], c[10]);
  return true;
}

void put_bits(wire::Writer& w, const std::uint8_t* values, std::size_t n) {
  std::uint8_t byte = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (values[i] != 0) byte = static_cast<std::uint8_t>(byte | (1U << (i % 8)));
    if (i % 8 == 7) {
      w.put(byte);
      byte = 0;
    }
  }
  if (n % 8 != 0) w.put(byte);
}

bool get_bits(wire::Reader& r, std::size_t n, std::uint8_t on, std::uint8_t* out, const char* field) {
  std::span<const std::uint8_t> b;
  if (!r.bytes((n + 7) / 8, b, field)) return false;
  for (std::size_t i = 0; i < n; ++i) out[i] = (b[i / 8] >> (i % 8)) & 1U ? on : 0;
  return true;
}

// --- envelope ---------------------------------------------------------------------------------

Status seal(std::uint32_t magic, std::uint64_t id, const std::vector<std::uint8_t>& body, int level,
            std::vector<std::uint8_t>& out) {
  out.clear();
  out.resize(WireLimits::kHeaderBytes + ZSTD_compressBound(body.size()));
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1);  // corruption shows on decode
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 1);
  const std::size_t n = ZSTD_compress2(cctx, out.data() + WireLimits::kHeaderBytes,
                                       out.size() - WireLimits::kHeaderBytes, body.data(), body.size());
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(n)) {
    out.clear();
    return Status::error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  out.resize(WireLimits::kHeaderBytes + n);
  std::uint8_t* h = out.data();
  std::memcpy(h, &magic, 4);
  std::memcpy(h + 4, &kVersion, 2);
  std::memset(h + 6, 0, 2);
  std::memcpy(h + 8, &id, 8);
  const auto len = static_cast<std::uint32_t>(n);
  std::memcpy(h + 16, &len, 4);
  return Status::ok();
}

Status open_envelope(std::span<const std::uint8_t> bytes, std::uint32_t magic, const char* message,
                     std::size_t max_wire, std::size_t max_body, std::vector<std::uint8_t>& body) {
  const std::string m = message;
  if (bytes.size() > max_wire) {
    return Status::error(m + ": " + std::to_string(bytes.size()) + " bytes exceed the limit of " + std::to_string(max_wire));
  }
  wire::Reader r(bytes, message);
  std::uint32_t got_magic = 0, length = 0;
  std::uint16_t version = 0, reserved = 0;
  std::uint64_t id = 0;
  r.get(got_magic, "magic");
  r.get(version, "version");
  r.get(reserved, "reserved");
  r.get(id, "request_id");
  r.get(length, "body_length");
  if (!r.ok()) return Status::error(r.error());
  if (got_magic != magic) return Status::error(m + ": wrong magic (not this kind of message)");
  if (version != kVersion) return Status::error(m + ": version " + std::to_string(version) + " is not the supported 1");
  if (length != r.remaining()) {
    return Status::error(m + ": body length field says " + std::to_string(length) + " bytes but " +
                         std::to_string(r.remaining()) + " follow (truncated or padded)");
  }
  const std::uint8_t* frame = bytes.data() + WireLimits::kHeaderBytes;
  const unsigned long long size = ZSTD_getFrameContentSize(frame, length);
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN) {
    return Status::error(m + ": body is not a zstd frame with its content size");
  }
  if (size > max_body) {
    return Status::error(m + ": body would decompress to " + std::to_string(size) + " bytes, over the limit of " +
                         std::to_string(max_body));
  }
  body.resize(static_cast<std::size_t>(size));
  const std::size_t n = ZSTD_decompress(body.data(), body.size(), frame, length);
  if (ZSTD_isError(n) || n != size) {
    return Status::error(m + ": body does not decompress (" +
                         (ZSTD_isError(n) ? std::string(ZSTD_getErrorName(n)) : std::string("size mismatch")) + ")");
  }
  return Status::ok();
}

// --- mask bitmap ------------------------------------------------------------------------------

void put_mask(wire::Writer& w, const cv::Mat1b& mask) {
  if (mask.empty()) return;
  const cv::Mat1b m = mask.isContinuous() ? mask : mask.clone();
  put_bits(w, m.ptr<std::uint8_t>(0), m.total());
}

bool get_mask(wire::Reader& r, int width, int height, cv::Mat1b& mask, const char* field) {
  if (width == 0 || height == 0) {
    mask.release();
    return true;
  }
  mask.create(height, width);
  return get_bits(r, std::size_t(width) * height, 255, mask.ptr<std::uint8_t>(0), field);
}

}  // namespace

// --- request ----------------------------------------------------------------------------------

Status encode_request(const PredictionRequest& req, std::vector<std::uint8_t>& out, const EncodeOptions& options) {
  out.clear();
  if (req.points.size() > RequestLimits::kMaxPoints) return Status::error("request: too many points");
  if (req.observers.size() > RequestLimits::kMaxObservers) return Status::error("request: too many observers");
  if (req.text.size() > RequestLimits::kMaxTextBytes) return Status::error("request: text longer than 512 bytes");
  if (req.image.size() != req.mask.size()) return Status::error("request: image and mask differ in size");
  if (req.image.cols > RequestLimits::kMaxImageSide || req.image.rows > RequestLimits::kMaxImageSide) {
    return Status::error("request: image crop larger than 512 px");
  }
  if (Status s = check_finite({req.normalisation.centroid.x(), req.normalisation.centroid.y(), req.normalisation.centroid.z(),
                               req.normalisation.scale},
                              "request: normalisation");
      !s.is_ok()) {
    return s;
  }
  std::vector<std::uint8_t> body;
  body.reserve(32 * 1024);
  wire::Writer w(body);
  w.put(req.t_sample_ns);
  put_normalisation(w, req.normalisation);
  put_text(w, req.text);
  w.put(req.ground_z);
  if (Status s = put_points(w, req.points, kRequestRange, "request points"); !s.is_ok()) return s;
  w.put(static_cast<std::uint8_t>(req.observers.size()));
  for (const auto& o : req.observers) {
    if (!o.allFinite()) return Status::error("request: observer is not finite");
    put_floats(w, {o.x(), o.y(), o.z()});
  }
  if (Status s = put_camera(w, req.camera, req.image.cols, req.image.rows, "request: camera"); !s.is_ok()) return s;
  std::vector<std::uint8_t> jpeg;
  if (!req.image.empty() && !cv::imencode(".jpg", req.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality})) {
    return Status::error("request: JPEG encoding of the crop failed");
  }
  w.put(static_cast<std::uint32_t>(jpeg.size()));
  w.bytes(jpeg);
  put_mask(w, req.mask);
  if (req.silhouettes.size() > RequestLimits::kMaxSilhouettes) return Status::error("request: more than 8 silhouettes");
  w.put(static_cast<std::uint8_t>(req.silhouettes.size()));
  for (const auto& v : req.silhouettes) {
    if (v.mask.cols > RequestLimits::kMaxSilhouetteSide || v.mask.rows > RequestLimits::kMaxSilhouetteSide || v.mask.empty()) {
      return Status::error("request: a silhouette is empty or larger than 256 px");
    }
    if (Status s = put_camera(w, v.camera, v.mask.cols, v.mask.rows, "request: silhouette camera"); !s.is_ok()) return s;
    put_mask(w, v.mask);
  }
  const FreeSpaceGrid& f = req.free_space;
  const std::size_t cells = std::size_t(f.nx) * f.ny * f.nz;
  if (f.nx > RequestLimits::kMaxFreeCells || f.ny > RequestLimits::kMaxFreeCells || f.nz > RequestLimits::kMaxFreeCells ||
      f.nx < 0 || f.ny < 0 || f.nz < 0 || f.free.size() != cells) {
    return Status::error("request: free-space grid dimensions do not match its cells or exceed 96 per axis");
  }
  if (Status s = check_finite({f.origin.x(), f.origin.y(), f.origin.z(), f.cell}, "request: free-space grid"); !s.is_ok()) return s;
  put_floats(w, {f.origin.x(), f.origin.y(), f.origin.z(), f.cell});
  w.put(static_cast<std::uint16_t>(f.nx));
  w.put(static_cast<std::uint16_t>(f.ny));
  w.put(static_cast<std::uint16_t>(f.nz));
  put_bits(w, f.free.data(), cells);
  return seal(kRequestMagic, req.request_id, body, options.zstd_level, out);
}

Status decode_request(std::span<const std::uint8_t> bytes, PredictionRequest& out) {
  std::vector<std::uint8_t> body;
  if (Status s = open_envelope(bytes, kRequestMagic, "prediction request", WireLimits::kMaxRequestBytes,
                               WireLimits::kMaxRequestBody, body);
      !s.is_ok()) {
    return s;
  }
  PredictionRequest req;
  peek_message(bytes, req.request_id);
  wire::Reader r(body, "prediction request");
  r.get(req.t_sample_ns, "t_sample_ns");
  get_normalisation(r, req.normalisation);
  get_text(r, RequestLimits::kMaxTextBytes, req.text, "text");
  r.get_nan_allowed(req.ground_z, "ground_z");
  if (r.ok()) get_points(r, RequestLimits::kMaxPoints, kRequestRange, req.points, "points");
  std::uint8_t observers = 0;
  r.count(observers, RequestLimits::kMaxObservers, "observers.count");
  req.observers.resize(observers);
  for (auto& o : req.observers) {
    r.get(o.x(), "observers");
    r.get(o.y(), "observers");
    r.get(o.z(), "observers");
  }
  if (r.ok()) get_camera(r, RequestLimits::kMaxImageSide, req.camera, "camera");
  const int width = req.camera.intrinsics.width, height = req.camera.intrinsics.height;
  std::uint32_t jpeg_size = 0;
  std::span<const std::uint8_t> jpeg;
  r.count(jpeg_size, WireLimits::kMaxRequestBody, "image.size");
  r.bytes(jpeg_size, jpeg, "image");
  if (r.ok()) get_mask(r, width, height, req.mask, "mask");
  std::uint8_t silhouettes = 0;
  r.count(silhouettes, RequestLimits::kMaxSilhouettes, "silhouettes.count");
  if (r.ok()) req.silhouettes.resize(silhouettes);
  for (auto& v : req.silhouettes) {
    if (!get_camera(r, RequestLimits::kMaxSilhouetteSide, v.camera, "silhouettes.camera")) break;
    if (v.camera.intrinsics.width == 0 || v.camera.intrinsics.height == 0) {
      r.fail("silhouettes.camera", "a silhouette has no pixels");
      break;
    }
    get_mask(r, v.camera.intrinsics.width, v.camera.intrinsics.height, v.mask, "silhouettes.mask");
  }
  FreeSpaceGrid& f = req.free_space;
  r.get(f.origin.x(), "free_space.origin");
  r.get(f.origin.y(), "free_space.origin");
  r.get(f.origin.z(), "free_space.origin");
  r.get(f.cell, "free_space.cell");
  std::uint16_t fx = 0, fy = 0, fz = 0;
  r.count(fx, RequestLimits::kMaxFreeCells, "free_space.nx");
  r.count(fy, RequestLimits::kMaxFreeCells, "free_space.ny");
  r.count(fz, RequestLimits::kMaxFreeCells, "free_space.nz");
  const std::size_t cells = std::size_t(fx) * fy * fz;
  if (r.ok() && cells > 0 && !(f.cell > 0)) r.fail("free_space.cell", "must be positive");
  if (r.ok()) {
    f.nx = fx;
    f.ny = fy;
    f.nz = fz;
    f.free.resize(cells);
    get_bits(r, cells, 1, f.free.data(), "free_space.cells");
  }
  if (!r.ok()) return Status::error(r.error());
  if (!r.at_end()) return Status::error("prediction request: " + std::to_string(r.remaining()) + " unexpected bytes at the end");
  if (width == 0 || height == 0) {
    if (jpeg_size != 0) return Status::error("prediction request: field 'image': JPEG present for an empty crop");
  } else {
    // OpenCV's imdecode would try every format it knows (JPEG 2000, TIFF, ...) on untrusted
    // bytes; only a JPEG may reach it.
    if (jpeg.size() < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8 || jpeg[2] != 0xFF) {
      return Status::error("prediction request: field 'image': not a JPEG (no start-of-image marker)");
    }
    int jpeg_width = 0, jpeg_height = 0;
    if (!jpeg_frame_size(jpeg, jpeg_width, jpeg_height) || jpeg_width != width || jpeg_height != height) {
      return Status::error("prediction request: field 'image': the JPEG's frame header is missing or is not " +
                           std::to_string(width) + "x" + std::to_string(height));
    }
    const cv::Mat raw(1, int(jpeg.size()), CV_8UC1, const_cast<std::uint8_t*>(jpeg.data()));
    cv::Mat decoded = cv::imdecode(raw, cv::IMREAD_COLOR);
    if (decoded.empty()) return Status::error("prediction request: field 'image': not a decodable JPEG");
    if (decoded.cols != width || decoded.rows != height) {
      return Status::error("prediction request: field 'image': JPEG is " + std::to_string(decoded.cols) + "x" +
                           std::to_string(decoded.rows) + ", the header says " + std::to_string(width) + "x" +
                           std::to_string(height));
    }
    req.image = decoded;
  }
  out = std::move(req);
  return Status::ok();
}

// --- response ---------------------------------------------------------------------------------

Status encode_response(const PredictionResponse& res, std::vector<std::uint8_t>& out, const EncodeOptions& options) {
  out.clear();
  const PredictedSurface& s = res.surface;
  if (s.points.size() > SurfaceLimits::kMaxPoints || s.vertices.size() > SurfaceLimits::kMaxVertices ||
      s.triangles.size() > SurfaceLimits::kMaxTriangles) {
    return Status::error("response: surface exceeds the point, vertex or triangle limit");
  }
  if (res.message.size() > 1024 || res.predictor.size() > 255) return Status::error("response: message or predictor name too long");
  std::vector<std::uint8_t> body;
  body.reserve(256 * 1024);
  wire::Writer w(body);
  w.put(static_cast<std::uint8_t>(res.status));
  put_text(w, res.message);
  put_text(w, res.predictor);
  w.put(res.compute_ms);
  put_normalisation(w, res.normalisation);
  if (Status st = put_points(w, s.points, kResponseRange, "response points"); !st.is_ok()) return st;
  std::vector<std::uint32_t> order;
  if (Status st = put_points(w, s.vertices, kResponseRange, "response vertices", &order); !st.is_ok()) return st;
  w.put(static_cast<std::uint32_t>(s.triangles.size()));
  std::int64_t previous = 0;
  for (const auto& t : s.triangles) {
    for (std::uint32_t v : t) {
      if (v >= s.vertices.size()) return Status::error("response: triangle index out of range");
      const std::int64_t mapped = order[v];
      w.varint_signed(mapped - previous);
      previous = mapped;
    }
  }
  return seal(kResponseMagic, res.request_id, body, options.zstd_level, out);
}

Status decode_response(std::span<const std::uint8_t> bytes, PredictionResponse& out) {
  std::vector<std::uint8_t> body;
  if (Status s = open_envelope(bytes, kResponseMagic, "prediction response", WireLimits::kMaxResponseBytes,
                               WireLimits::kMaxResponseBody, body);
      !s.is_ok()) {
    return s;
  }
  PredictionResponse res;
  peek_message(bytes, res.request_id);
  wire::Reader r(body, "prediction response");
  std::uint8_t status = 0;
  r.get(status, "status");
  if (r.ok() && status > 1) r.fail("status", "unknown status code");
  res.status = static_cast<ResponseStatus>(status);
  get_text(r, 1024, res.message, "message");
  get_text(r, 255, res.predictor, "predictor");
  r.get(res.compute_ms, "compute_ms");
  get_normalisation(r, res.normalisation);
  if (r.ok()) get_points(r, SurfaceLimits::kMaxPoints, kResponseRange, res.surface.points, "points");
  if (r.ok()) get_points(r, SurfaceLimits::kMaxVertices, kResponseRange, res.surface.vertices, "vertices");
  std::uint32_t triangles = 0;
  r.count(triangles, SurfaceLimits::kMaxTriangles, "triangles.count");
  if (r.ok() && std::size_t(triangles) * 3 > r.remaining()) r.fail("triangles", "index data truncated");
  if (r.ok()) res.surface.triangles.resize(triangles);
  std::int64_t running = 0;
  const auto vertex_count = static_cast<std::int64_t>(res.surface.vertices.size());
  for (std::uint32_t i = 0; i < triangles && r.ok(); ++i) {
    for (auto& v : res.surface.triangles[i]) {
      std::int64_t d = 0;
      if (!r.varint_signed(d, "triangles")) break;
      running += d;
      if (running < 0 || running >= vertex_count) {
        r.fail("triangles", ("index " + std::to_string(running) + " outside the " + std::to_string(vertex_count) + " vertices").c_str());
        break;
      }
      v = static_cast<std::uint32_t>(running);
    }
  }
  if (!r.ok()) return Status::error(r.error());
  if (!r.at_end()) return Status::error("prediction response: " + std::to_string(r.remaining()) + " unexpected bytes at the end");
  out = std::move(res);
  return Status::ok();
}

// Width and height from a JPEG's start-of-frame segment, walking the marker segments; false
// when there is none before the scan data or a segment runs past the end. Read before
// decoding, so that a tiny file claiming a gigapixel image never reaches the decoder's
// allocation.
bool jpeg_frame_size(std::span<const std::uint8_t> j, int& width, int& height) {
  std::size_t at = 2;  // after FF D8
  while (at + 4 <= j.size()) {
    if (j[at] != 0xFF) return false;
    const std::uint8_t marker = j[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {  // no length
      at += 2;
      continue;
    }
    const std::size_t length = (std::size_t(j[at + 2]) << 8) | j[at + 3];
    if (length < 2 || at + 2 + length > j.size()) return false;
    const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (start_of_frame) {
      if (length < 7) return false;
      height = (int(j[at + 5]) << 8) | j[at + 6];
      width = (int(j[at + 7]) << 8) | j[at + 8];
      return true;
    }
    if (marker == 0xDA) return false;  // scan data before any frame header
    at += 2 + length;
  }
  return false;
}

MessageKind peek_message(std::span<const std::uint8_t> bytes, std::uint64_t& request_id) {
  request_id = 0;
  if (bytes.size() < WireLimits::kHeaderBytes) return MessageKind::kUnknown;
  std::uint32_t magic = 0;
  std::memcpy(&magic, bytes.data(), 4);
  std::memcpy(&request_id, bytes.data() + 8, 8);
  if (magic == kRequestMagic) return MessageKind::kRequest;
  if (magic == kResponseMagic) return MessageKind::kResponse;
  request_id = 0;
  return MessageKind::kUnknown;
}

void denormalise(const Normalisation& n, PredictedSurface& surface) {
  for (auto& p : surface.points) p = n.to_world(p).cast<float>();
  for (auto& v : surface.vertices) v = n.to_world(v).cast<float>();
}

}  // namespace flyco::prediction
