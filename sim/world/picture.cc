#include "sim/world/picture.h"

namespace cobot::sim {

SvgLayers worldLayers(const World& world, std::string title) {
  SvgLayers layers;
  layers.title = std::move(title);
  for (const auto& r : world.robots()) {
    SvgCircle c;
    c.centre = r.pose.position();
    c.radius = r.radius;
    c.colour = r.running ? "#1f77b4" : "#7f7f7f";  // a stopped robot's process is greyed out
    c.heading = r.pose.theta;
    c.label = r.id;
    layers.circles.push_back(std::move(c));
  }
  for (const auto& p : world.people()) {
    SvgCircle c;
    c.centre = p.pose.position();
    c.radius = p.radius;
    c.colour = "#ff7f0e";
    c.heading = p.pose.theta;
    c.label = p.id + " (" + std::string(toString(p.activity)) + ")";
    layers.circles.push_back(std::move(c));
  }
  return layers;
}

}  // namespace cobot::sim
