// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/mission_octree.hpp"

#include <octomap/OcTree.h>

#include <cstdio>
#include <filesystem>

namespace flyco::mapping {
namespace {

// OctoMap's keys are voxel indices offset by 2^15, with voxels [k res, (k + 1) res) as
// OccupancyMap's, so a voxel maps to a key without going through coordinates.
constexpr int kKeyOffset = 1 << 15;

bool key_of(const Eigen::Vector3i& v, octomap::OcTreeKey& key) {
  for (int a = 0; a < 3; ++a) {
    const int k = v[a] + kKeyOffset;
    if (k < 0 || k >= 2 * kKeyOffset) return false;
    key[unsigned(a)] = octomap::key_type(k);
  }
  return true;
}

platform::Status write_tree(octomap::OcTree& tree, const std::string& path) {
  const std::string partial = path + ".partial";
  tree.updateInnerOccupancy();
  if (!tree.writeBinary(partial)) {
    std::remove(partial.c_str());
    return platform::Status::error(path + ": cannot write the octree");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) return platform::Status::error(path + ": " + ec.message());
  return platform::Status::ok();
}

}  // namespace

MissionOctree::MissionOctree(double resolution)
    : map_(std::make_unique<octomap::OcTree>(resolution)), target_(std::make_unique<octomap::OcTree>(resolution)) {}

MissionOctree::~MissionOctree() = default;

AbsorbStats MissionOctree::absorb(OccupancyMap& map) {
  AbsorbStats stats;
  map.drain_dirty([&](const VoxelSnapshot& v) {
    octomap::OcTreeKey key;
    if (!key_of(v.voxel, key)) {
      ++stats.outside;
      return;
    }
    map_->setNodeValue(key, v.log_odds, /*lazy_eval=*/true);
    ++stats.voxels;
  });
  return stats;
}

AbsorbStats MissionOctree::absorb_targets(const TargetMap& targets) {
  AbsorbStats stats;
  targets.export_voxels(scratch_);
  target_->clear();
  for (const TargetVoxel& t : scratch_) {
    octomap::OcTreeKey key;
    if (!target_->coordToKeyChecked(octomap::point3d(t.centre.x(), t.centre.y(), t.centre.z()), key)) {
      ++stats.outside;
      continue;
    }
    // The target share becomes the occupancy probability, so the file keeps the confidence.
    target_->setNodeValue(key, octomap::logodds(std::clamp(double(t.share), 0.51, 0.99)), true);
    ++stats.voxels;
  }
  return stats;
}

platform::Status MissionOctree::write(const std::string& stem) {
  if (platform::Status s = write_tree(*map_, stem + ".bt"); !s) return s;
  return write_tree(*target_, stem + "_target.bt");
}

namespace {
std::size_t occupied_leaves_of(const octomap::OcTree& tree) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) ++n;
  return n;
}
}  // namespace

std::size_t MissionOctree::occupied_leaves() const { return occupied_leaves_of(*map_); }
std::size_t MissionOctree::target_leaves() const { return occupied_leaves_of(*target_); }

bool MissionOctree::log_odds_at(const Eigen::Vector3f& p, float& log_odds) const {
  const octomap::OcTreeNode* node = map_->search(double(p.x()), double(p.y()), double(p.z()));
  if (node == nullptr) return false;
  log_odds = node->getLogOdds();
  return true;
}

}  // namespace flyco::mapping
