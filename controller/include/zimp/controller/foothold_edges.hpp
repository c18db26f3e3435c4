#pragma once
// Footholds kept off the terrain's edges. A foot centred within its radius of a step lands on
// both sides of it, slides off the corner and the support loses that foot for a moment
// (lab_rough_terrain: the rear right foot on a block edge, 6 ms without contact, the margin at
// -0.058 m). The map knows edges only as well as its cells: an edge is the side shared by two
// neighbouring columns whose heights differ by at least `step`.

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/terrain_map.hpp"

namespace zimp::controller {

// Distance (xy) from `xy` to the nearest edge of the map within `reach` of it; `reach` when
// there is none that close. Columns outside the map have no edges.
double distance_to_edge(const TerrainMap& map, const Vec2& xy, double step, double reach);

// The point nearest `xy` (within `edges.search` m, on a grid of half the map's cell) that is at
// least `edges.clearance` from every edge; `xy` itself when it already is, and the candidate
// farthest from the edges when none is clear. Off (xy unchanged) when clearance is 0.
Vec2 foothold_off_edges(const TerrainMap& map, const Vec2& xy, const FootholdEdgeParams& edges);

}  // namespace zimp::controller
