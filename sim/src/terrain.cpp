#include "zimp/sim/terrain.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace zimp::sim {
namespace {

// splitmix64: a fixed integer hash, so a seed means the same terrain on every machine and
// standard library (std distributions are implementation-defined).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [-1, 1] for control point (i, j).
double control_value(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  const std::uint64_t h = mix(seed ^ mix(static_cast<std::uint64_t>(i) * 0x100000001b3ULL ^ mix(static_cast<std::uint64_t>(j))));
  return 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
}

// Uniform in [0, 1) for block (i, j), the k-th of its random numbers.
double block_value(std::uint64_t seed, std::int64_t i, std::int64_t j, std::uint64_t k) {
  return 0.5 * (control_value(mix(seed ^ mix(k)), i, j) + 1.0);
}

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// The top of the block under (x, y): its height at its centre, tilted by up to block_tilt_deg in
// a random direction, within [0, block_height].
double block_height_at(const TerrainSpec& s, double x, double y) {
  const double fi = std::floor(x / s.block_size), fj = std::floor(y / s.block_size);
  const auto i = static_cast<std::int64_t>(fi), j = static_cast<std::int64_t>(fj);
  const double centre_height = s.block_height * block_value(s.seed, i, j, 1);
  const double tilt = s.block_tilt_deg * M_PI / 180.0 * block_value(s.seed, i, j, 2);
  const double heading = 2.0 * M_PI * block_value(s.seed, i, j, 3);
  const double dx = x - (fi + 0.5) * s.block_size, dy = y - (fj + 0.5) * s.block_size;
  const double h = centre_height + std::tan(tilt) * (std::cos(heading) * dx + std::sin(heading) * dy);
  return std::clamp(h, 0.0, s.block_height);
}

// Value noise: random heights on a grid of spacing `wavelength`, smoothly interpolated.
double value_noise(const TerrainSpec& s, double x, double y) {
  const double u = x / s.wavelength, v = y / s.wavelength;
  const double fu = std::floor(u), fv = std::floor(v);
  const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
  const double tu = smooth(u - fu), tv = smooth(v - fv);
  const double a = control_value(s.seed, i, j), b = control_value(s.seed, i + 1, j);
  const double c = control_value(s.seed, i, j + 1), d = control_value(s.seed, i + 1, j + 1);
  return (a * (1 - tu) + b * tu) * (1 - tv) + (c * (1 - tu) + d * tu) * tv;
}

constexpr double kBlendWidth = 0.3;  // m over which the flat start area blends into the rough

HeightMap read_height_csv(const TerrainSpec& spec) {
  std::ifstream in(spec.file);
  if (!in) throw std::runtime_error(spec.file + ": cannot read the terrain height map");
  HeightMap map;
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string cell;
    int cols = 0;
    while (std::getline(cells, cell, ',')) {
      try {
        std::size_t used = 0;
        const double h = std::stod(cell, &used);
        if (!std::isfinite(h)) throw std::invalid_argument("not finite");
        map.heights.push_back(h);
      } catch (const std::exception&) {
        throw std::runtime_error(spec.file + ": row " + std::to_string(row + 1) + ", column " + std::to_string(cols + 1) +
                                 ": not a number");
      }
      ++cols;
    }
    if (map.cols == 0) map.cols = cols;
    if (cols != map.cols) throw std::runtime_error(spec.file + ": row " + std::to_string(row + 1) + ": expected " +
                                                   std::to_string(map.cols) + " columns");
    ++row;
  }
  map.rows = row;
  if (map.rows < 2 || map.rows != map.cols) {
    throw std::runtime_error(spec.file + ": expected a square grid of at least 2 x 2 heights");
  }
  map.cell = spec.cell;
  map.half_size = 0.5 * (map.cols - 1) * spec.cell;
  return map;
}

}  // namespace

const char* to_string(TerrainKind k) {
  switch (k) {
    case TerrainKind::Flat: return "flat";
    case TerrainKind::Rough: return "rough";
    case TerrainKind::Blocks: return "blocks";
    case TerrainKind::File: return "file";
  }
  return "?";
}

double HeightMap::min() const { return heights.empty() ? 0.0 : *std::min_element(heights.begin(), heights.end()); }
double HeightMap::max() const { return heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end()); }

double HeightMap::height_at(double x, double y) const {
  if (rows == 0) return 0.0;
  const double u = std::clamp((x + half_size) / cell, 0.0, cols - 1.0);
  const double v = std::clamp((y + half_size) / cell, 0.0, rows - 1.0);
  const int c0 = std::min(static_cast<int>(u), cols - 2), r0 = std::min(static_cast<int>(v), rows - 2);
  const double tu = u - c0, tv = v - r0;
  return (at(r0, c0) * (1 - tu) + at(r0, c0 + 1) * tu) * (1 - tv) + (at(r0 + 1, c0) * (1 - tu) + at(r0 + 1, c0 + 1) * tu) * tv;
}

HeightMap make_height_map(const TerrainSpec& spec) {
  if (spec.kind == TerrainKind::Flat) return {};
  if (spec.kind == TerrainKind::File) return read_height_csv(spec);
  HeightMap map;
  map.cell = spec.cell;
  map.cols = map.rows = static_cast<int>(std::lround(2.0 * spec.half_size / spec.cell)) + 1;
  map.half_size = 0.5 * (map.cols - 1) * spec.cell;
  map.heights.resize(static_cast<std::size_t>(map.rows * map.cols));
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const double x = -map.half_size + c * map.cell, y = -map.half_size + r * map.cell;
      const double blend = smooth(std::clamp((std::hypot(x, y) - spec.flat_radius) / kBlendWidth, 0.0, 1.0));
      const double h = spec.kind == TerrainKind::Blocks ? block_height_at(spec, x, y) : spec.amplitude * value_noise(spec, x, y);
      map.heights[static_cast<std::size_t>(r * map.cols + c)] = blend * h;
    }
  }
  return map;
}

namespace {
octomap::OcTree make_tree(const HeightMap& map, double resolution, double flat_half_size) {
  octomap::OcTree tree(resolution);
  const double half = map.rows > 0 ? map.half_size : flat_half_size;
  const double bottom = (map.rows > 0 ? map.min() : 0.0) - resolution;
  // Sample at voxel centres: points on voxel boundaries would fall on either side by rounding
  // and leave columns empty.
  const int n = static_cast<int>(std::ceil(2.0 * half / resolution));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = -half + (i + 0.5) * resolution, y = -half + (j + 0.5) * resolution;
      const double top = map.height_at(x, y);
      for (double z = top - 0.5 * resolution; z >= bottom; z -= resolution) {
        tree.updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), true, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  return tree;
}
// The .bt format as octomap::OcTree::writeBinary writes it (header lines, then the nodes), done
// here because Debian's OctoMap reports progress on stderr from inside writeBinary.
void write_bt(octomap::OcTree& tree, std::ostream& s) {
  tree.toMaxLikelihood();
  tree.prune();
  s << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres " << tree.getResolution() << "\ndata\n";
  if (tree.getRoot() != nullptr) tree.writeBinaryNode(s, tree.getRoot());
}

}  // namespace

std::vector<std::uint8_t> terrain_octree_bytes(const HeightMap& map, double resolution, double flat_half_size) {
  octomap::OcTree tree = make_tree(map, resolution, flat_half_size);
  std::stringstream out;
  write_bt(tree, out);
  const std::string bytes = out.str();
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

std::string describe(const TerrainSpec& s) {
  std::ostringstream d;
  d << "sim:" << to_string(s.kind);
  if (s.kind == TerrainKind::Rough) d << " seed=" << s.seed << " amplitude=" << s.amplitude << " wavelength=" << s.wavelength;
  if (s.kind == TerrainKind::Blocks) {
    d << " seed=" << s.seed << " block_size=" << s.block_size << " block_height=" << s.block_height
      << " block_tilt_deg=" << s.block_tilt_deg;
  }
  if (s.kind == TerrainKind::File) d << " file=" << s.file;
  return d.str();
}

}  // namespace zimp::sim
