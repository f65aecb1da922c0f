// SPDX-License-Identifier: Apache-2.0
#pragma once
// The paper's surface prediction scores (Table "Zero-shot surface prediction"): both shapes
// put in the ground truth's unit sphere (its centroid, its largest radius), then the L1
// Chamfer distance (mean of the two directed mean nearest-neighbour distances, x 1000) and
// the F-score at tau = 0.01 (harmonic mean of the share of predicted points within tau of the
// truth and of true points within tau of the prediction).
#include <random>
#include <span>
#include <vector>

#include "flyco/planning/point_kd_tree.hpp"

namespace flyco::bench {

struct ShapeScore {
  double chamfer_l1_x1000 = 0;
  double fscore = 0;
  double precision_x1000 = 0;  // mean distance from prediction to truth, x 1000
  double recall_x1000 = 0;     // mean distance from truth to prediction, x 1000
};

inline std::vector<Eigen::Vector3f> random_subset(std::span<const Eigen::Vector3f> points, std::size_t n, std::uint32_t seed) {
  std::vector<Eigen::Vector3f> out(points.begin(), points.end());
  if (out.size() <= n) return out;
  std::mt19937 rng(seed);
  std::shuffle(out.begin(), out.end(), rng);
  out.resize(n);
  return out;
}

// Area-uniform samples of a triangle mesh.
inline std::vector<Eigen::Vector3f> sample_mesh(std::span<const Eigen::Vector3f> v, std::span<const std::array<std::uint32_t, 3>> t,
                                                std::size_t n, std::uint32_t seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& tri : t) {
    total += 0.5 * double((v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).norm());
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3f> out;
  if (t.empty() || total <= 0) return out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pick(0, total);
  std::uniform_real_distribution<float> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& tri = t[std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick(rng)) - cumulative.begin())];
    const float a = std::sqrt(u(rng)), b = u(rng);
    out.push_back((1 - a) * v[tri[0]] + a * (1 - b) * v[tri[1]] + a * b * v[tri[2]]);
  }
  return out;
}

class ShapeScorer {
 public:
  explicit ShapeScorer(std::span<const Eigen::Vector3f> truth) {
    centre_ = Eigen::Vector3f::Zero();
    for (const auto& p : truth) centre_ += p;
    centre_ /= float(truth.size());
    for (const auto& p : truth) radius_ = std::max(radius_, (p - centre_).norm());
    for (const auto& p : truth) truth_.push_back(normalised(p));
    truth_tree_.build(truth_);
  }
  ShapeScore score(std::span<const Eigen::Vector3f> predicted, float tau = 0.01F) const {
    std::vector<Eigen::Vector3f> pred;
    for (const auto& p : predicted) pred.push_back(normalised(p));
    ShapeScore s;
    if (pred.empty()) return {1000.0, 0.0};
    planning::PointKdTree pred_tree;
    pred_tree.build(pred);
    double to_truth = 0, to_pred = 0;
    std::size_t precise = 0, recalled = 0;
    for (const auto& p : pred) {
      const float d = (truth_[truth_tree_.nearest(p)] - p).norm();
      to_truth += d;
      precise += d < tau ? 1 : 0;
    }
    for (const auto& g : truth_) {
      const float d = (pred[pred_tree.nearest(g)] - g).norm();
      to_pred += d;
      recalled += d < tau ? 1 : 0;
    }
    s.precision_x1000 = 1000.0 * to_truth / double(pred.size());
    s.recall_x1000 = 1000.0 * to_pred / double(truth_.size());
    s.chamfer_l1_x1000 = 0.5 * (s.precision_x1000 + s.recall_x1000);
    const double precision = double(precise) / double(pred.size()), recall = double(recalled) / double(truth_.size());
    s.fscore = precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0;
    return s;
  }

 private:
  Eigen::Vector3f normalised(const Eigen::Vector3f& p) const { return (p - centre_) / radius_; }
  Eigen::Vector3f centre_;
  float radius_ = 0;
  std::vector<Eigen::Vector3f> truth_;
  planning::PointKdTree truth_tree_;
};

}  // namespace flyco::bench
