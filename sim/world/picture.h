// A picture of the simulated world: its robots (with heading) and passers-by as layers over
// the map's SVG. Callers add what only they know (the robots' planned paths) before rendering.
#pragma once

#include "common/map_svg.h"
#include "sim/world/world.h"

#include <string>

namespace cobot::sim {

SvgLayers worldLayers(const World& world, std::string title = {});

}  // namespace cobot::sim
