#pragma once
// The ground under the simulated robot: flat, rough from a seed, tilted blocks from a seed (the
// lab's rough-terrain task), or a height map from a file.
// One HeightMap feeds both the MuJoCo height field and the OctoMap the controller and checks see.

#include <cstdint>
#include <string>
#include <vector>

namespace zimp::sim {

enum class TerrainKind { Flat, Rough, Blocks, File };
const char* to_string(TerrainKind k);

struct TerrainSpec {
  TerrainKind kind = TerrainKind::Flat;
  std::uint64_t seed = 0;      // rough
  double amplitude = 0.0;      // rough: peak height above or below the mean, m
  double wavelength = 0.5;     // rough: spacing of the random control points, m
  double block_size = 0.3;     // blocks: side of each square block, m
  double block_height = 0.1;   // blocks: a block's top is between 0 and this high at its centre, m
  double block_tilt_deg = 10;  // blocks: a block's top is tilted by up to this, in a random direction
  double half_size = 6.0;      // the map covers [-half_size, half_size]^2 around the start, m
  double cell = 0.04;          // grid spacing, m (finer gives more contacts per foot and a slower plant)
  double flat_radius = 0.6;    // rough, blocks: blended to flat within this radius of the start (standing up)
  std::string file;            // file: CSV of heights (rows along y, columns along x), m
};

// Heights on a square grid centred on the world origin: height(row, col) at
// x = -half_size + col * cell, y = -half_size + row * cell.
struct HeightMap {
  int rows = 0;
  int cols = 0;
  double half_size = 0.0;
  double cell = 0.0;
  std::vector<double> heights;  // row-major

  double at(int row, int col) const { return heights[static_cast<std::size_t>(row * cols + col)]; }
  double min() const;
  double max() const;
  double height_at(double x, double y) const;  // bilinear, clamped to the map
};

// Flat: nullopt-like empty map (rows == 0). Rough: smooth value noise from the seed. Blocks: a
// grid of square blocks, each a plane at a random height and tilt, clipped to [0, block_height]
// (its edges are one cell wide). The same seed gives the same map on every machine (our own
// integer generator, no std distributions).
// File: reads the CSV; throws std::runtime_error "FILE: ..." when it cannot.
HeightMap make_height_map(const TerrainSpec& spec);

// The terrain as OctoMap binary octree bytes (the body of a .bt file): every cell's surface voxel
// and the voxels below it down to the map's lowest point, at `resolution`. Flat ground is a slab
// at z = 0 of the same extent.
std::vector<std::uint8_t> terrain_octree_bytes(const HeightMap& map, double resolution, double flat_half_size);

std::string describe(const TerrainSpec& spec);  // "sim:flat", "sim:rough seed=3 amplitude=0.03 ..."

}  // namespace zimp::sim
