// `sfrida plan` and `sfrida render` on bad input: exit status 2, a message
// that names the problem, no output written, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

const std::string kTarget = source_path("assets/targets/shapes.png").string();

// A valid one-stroke plan with `stroke` spliced in as the stroke's fields.
std::string plan_text(const std::string& stroke_fields = R"("x": 0.1, "y": 0.1, "angle": 0.5, "length": 0.02,
      "bend": 0.005, "z": 0.5, "color": [0.2, 0.3, 0.4])",
                      const std::string& head = R"("format": "sfrida.plan", "version": 1)") {
  return "{" + head + R"(, "canvas": {"width": 0.254, "height": 0.2032}, "brush": "round_8mm",
    "seed": 1, "palette": [], "objectives": [], "strokes": [{)" + stroke_fields + "}]}";
}

struct BadCase {
  std::string name;
  std::vector<std::string> args;  // after the subcommand; "{OUT}" is replaced
  std::string expect;             // substring of stderr
};

void expect_rejected(const std::string& sub, const BadCase& c, const fs::path& out) {
  std::vector<std::string> args{sub};
  for (auto a : c.args) {
    if (a == "{OUT}") a = out.string();
    args.push_back(a);
  }
  const auto r = run_sfrida(args);
  EXPECT_NE(r.status, -1) << c.name << ": killed by a signal";
  EXPECT_EQ(r.status, 2) << c.name << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": expected \"" << c.expect << "\" in\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << c.name << ": wrote " << out;
}

TEST(PlanCli, BadInputsAreExit2WithAMessageAndNoOutput) {
  const auto dir = fresh_dir("plan_bad");
  write_text(dir / "text.png", "this is not an image\n");
  write_text(dir / "truncated.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  write_text(dir / "palette_bad.json", R"({"format": "sfrida.palette", "version": 1, "colors": [[1.5, 0, 0]]})");
  write_text(dir / "palette_empty.json", R"({"format": "sfrida.palette", "version": 1, "colors": []})");
  write_text(dir / "palette_notjson.json", "colors: red, green");
  write_text(dir / "brush_v4.json", R"({"format": "sfrida.brush_model", "version": 4})");
  const std::vector<BadCase> cases{
      {"missing target", {"--target", (dir / "nope.png").string(), "--out", "{OUT}"}, "no such file"},
      {"target not an image", {"--target", (dir / "text.png").string(), "--out", "{OUT}"}, "not a readable image"},
      {"unreadable image", {"--target", (dir / "truncated.png").string(), "--out", "{OUT}"}, "not a readable image"},
      {"target is a folder", {"--target", dir.string(), "--out", "{OUT}"}, "is a folder"},
      {"no input at all", {"--out", "{OUT}"}, "give --target IMAGE"},
      {"negative strokes", {"--target", kTarget, "--out", "{OUT}", "--strokes", "-5"}, "--strokes = -5"},
      {"too many strokes", {"--target", kTarget, "--out", "{OUT}", "--strokes", "5001"}, "--strokes = 5001"},
      {"too many iterations", {"--target", kTarget, "--out", "{OUT}", "--iters", "10001"}, "--iters = 10001"},
      {"width 0", {"--target", kTarget, "--out", "{OUT}", "--width", "0"}, "--width = 0"},
      {"palette size 0", {"--target", kTarget, "--out", "{OUT}", "--palette-size", "0"}, "--palette-size = 0"},
      {"negative weight", {"--target", kTarget, "--out", "{OUT}", "--w-target", "-1"}, "--w-target = -1"},
      {"strokes not a number", {"--target", kTarget, "--out", "{OUT}", "--strokes", "many"}, "--strokes"},
      {"palette color out of range",
       {"--target", kTarget, "--out", "{OUT}", "--palette", (dir / "palette_bad.json").string()},
       "colors[0][0] = 1.5"},
      {"empty palette",
       {"--target", kTarget, "--out", "{OUT}", "--palette", (dir / "palette_empty.json").string()},
       "must not be empty"},
      {"palette not JSON",
       {"--target", kTarget, "--out", "{OUT}", "--palette", (dir / "palette_notjson.json").string()},
       "not valid JSON"},
      {"palette and palette size",
       {"--target", kTarget, "--out", "{OUT}", "--palette", (dir / "palette_bad.json").string(), "--palette-size",
        "4"},
       "excludes"},
      {"max bend past 30 mm", {"--target", kTarget, "--out", "{OUT}", "--max-bend", "31"}, "--max-bend"},
      {"negative max bend", {"--target", kTarget, "--out", "{OUT}", "--max-bend", "-1"}, "--max-bend"},
      {"brush model wrong version",
       {"--target", kTarget, "--out", "{OUT}", "--brush-model", (dir / "brush_v4.json").string()},
       "version"},
  };
  for (const auto& c : cases) expect_rejected("plan", c, dir / "out");
}

TEST(PlanCli, UnwritableOutputFolderIsExit2) {
  const auto r = run_sfrida({"plan", "--target", kTarget, "--out", "/proc/sfrida_no_such/out", "--strokes", "4",
                             "--iters", "1", "--quiet"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  // An output path that is an existing file.
  const auto dir = fresh_dir("plan_out_file");
  write_text(dir / "file", "x");
  const auto f = run_sfrida({"plan", "--target", kTarget, "--out", (dir / "file").string(), "--strokes", "4",
                             "--iters", "1", "--quiet"});
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_NE(f.err.find("not a folder"), std::string::npos) << f.err;
}

// A calibrated stroke model was fitted on bends up to its trail_bend_limit:
// the planner keeps every stroke within it, unless --max-bend says otherwise,
// and the report says which limit applied. The built-in model allows 30 mm.
TEST(PlanCli, KeepsStrokesWithinTheBendsTheModelWasCalibratedOn) {
  const auto dir = fresh_dir("plan_max_bend");
  write_text(dir / "calibrated.json", R"({"format": "sfrida.brush_model", "version": 3, "brush": "round_8mm",
    "width_min": 0.0015, "width_max": 0.009, "width_gamma": 1.0, "edge_softness": 0.0004, "opacity": 0.9,
    "depletion": 4.0, "length_gain": 1.0, "length_offset": 0.0, "bend_gain": 1.0, "start_offset": 0.0,
    "start_depth": 0.2, "end_depth": 0.2, "depth_lead": 0.0, "touchdown_width": 1.0, "touchdown_length": 0.003,
    "liftoff_width": 1.0, "liftoff_length": 0.003, "trail_length": 0.0, "trail_bend_limit": 0.004,
    "calibration": {"run": "test", "fitted_strokes": 36, "heldout_strokes": 12, "heldout_iou_before": 0.6,
                    "heldout_iou_after": 0.8}})");
  struct Case {
    std::string name;
    std::vector<std::string> extra;
    double limit;
    std::string from;
  };
  const std::vector<Case> cases{
      {"built-in", {}, 0.03, "the stroke limits"},
      {"calibrated", {"--brush-model", (dir / "calibrated.json").string()}, 0.004,
       "the calibrated stroke model's bends"},
      {"flag wins", {"--brush-model", (dir / "calibrated.json").string(), "--max-bend", "2"}, 0.002, "--max-bend"},
  };
  double free_largest = 0.0;
  for (const auto& c : cases) {
    const auto out = dir / c.name;
    std::vector<std::string> args{"plan", "--target", kTarget, "--out", out.string(), "--strokes", "40",
                                  "--iters", "30", "--width", "64", "--lr-scale", "2", "--quiet"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = run_sfrida(args);
    ASSERT_EQ(r.status, 0) << c.name << ": " << r.err;
    const auto report = nlohmann::json::parse(slurp(out / "report.json"));
    EXPECT_DOUBLE_EQ(report["options"]["max_bend_m"].get<double>(), c.limit) << c.name;
    EXPECT_EQ(report["options"]["max_bend_from"].get<std::string>(), c.from) << c.name;
    double largest = 0.0;
    const auto plan = nlohmann::json::parse(slurp(out / "plan.json"));
    for (const auto& st : plan["strokes"])
      largest = std::max(largest, std::abs(st["bend"].get<double>()));
    EXPECT_LE(largest, c.limit) << c.name;
    if (c.name == "built-in") free_largest = largest;
  }
  // Free, the strokes bend past both caps, so the caps were what held them.
  EXPECT_GT(free_largest, 0.004);
}

TEST(RenderCli, BadInputsAreExit2WithAMessageAndNoOutput) {
  const auto dir = fresh_dir("render_bad");
  auto plan_file = [&](const std::string& name, const std::string& text) {
    write_text(dir / name, text);
    return (dir / name).string();
  };
  const std::string good = plan_file("good.json", plan_text());
  const std::vector<BadCase> cases{
      {"missing plan", {"--plan", (dir / "nope.json").string(), "--out", "{OUT}"}, "no such file"},
      {"plan not JSON", {"--plan", plan_file("notjson.json", "strokes: 3"), "--out", "{OUT}"}, "not valid JSON"},
      {"NaN is not JSON",
       {"--plan",
        plan_file("nan.json", plan_text(R"("x": NaN, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0, "z": 0.5,
          "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "not valid JSON"},
      {"huge number",
       {"--plan",
        plan_file("huge.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 1e999, "bend": 0, "z": 0.5,
          "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "huge.json"},
      {"wrong format",
       {"--plan", plan_file("format.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 0, 0])", R"("format": "sfrida.brush_model", "version": 1)")),
        "--out", "{OUT}"},
       "format"},
      {"wrong version",
       {"--plan", plan_file("version.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 0, 0])", R"("format": "sfrida.plan", "version": 7)")),
        "--out", "{OUT}"},
       "version"},
      {"unknown field",
       {"--plan", plan_file("unknown.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 0, 0], "pressure": 3)")),
        "--out", "{OUT}"},
       "strokes[0].pressure = 3: unknown field"},
      {"wrong type",
       {"--plan", plan_file("type.json", plan_text(R"("x": "left", "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "strokes[0].x = \"left\": must be a number"},
      {"length out of range",
       {"--plan", plan_file("length.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.4, "bend": 0,
          "z": 0.5, "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "strokes[0].length = 0.4"},
      {"bend out of range",
       {"--plan", plan_file("bend.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0.025,
          "z": 0.5, "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "strokes[0].bend = 0.025"},
      {"z out of range",
       {"--plan", plan_file("z.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 1.5, "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "strokes[0].z = 1.5"},
      {"start off the canvas",
       {"--plan", plan_file("x.json", plan_text(R"("x": 0.3, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 0, 0])")),
        "--out", "{OUT}"},
       "strokes[0].x = 0.3"},
      {"color out of range",
       {"--plan", plan_file("color.json", plan_text(R"("x": 0.1, "y": 0.1, "angle": 0, "length": 0.02, "bend": 0,
          "z": 0.5, "color": [0, 2, 0])")),
        "--out", "{OUT}"},
       "strokes[0].color[1] = 2"},
      {"empty stroke list",
       {"--plan",
        plan_file("empty.json", R"({"format": "sfrida.plan", "version": 1, "canvas": {"width": 0.254,
          "height": 0.2032}, "brush": "round_8mm", "seed": 1, "strokes": []})"),
        "--out", "{OUT}"},
       "strokes = []: must not be empty"},
      {"width 0", {"--plan", good, "--out", "{OUT}", "--width", "0"}, "--width = 0"},
      {"not a png name", {"--plan", good, "--out", (dir / "out.txt").string()}, "must name a .png file"},
      {"brush model not JSON", {"--plan", good, "--out", "{OUT}", "--brush-model", plan_file("b.json", "{")},
       "not valid JSON"},
  };
  for (const auto& c : cases) expect_rejected("render", c, dir / "out.png");
  EXPECT_FALSE(fs::exists(dir / "out.txt"));
  const auto r = run_sfrida({"render", "--plan", good, "--out", "/proc/sfrida_no_such/x.png"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(RenderCli, RendersAGoodPlan) {
  const auto dir = fresh_dir("render_good");
  write_text(dir / "plan.json", plan_text());
  const auto r = run_sfrida({"render", "--plan", (dir / "plan.json").string(), "--out", (dir / "x.png").string(),
                             "--width", "64"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "x.png"));
  EXPECT_GT(fs::file_size(dir / "x.png"), 50u);
}

// `--compare` scores the render against an image of the canvas with the
// figures of `sfrida paint`: its own PNG scores as the same picture (8-bit
// rounding only), a plan with the stroke elsewhere scores far lower, and a
// picture of another shape is refused before anything is written.
TEST(RenderCli, ComparesTheRenderWithAnImageOfTheCanvas) {
  const auto dir = fresh_dir("render_compare");
  write_text(dir / "plan.json", plan_text());
  write_text(dir / "moved.json", plan_text(R"("x": 0.2, "y": 0.15, "angle": 0.5, "length": 0.02, "bend": 0,
      "z": 0.5, "color": [0.1, 0.2, 0.8])"));
  const auto plan = (dir / "plan.json").string();
  ASSERT_EQ(run_sfrida({"render", "--plan", plan, "--out", (dir / "a.png").string(), "--width", "128"}).status, 0);
  auto score = [&](const std::string& other_plan, const fs::path& image) {
    const auto r = run_sfrida({"render", "--plan", other_plan, "--out", (dir / "b.png").string(), "--width", "64",
                               "--compare", image.string()});
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  // a.png at 128 px, area-resized to the 64 px render.
  const auto same = score(plan, dir / "a.png");
  EXPECT_EQ(same["width"], 64);
  EXPECT_EQ(same["compare"], (dir / "a.png").string());
  // Measured: SSIM 0.9991, mean dE2000 0.025 (itself); 0.952 and L1 9x (moved).
  EXPECT_GT(same["ssim"].get<double>(), 0.995);
  EXPECT_LT(same["mean_delta_e2000"].get<double>(), 0.1);
  const auto moved = score((dir / "moved.json").string(), dir / "a.png");
  EXPECT_LT(moved["ssim"].get<double>(), same["ssim"].get<double>() - 0.03);
  EXPECT_GT(moved["l1"].get<double>(), 4.0 * same["l1"].get<double>());

  // A 4:3 image is not this canvas (254 x 203.2 mm, 5:4); a missing one is named.
  const auto wrong = run_sfrida({"render", "--plan", plan, "--out", (dir / "c.png").string(), "--width", "64",
                                 "--compare", source_path("tests/fuzz/corpus/image/small.png").string()});
  EXPECT_EQ(wrong.status, 2) << wrong.err;
  EXPECT_NE(wrong.err.find("not the shape of the plan's canvas"), std::string::npos) << wrong.err;
  EXPECT_FALSE(fs::exists(dir / "c.png"));
  const auto missing = run_sfrida({"render", "--plan", plan, "--out", (dir / "c.png").string(), "--compare",
                                   (dir / "nothing.png").string()});
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_NE(missing.err.find("nothing.png"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "c.png"));
}

}  // namespace
}  // namespace sfrida::test
