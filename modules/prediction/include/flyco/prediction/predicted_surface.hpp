// SPDX-License-Identifier: Apache-2.0
#pragma once
// What comes back: the completed target surface as dense points (P*_dense) and a watertight
// triangle mesh (S_mesh) for the global planner, in the world frame once denormalised.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flyco/prediction/normalisation.hpp"

namespace flyco::prediction {

struct SurfaceLimits {
  static constexpr std::size_t kMaxPoints = 65536;
  static constexpr std::size_t kMaxVertices = 65536;
  static constexpr std::size_t kMaxTriangles = 131072;
};

struct PredictedSurface {
  std::vector<Eigen::Vector3f> points;    // dense completed surface
  std::vector<Eigen::Vector3f> vertices;  // mesh
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

enum class ResponseStatus : std::uint8_t { kOk = 0, kPredictorFailed = 1 };

struct PredictionResponse {
  std::uint64_t request_id = 0;  // the request this answers
  ResponseStatus status = ResponseStatus::kOk;
  std::string message;           // why, when not ok
  std::string predictor;         // which back end answered ("geometric", "onnx:<file>")
  float compute_ms = 0;          // ground-side prediction + densification + meshing
  Normalisation normalisation;   // echoed from the request
  PredictedSurface surface;      // normalised frame
};

// Moves a normalised surface into the world frame (the inverse of Eq. 5).
void denormalise(const Normalisation& n, PredictedSurface& surface);

}  // namespace flyco::prediction
