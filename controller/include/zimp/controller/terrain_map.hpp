#pragma once
// The ground height from the OctoMap on ZIMP_TERRAIN (the voxels of the terrain, as the simulator
// or a mapping node publishes them), for the footholds. Immutable once built.

#include <memory>
#include <optional>
#include <string>

#include "zimp/terrain_t.hpp"

namespace octomap {
class OcTree;
}

namespace zimp::controller {

class TerrainMap {
 public:
  // Parses the octree bytes; nullopt with `error` set when they are not a readable binary octree.
  static std::optional<TerrainMap> from_message(const terrain_t& msg, std::string& error);

  // Top of the highest occupied voxel in the column at (x, y); nullopt outside the map.
  std::optional<double> height_at(double x, double y) const;
  double resolution() const;

 private:
  explicit TerrainMap(std::shared_ptr<const octomap::OcTree> tree);
  std::shared_ptr<const octomap::OcTree> tree_;
  double z_min_ = 0.0, z_max_ = 0.0;
};

}  // namespace zimp::controller
