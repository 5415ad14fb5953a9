#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::planner {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "sfrida_files_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

Plan sample_plan() {
  Plan p;
  p.seed = 42;
  p.palette = {{0.1, 0.2, 0.3}, {0.9, 0.8, 0.1}};
  p.objectives = {{"target_l2", 1.0, "assets/targets/sunset.png"}};
  p.strokes.push_back(Stroke{.x = 0.01, .y = 0.02, .angle = 0.3, .length = 0.03, .bend = 0.01, .z = 0.5,
                             .color = {0.1, 0.2, 0.3}, .palette_index = 0});
  p.strokes.push_back(Stroke{.x = 0.2, .y = 0.1, .angle = -1.0 / 3.0, .length = 0.0123456789, .bend = -0.004,
                             .z = 0.95, .color = {0.123456789, 0.5, 1.0 / 7.0}, .alpha = 0.1});
  return p;
}

std::string expect_input_error(const nlohmann::json& j) {
  try {
    (void)plan_from_json(j, "plan.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return {};
}

}  // namespace

TEST(PlanFile, WriteReadWriteIsByteIdentical) {
  const auto a = temp("a.json"), b = temp("b.json");
  write_plan(a, sample_plan());
  const Plan back = read_plan(a);
  EXPECT_EQ(back, sample_plan());
  write_plan(b, back);
  EXPECT_EQ(slurp(a), slurp(b));
}

TEST(PlanFile, StrictReaderNamesPathAndValue) {
  const nlohmann::json good = to_json(sample_plan());
  {
    auto j = good;
    j["strokes"][1]["length"] = 0.4;
    const auto msg = expect_input_error(j);
    EXPECT_NE(msg.find("plan.json: strokes[1].length = 0.4: must be in [0.0025, 0.1] m"), std::string::npos) << msg;
  }
  {
    auto j = good;
    j["strokes"][0]["colour"] = "red";
    EXPECT_NE(expect_input_error(j).find("strokes[0].colour = \"red\": unknown field"), std::string::npos);
  }
  {
    auto j = good;
    j["version"] = 2;
    EXPECT_NE(expect_input_error(j).find("version = 2"), std::string::npos);
  }
  {
    auto j = good;
    j["format"] = "sfrida.trajectory";
    EXPECT_NE(expect_input_error(j).find("format"), std::string::npos);
  }
  {
    auto j = good;
    j["strokes"][1]["z"] = "deep";
    EXPECT_NE(expect_input_error(j).find("strokes[1].z = \"deep\": must be a number"), std::string::npos);
  }
  {
    auto j = good;
    j["strokes"] = nlohmann::json::array();
    EXPECT_NE(expect_input_error(j).find("strokes = []: must not be empty"), std::string::npos);
  }
  {
    auto j = good;
    j["strokes"][0]["bend"] = 0.029;  // longer than the stroke (0.03 m) allows? no: 0.029 < 0.03 ok
    j["strokes"][1]["bend"] = 0.02;   // |bend| > length 0.0123
    EXPECT_NE(expect_input_error(j).find("strokes[1].bend = 0.02"), std::string::npos);
  }
  {
    auto j = good;
    j["palette"][1] = {0.5, 1.5, 0.2};
    EXPECT_NE(expect_input_error(j).find("palette[1][1] = 1.5"), std::string::npos);
  }
  {
    auto j = good;
    j["strokes"][0]["palette_index"] = 7;
    EXPECT_NE(expect_input_error(j).find("strokes[0].palette_index = 7"), std::string::npos);
  }
}

TEST(PlanFile, MissingAndCorruptFilesAreInputErrors) {
  EXPECT_THROW((void)read_plan(temp("does_not_exist.json")), InputError);
  write_file_atomic(temp("corrupt.json"), "{ \"format\": ");
  try {
    (void)read_plan(temp("corrupt.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
}

TEST(BrushModelFile, DefaultShipsAndRoundTrips) {
  const auto shipped = read_brush_model(std::filesystem::path(SFRIDA_SOURCE_DIR) / "models/brush_model.json");
  EXPECT_EQ(shipped.brush, BrushModel{}.brush);
  EXPECT_EQ(shipped, BrushModel{});  // the shipped file (version 1) holds the in-code defaults
  BrushModel m;
  m.width_max = 0.0123;
  m.start_offset = -0.0011;
  m.start_depth = 0.35;
  m.end_depth = 0.05;
  m.depth_lead = 0.003;
  m.touchdown_width = 1.3;
  m.liftoff_length = 0.005;
  m.trail_length = -0.008;
  m.calibration = BrushCalibration{"runs/cal", 36, 12, 0.41, 0.77};
  const auto a = temp("bm_a.json"), b = temp("bm_b.json");
  write_brush_model(a, m);
  EXPECT_EQ(read_brush_model(a), m);
  write_brush_model(b, read_brush_model(a));
  EXPECT_EQ(slurp(a), slurp(b));
}

TEST(BrushModelFile, RejectsOutOfRangeAndUnknown) {
  auto j = to_json(BrushModel{});
  j["opacity"] = 1.5;
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j = to_json(BrushModel{});
  j["width_max"] = 0.001;  // below width_min
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j = to_json(BrushModel{});
  j["stiffness"] = 3;
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j = to_json(BrushModel{});
  j["start_offset"] = 0.05;  // beyond 20 mm
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j = to_json(BrushModel{});
  j["trail_length"] = -0.04;  // beyond 30 mm
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j = to_json(BrushModel{});
  j["touchdown_length"] = 0.0;  // a taper needs a length
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  // Version 2 has no tapers and no off-tracking; without them it loads as
  // the neutral values, which are the version 2 model exactly.
  j = to_json(BrushModel{});
  j["version"] = 2;
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  for (const char* f :
       {"touchdown_width", "touchdown_length", "liftoff_width", "liftoff_length", "trail_length", "trail_bend_limit"})
    j.erase(f);
  EXPECT_EQ(brush_model_from_json(j, "bm.json"), BrushModel{});
  j["version"] = 1;  // version 1 has no start_offset, start_depth, end_depth
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
  j.erase("start_offset");
  j.erase("start_depth");
  j.erase("end_depth");
  j.erase("depth_lead");
  EXPECT_EQ(brush_model_from_json(j, "bm.json"), BrushModel{});
  j["version"] = 4;
  EXPECT_THROW((void)brush_model_from_json(j, "bm.json"), InputError);
}

TEST(AtomicFile, UnwritableFolderIsAnInputErrorAndLeavesNothing) {
  EXPECT_THROW(write_file_atomic("/proc/sfrida_cannot_write_here/x.json", "{}"), InputError);
  EXPECT_FALSE(std::filesystem::exists("/proc/sfrida_cannot_write_here/x.json"));
}

}  // namespace sfrida::planner
