#include "sfrida/calibration/calibrate_strokes.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sfrida/core/error.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::sim {
namespace {

// Clearance between neighbouring regions, so rounding never makes them touch [m].
constexpr double kGap = 0.0005;

/// Centreline bounding box of a horizontal stroke (angle 0) started at the origin.
CanvasRect local_box(double length, double bend) {
  // The cubic through (0,0), (L/3,b), (2L/3,b), (L,0) peaks at 0.75 b.
  const double peak = 0.75 * bend;
  return {0.0, std::min(0.0, peak), length, std::max(0.0, peak)};
}

bool rect_near_marker(const CanvasRect& r, const CanvasSize& canvas, const MarkerLayout& markers) {
  for (const auto& g : canvas_marker_geometry(canvas, markers)) {
    const CanvasRect m{g.corners_C[3].x(), g.corners_C[3].y(), g.corners_C[1].x(), g.corners_C[1].y()};
    if (r.overlaps(m)) return true;
  }
  return false;
}

/// Paints the strokes of one checkerboard colour first (row + place in the
/// row even), then the others: a stroke's neighbours along its row are then
/// in other photo batches than itself, unless a batch holds the end of one
/// colour and the start of the other (far apart on the canvas). A tuft that
/// lands or lifts off past its region (the soft tuft does, by millimetres)
/// then lays its spill on a neighbour's region only after that neighbour's
/// photo, or before it, where the "before" photo holds it
/// (docs/calibration.md#the-calibration-stroke-set).
void paint_in_checkerboard_order(std::vector<planner::Stroke>& strokes, const std::vector<int>& parity) {
  std::vector<planner::Stroke> ordered;
  ordered.reserve(strokes.size());
  for (int p : {0, 1})
    for (std::size_t k = 0; k < strokes.size(); ++k)
      if (parity[k] == p) ordered.push_back(strokes[k]);
  strokes = std::move(ordered);
}

}  // namespace

CanvasRect stroke_region(const planner::Stroke& stroke, const CanvasSize& canvas, double margin) {
  CanvasRect r{1e9, 1e9, -1e9, -1e9};
  for (const auto& p : planner::sample_centerline(stroke, 33)) {
    r.x0 = std::min(r.x0, p.x());
    r.y0 = std::min(r.y0, p.y());
    r.x1 = std::max(r.x1, p.x());
    r.y1 = std::max(r.y1, p.y());
  }
  return {std::max(0.0, r.x0 - margin), std::max(0.0, r.y0 - margin), std::min(canvas.width, r.x1 + margin),
          std::min(canvas.height, r.y1 + margin)};
}

CalibrationGrid calibration_grid_of_size(int lengths, int bends, int depths) {
  const std::string file = "calibration grid";
  require_integer_in_range(lengths, CalibrationGridLimits::lengths, file, "lengths");
  require_integer_in_range(bends, CalibrationGridLimits::bends, file, "bends");
  require_integer_in_range(depths, CalibrationGridLimits::depths, file, "depths");
  const auto spread = [](int n, double lo, double hi) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1));
    return v;
  };
  CalibrationGrid g;
  g.lengths = spread(lengths, 0.015, 0.045);
  g.bends = bends == 1 ? std::vector<double>{0.0} : spread(bends, -0.006, 0.006);
  g.depths = spread(depths, 0.2, 0.95);
  return g;
}

planner::Plan make_calibration_plan(const CalibrationGrid& grid) {
  const std::string file = "calibration grid";
  if (grid.lengths.empty() || grid.bends.empty() || grid.depths.empty())
    throw InputError(file, "", "lengths, bends and depths must each have at least one value");
  struct Item {
    double length, bend, z;
    CanvasRect box;
  };
  std::vector<Item> items;
  for (double L : grid.lengths)
    for (double b : grid.bends)
      for (double z : grid.depths) {
        planner::Stroke s;
        s.length = L;
        s.bend = b;
        s.z = z;
        planner::Stroke c = s;
        planner::clamp_to_valid(c);
        if (c.length != L || c.bend != b || c.z != z)
          throw InputError(file, "", "stroke length " + format_number(L) + " m, bend " + format_number(b) +
                                         " m, depth " + format_number(z) + " is outside the valid stroke ranges");
        items.push_back({L, b, z, local_box(L, b)});
      }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.bend < b.bend; });
  // Shelf packing, top to bottom: rows of strokes with the same bend (so a
  // row's height is that of its strokes), left to right, each box grown by
  // the region margin; rows that reach a marker's height keep clear of it.
  const double m = grid.region_margin;
  const CanvasSize& cv = grid.canvas;
  planner::Plan plan;
  plan.canvas = cv;
  plan.brush = grid.brush;
  plan.palette = {grid.color};
  plan.seed = 0;
  plan.objectives = {{"calibration_grid", 1.0,
                      std::to_string(grid.lengths.size()) + "x" + std::to_string(grid.bends.size()) + "x" +
                          std::to_string(grid.depths.size())}};
  double row_top = cv.height;
  std::size_t i = 0;
  std::vector<int> parity;  // (row + column) % 2 of each placed stroke
  int row = 0;
  while (i < items.size()) {
    const double bend = items[i].bend;
    const double h = items[i].box.y1 - items[i].box.y0 + 2.0 * m;
    const double y_top = row_top, y_bottom = row_top - h;
    if (y_bottom < 0.0)
      throw InputError(file, "", "the " + std::to_string(items.size()) + " strokes do not fit the canvas (" +
                                     std::to_string(i) + " placed); use fewer or shorter strokes");
    double x = 0.0;
    bool placed_any = false;
    const std::size_t row_start = plan.strokes.size();
    while (i < items.size() && items[i].bend == bend) {
      const Item& it = items[i];
      const double w = it.box.x1 - it.box.x0 + 2.0 * m;
      CanvasRect r{x, y_bottom, x + w, y_top};
      // Slide right past the markers.
      while (rect_near_marker(r, cv, grid.markers) && r.x1 <= cv.width) {
        r.x0 += 0.001;
        r.x1 += 0.001;
      }
      if (r.x1 > cv.width) break;
      planner::Stroke s;
      s.x = r.x0 + m - it.box.x0;
      s.y = y_bottom + m - it.box.y0;
      s.angle = 0.0;
      s.length = it.length;
      s.bend = it.bend;
      s.z = it.z;
      s.color = grid.color;
      s.palette_index = 0;
      parity.push_back((row + static_cast<int>(plan.strokes.size() - row_start)) % 2);
      plan.strokes.push_back(s);
      x = r.x1 + kGap;
      placed_any = true;
      ++i;
    }
    if (!placed_any)
      throw InputError(file, "", "a stroke of length " + format_number(items[i].length) + " m does not fit a row");
    row_top = y_bottom - kGap;
    ++row;
  }
  paint_in_checkerboard_order(plan.strokes, parity);
  check_calibration_layout(plan, m, grid.markers, file);
  return plan;
}

void check_calibration_layout(const planner::Plan& plan, double margin, const MarkerLayout& markers, const std::string& file) {
  std::vector<CanvasRect> regions;
  for (const auto& s : plan.strokes) regions.push_back(stroke_region(s, plan.canvas, margin));
  for (std::size_t a = 0; a < regions.size(); ++a) {
    if (rect_near_marker(regions[a], plan.canvas, markers))
      throw InputError(file, "strokes[" + std::to_string(a) + "]", "its cut-out region touches a corner marker");
    for (std::size_t b = a + 1; b < regions.size(); ++b)
      if (regions[a].overlaps(regions[b]))
        throw InputError(file, "strokes[" + std::to_string(a) + "]",
                         "its cut-out region overlaps that of strokes[" + std::to_string(b) +
                             "]; calibration strokes must not overlap");
  }
}

}  // namespace sfrida::sim
