#include "sfrida/twin/brush_tuft.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

std::string num(double v) { return format_number(v); }

}  // namespace

std::vector<Eigen::Vector2d> bristle_roots(const BrushSpec& brush) {
  const int n = brush.bristle_count;
  const double radius = std::max(0.5 * brush.tuft_diameter - 0.5 * brush.bristle_diameter, 0.0);
  // Vogel's sunflower: equal area per bristle, deterministic, no clumps.
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector2d> roots;
  roots.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double r = radius * std::sqrt((k + 0.5) / n);
    const double t = golden * k;
    roots.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return roots;
}

std::string bristle_geom_name(int k, int s) { return "bristle" + std::to_string(k) + "_" + std::to_string(s); }

std::string brush_mjcf(const BrushSpec& brush, const TuftOptions& o) {
  const int segs = brush.segments_per_bristle;
  const double r = 0.5 * brush.bristle_diameter;
  const double root_radius = std::max(0.5 * brush.tuft_diameter - r, 1e-12);
  const double seg_mass = brush.tuft_mass / (brush.bristle_count * segs);
  std::ostringstream x;
  x << "<body name=\"brush\">\n";
  // Ferrule: a rigid cylinder from the flange face to the tuft root.
  x << "  <geom name=\"ferrule\" type=\"capsule\" fromto=\"0 0 " << num(0.5 * brush.ferrule_diameter) << " 0 0 "
    << num(brush.ferrule_length - 0.5 * brush.ferrule_diameter) << "\" size=\"" << num(0.5 * brush.ferrule_diameter)
    << "\" mass=\"0.03\" contype=\"2\" conaffinity=\"0\" rgba=\"0.62 0.62 0.66 1\"/>\n";
  const auto roots = bristle_roots(brush);
  for (int k = 0; k < brush.bristle_count; ++k) {
    // The point: outer bristles are shorter (docs/twin.md#the-pointed-tuft).
    const double rho = roots[k].norm() / root_radius;
    const double seg = (brush.tuft_length - brush.point_length * rho * rho) / segs;
    std::string indent = "  ";
    for (int s = 0; s < segs; ++s) {
      const double z0 = s == 0 ? brush.ferrule_length : seg;
      x << indent << "<body name=\"bristle" << k << "_" << s << "\" pos=\"" << (s == 0 ? num(roots[k].x()) : "0")
        << " " << (s == 0 ? num(roots[k].y()) : "0") << " " << num(z0) << "\">\n";
      for (const char* axis : {"1 0 0", "0 1 0"})
        x << indent << "  <joint type=\"hinge\" axis=\"" << axis << "\" stiffness=\"" << num(brush.bristle_stiffness)
          << "\" damping=\"" << num(brush.bristle_damping) << "\" armature=\"" << num(o.armature) << "\" range=\""
          << num(-o.max_bend) << " " << num(o.max_bend) << "\" limited=\"true\"/>\n";
      // The last capsule ends with its cap at the tuft tip.
      const double z1 = s == segs - 1 ? seg - r : seg;
      x << indent << "  <geom name=\"" << bristle_geom_name(k, s) << "\" type=\"capsule\" fromto=\"0 0 0 0 0 "
        << num(z1) << "\" size=\"" << num(r) << "\" mass=\"" << num(seg_mass)
        << "\" contype=\"1\" conaffinity=\"0\" condim=\"3\" friction=\"" << num(o.friction) << " 0.005 0.0001\" solref=\""
        << num(o.solref_time) << " 1\" rgba=\"0.85 0.75 0.55 1\"/>\n";
      indent += "  ";
    }
    for (int s = segs - 1; s >= 0; --s) {
      indent.resize(indent.size() - 2);
      x << indent << "</body>\n";
    }
  }
  x << "</body>\n";
  return x.str();
}

}  // namespace sfrida::sim
