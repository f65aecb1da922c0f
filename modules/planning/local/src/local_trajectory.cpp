// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/local_trajectory.hpp"

#include <algorithm>

namespace flyco::planning {

double LocalTrajectory::total_duration() const {
  double total = 0;
  for (std::uint32_t i = 0; i < pieces; ++i) total += durations[i];
  return total;
}

bool store_trajectory(const MincoSnap& trajectory, platform::Nanos t_start, LocalTrajectory& out) {
  const std::size_t pieces = trajectory.pieces();
  if (pieces == 0 || pieces > LocalTrajectory::kMaxPieces) return false;
  out.mode = TrajectoryMode::kFollow;
  out.t_start = t_start;
  out.pieces = std::uint32_t(pieces);
  const auto& c = trajectory.coefficients();
  for (std::size_t i = 0; i < pieces; ++i) {
    out.durations[i] = trajectory.durations()[Eigen::Index(i)];
    for (int j = 0; j < MincoSnap::kCoefficients; ++j)
      for (int d = 0; d < MincoSnap::kDim; ++d)
        out.coefficients[i * LocalTrajectory::kPieceWords + std::size_t(j * MincoSnap::kDim + d)] =
            c(Eigen::Index(i) * MincoSnap::kCoefficients + j, d);
  }
  return true;
}

TrajectorySample sample_trajectory(const LocalTrajectory& trajectory, double t) {
  TrajectorySample s;
  if (trajectory.pieces == 0) return s;
  std::uint32_t piece = 0;
  t = std::max(t, 0.0);
  while (piece + 1 < trajectory.pieces && t > trajectory.durations[piece]) t -= trajectory.durations[piece++];
  if (t >= trajectory.durations[piece]) {
    t = trajectory.durations[piece];
    s.finished = piece + 1 == trajectory.pieces;
  }
  // Horner on the value and the first three derivatives of each channel.
  const double* c = &trajectory.coefficients[piece * LocalTrajectory::kPieceWords];
  double value[MincoSnap::kDim] = {}, first[MincoSnap::kDim] = {}, second[MincoSnap::kDim] = {}, third[MincoSnap::kDim] = {};
  for (int j = MincoSnap::kCoefficients - 1; j >= 0; --j)
    for (int d = 0; d < MincoSnap::kDim; ++d) {
      third[d] = third[d] * t + 3 * second[d];
      second[d] = second[d] * t + 2 * first[d];
      first[d] = first[d] * t + value[d];
      value[d] = value[d] * t + c[j * MincoSnap::kDim + d];
    }
  s.position = {value[0], value[1], value[2]};
  s.pitch = value[3];
  s.heading = value[4];
  if (!s.finished) {  // past the end the reference rests at the end point
    s.velocity = {first[0], first[1], first[2]};
    s.acceleration = {second[0], second[1], second[2]};
    s.jerk = {third[0], third[1], third[2]};
    s.pitch_rate = first[3];
    s.heading_rate = first[4];
    s.angle_acceleration = {second[3], second[4]};
    s.angle_jerk = {third[3], third[4]};
  }
  return s;
}

}  // namespace flyco::planning
