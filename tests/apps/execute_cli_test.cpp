// `sfrida execute` end to end: determinism, resume, video, bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

const char* kPlan = R"({"format":"sfrida.plan","version":1,"canvas":{"width":0.254,"height":0.2032},
"brush":"round_8mm","palette":[[0.1,0.2,0.7],[0.8,0.2,0.1]],
"strokes":[{"x":0.08,"y":0.1,"angle":0.3,"length":0.04,"bend":0.005,"z":0.5,"color":[0.1,0.2,0.7]},
{"x":0.15,"y":0.06,"angle":1.2,"length":0.03,"bend":0,"z":0.6,"color":[0.8,0.2,0.1]}],"seed":1,"objectives":[]})";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path plan_file(const std::string& name, const std::string& text = kPlan) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "plan.json", text);
  return dir / "plan.json";
}

TEST(ExecuteCli, TwoRunsGiveTheSameCanvasAndResumeMatches) {
  const fs::path plan = plan_file("det");
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b"), c = fresh_dir("det_c");
  auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", a.string(), "--no-video", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_sfrida({"execute", "--plan", plan.string(), "--out", b.string(), "--no-video", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string canvas = slurp(a / "canvas.png");
  ASSERT_FALSE(canvas.empty());
  EXPECT_EQ(canvas, slurp(b / "canvas.png")) << "two runs, different canvas.png";
  for (const char* f : {"painted.png", "scene.xml", "report.json", "log.txt"}) EXPECT_TRUE(fs::exists(a / f)) << f;
  // Interrupted after stroke 0 (checkpoint every stroke), then resumed.
  r = run_sfrida({"execute", "--plan", plan.string(), "--out", c.string(), "--no-video", "--quiet",
                  "--checkpoint-every", "1", "--stop-after", "1"});
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(c / "canvas.png"));
  ASSERT_TRUE(fs::exists(c / "checkpoint" / "state.bin"));
  r = run_sfrida({"execute", "--plan", plan.string(), "--out", c.string(), "--no-video", "--quiet", "--resume",
                  c.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(canvas, slurp(c / "canvas.png")) << "interrupted + resumed differs from uninterrupted";
}

TEST(ExecuteCli, VideoDecodesWithTheExpectedFramesAndSize) {
  const fs::path plan = plan_file("video");
  const fs::path out = fresh_dir("video_out");
  auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", out.string(), "--video-fps", "10",
                       "--video-speed", "8", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  const long frames = report["video"]["frames"].get<long>();
  const double sim = report["sim_time_s"].get<double>();
  EXPECT_NEAR(static_cast<double>(frames), sim / (8.0 / 10.0), 1.5);
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=nb_read_frames,width,height -of csv=p=0 '" + (out / "video.mp4").string() + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[256] = "";
  ASSERT_NE(std::fgets(line, sizeof line, p), nullptr);
  ::pclose(p);
  int w = 0, h = 0;
  long n = 0;
  ASSERT_EQ(std::sscanf(line, "%d,%d,%ld", &w, &h, &n), 3) << line;
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  EXPECT_EQ(n, frames);
}

TEST(ExecuteCli, BadPlansExitTwoAndWriteNothing) {
  std::string nan_plan = kPlan;
  nan_plan.replace(nan_plan.find("\"x\":0.08"), 8, "\"x\":NaN");
  std::string far_plan = kPlan;  // a stroke whose end leaves the canvas by far is out of range
  far_plan.replace(far_plan.find("\"length\":0.04"), 13, "\"length\":0.4");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nan", nan_plan}, {"corrupt", std::string(kPlan).substr(0, 120)}, {"range", far_plan}};
  for (const auto& [name, text] : cases) {
    const fs::path plan = plan_file("bad_" + name, text);
    const fs::path out = plan.parent_path() / "out";
    const auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", out.string(), "--quiet"});
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("plan.json"), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << name << ": output folder written";
  }
}

TEST(ExecuteCli, UnreachableStrokeExitsTwo) {
  // A models folder whose canvas stands 1.5 m away from the robot.
  const fs::path models = fresh_dir("far_models");
  fs::copy(source_path("models/xarm7.urdf"), models / "xarm7.urdf");
  fs::copy(source_path("models/brushes"), models / "brushes", fs::copy_options::recursive);
  std::string scene = slurp(source_path("tests/sim/robot/testdata/far_scene.json"));
  write_text(models / "scene.json", scene);
  const fs::path plan = plan_file("unreachable");
  const fs::path out = plan.parent_path() / "out";
  ::setenv("SFRIDA_MODELS_DIR", models.c_str(), 1);
  const auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", out.string(), "--quiet"});
  ::unsetenv("SFRIDA_MODELS_DIR");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("strokes[0]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace sfrida::test
