// SPDX-License-Identifier: Apache-2.0
#pragma once
// The surface predictor behind the ground service and the onboard fallback. Input and output
// follow the paper's contract (P_tar, I_tar, g_tar, h_text -> completed surface, normalised
// frame of Eq. 5), so a learned back end drops in beside the geometric one.
#include <string>

#include "flyco/platform/status.hpp"
#include "flyco/prediction/predicted_surface.hpp"
#include "flyco/prediction/prediction_request.hpp"

namespace flyco::prediction {

class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual std::string name() const = 0;
  // `out` in the request's normalised frame: dense points (spacing near rho_min once
  // denormalised) and a closed mesh for the planner. Errors say why nothing was predicted.
  virtual platform::Status predict(const PredictionRequest& request, PredictedSurface& out) = 0;
};

}  // namespace flyco::prediction
