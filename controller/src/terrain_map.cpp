#include "zimp/controller/terrain_map.hpp"

#include <octomap/OcTree.h>

#include <sstream>

namespace zimp::controller {

TerrainMap::TerrainMap(std::shared_ptr<const octomap::OcTree> tree) : tree_(std::move(tree)) {
  double x = 0, y = 0;
  tree_->getMetricMin(x, y, z_min_);
  tree_->getMetricMax(x, y, z_max_);
}

std::optional<TerrainMap> TerrainMap::from_message(const terrain_t& msg, std::string& error) {
  if (msg.n_bytes <= 0 || static_cast<std::size_t>(msg.n_bytes) != msg.octree.size()) {
    error = "ZIMP_TERRAIN seq " + std::to_string(msg.seq) + ": n_bytes does not match the octree";
    return std::nullopt;
  }
  auto tree = std::make_shared<octomap::OcTree>(msg.resolution > 0 ? msg.resolution : 0.02);
  std::stringstream in(std::string(msg.octree.begin(), msg.octree.end()));
  if (!tree->readBinary(in) || tree->size() == 0) {
    error = "ZIMP_TERRAIN seq " + std::to_string(msg.seq) + ": not a readable binary octree";
    return std::nullopt;
  }
  return TerrainMap(std::move(tree));
}

double TerrainMap::resolution() const { return tree_->getResolution(); }

std::optional<double> TerrainMap::height_at(double x, double y) const {
  const double res = tree_->getResolution();
  // Walk the column down from the top of the map, one voxel at a time.
  for (double z = z_max_ - 0.5 * res; z >= z_min_; z -= res) {
    const octomap::OcTreeNode* node = tree_->search(x, y, z);
    if (node != nullptr && tree_->isNodeOccupied(node)) {
      const octomap::OcTreeKey key = tree_->coordToKey(x, y, z);
      return tree_->keyToCoord(key[2]) + 0.5 * res;
    }
  }
  return std::nullopt;
}

}  // namespace zimp::controller
