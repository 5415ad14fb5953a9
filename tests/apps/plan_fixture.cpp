#include "apps/plan_fixture.hpp"

#include "sfrida/stroke/plan.hpp"

namespace sfrida::test {

std::filesystem::path write_three_stroke_plan(const std::filesystem::path& file) {
  planner::Plan plan;
  plan.palette = {{0.9, 0.1, 0.1}, {0.1, 0.1, 0.9}};
  for (int k = 0; k < 3; ++k) {
    planner::Stroke s;
    s.x = 0.06 + 0.05 * k;
    s.y = 0.08 + 0.02 * k;
    s.length = 0.03;
    s.angle = 0.5 * k;
    s.palette_index = k < 2 ? 0 : 1;
    s.color = plan.palette[*s.palette_index];
    plan.strokes.push_back(s);
  }
  planner::write_plan(file, plan);
  return file;
}

}  // namespace sfrida::test
