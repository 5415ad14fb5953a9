// Real canvases end to end (docs/calibration.md#photos-of-a-real-canvas):
// `calibrate --painter photos`, `paint --painter manual` and `--init` of a
// photographed canvas. The "real robot" is played by this test: it paints
// with the planner's renderer and a known brush model on a canvas that carries
// the printed markers, and photographs it with a camera off to one side (a
// perspective warp onto a larger grey photo, as capture_cli_test does).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/sweep_test_util.hpp"
#include "sfrida/capture/markers.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/core/json_io.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

constexpr int kTextureWidth = 1016;  // the painted canvas [px]: 4 px per mm

// The canvas as the "robot" left it: white, the printed markers, the strokes.
Image painted_canvas(const planner::Plan& plan, const planner::BrushModel& model,
                     std::span<const planner::Stroke> strokes) {
  const CanvasRaster raster = CanvasRaster::with_width(plan.canvas, kTextureWidth);
  Image canvas(raster.width_px, raster.height_px, Rgb{1.0, 1.0, 1.0});
  sim::draw_canvas_markers(canvas, raster);
  return planner::StrokeRenderer(raster, model, planner::RenderOptions{1}).render(strokes, canvas);
}

// A camera off to one side: the canvas warped onto a larger grey photo, a
// little blurred, a little dimmer than white (the exposure).
void photograph(const Image& canvas, const fs::path& file) {
  cv::Mat bgr(canvas.height, canvas.width, CV_8UC3);
  for (int v = 0; v < canvas.height; ++v)
    for (int u = 0; u < canvas.width; ++u)
      for (int c = 0; c < 3; ++c)
        bgr.at<cv::Vec3b>(v, u)[2 - c] =
            static_cast<unsigned char>(std::lround(std::clamp(0.92 * canvas.at(u, v, c), 0.0, 1.0) * 255.0));
  const float w = static_cast<float>(canvas.width), h = static_cast<float>(canvas.height);
  const cv::Point2f from[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const cv::Point2f to[4] = {{150, 95}, {1010, 150}, {965, 790}, {120, 735}};
  cv::Mat photo;
  cv::warpPerspective(bgr, photo, cv::getPerspectiveTransform(from, to), {1150, 880}, cv::INTER_AREA,
                      cv::BORDER_CONSTANT, cv::Scalar(85, 90, 95));
  cv::GaussianBlur(photo, photo, {3, 3}, 0.6);
  ASSERT_TRUE(cv::imwrite(file.string(), photo));
}

planner::BrushModel truth_model() { return planner::read_brush_model(write_truth(fresh_dir("real_truth"))); }

std::string brush_spec() { return source_path("models/brushes/round_8mm.json").string(); }

// --- calibrate --painter photos ------------------------------------------------

// The set painted in one go (two photos: blank, painted), fitted from the
// photos; against the model painter's calibration of the same set and truth.
TEST(CalibratePhotos, FitsFromPhotosOfARealCanvasAsTheModelPainterDoes) {
  const fs::path dir = fresh_dir("cal_photos");
  ASSERT_EQ(run_sfrida({"calibration-set", "--out", (dir / "set.json").string(), "--grid-size", "3x2x3"}).status, 0);
  const planner::Plan set = planner::read_plan(dir / "set.json");
  const planner::BrushModel truth = truth_model();
  fs::create_directories(dir / "photos");
  photograph(painted_canvas(set, truth, {}), dir / "photos" / "photo_00.png");
  photograph(painted_canvas(set, truth, set.strokes), dir / "photos" / "photo_01.png");

  const std::vector<std::string> common = {"--set", (dir / "set.json").string(), "--brush", brush_spec(),
                                           "--batch", "18", "--width", "384", "--quiet"};
  std::vector<std::string> real = {"calibrate", "--painter", "photos", "--photos", (dir / "photos").string(),
                                   "--out", (dir / "real").string()};
  real.insert(real.end(), common.begin(), common.end());
  CliResult r = run_sfrida(real);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> model = {"calibrate", "--painter", "model", "--truth-model",
                                    (fs::path(write_truth(fresh_dir("cal_photos_truth")))).string(), "--out",
                                    (dir / "model").string()};
  model.insert(model.end(), common.begin(), common.end());
  r = run_sfrida(model);
  ASSERT_EQ(r.status, 0) << r.err;

  for (const char* f : {"brush_model.json", "report.json", "report.html", "width_vs_depth.png", "heldout_error.png",
                        "photos/photo_00.png", "photos/registered_01.png"})
    EXPECT_TRUE(fs::exists(dir / "real" / f)) << f;
  const auto report = parse_json_file(dir / "real" / "report.json");
  EXPECT_EQ(report.at("painter"), "photos " + (dir / "photos").string());
  EXPECT_EQ(report.at("cutouts").size(), 18u);
  const planner::BrushModel from_photos = planner::read_brush_model(dir / "real" / "brush_model.json");
  const planner::BrushModel from_model = planner::read_brush_model(dir / "model" / "brush_model.json");
  ASSERT_TRUE(from_photos.calibration.has_value());
  EXPECT_GT(from_photos.calibration->heldout_iou_after, from_photos.calibration->heldout_iou_before);
  for (const double z : {0.2, 0.575, 0.95}) {
    const double w_photos = from_photos.width_at(z), w_model = from_model.width_at(z), w_truth = truth.width_at(z);
    std::printf("z %.3f: width truth %.3f mm, fitted from photos %.3f mm, model painter %.3f mm\n", z, w_truth * 1e3,
                w_photos * 1e3, w_model * 1e3);
    EXPECT_NEAR(w_photos, w_model, 0.0004) << "z " << z;
    EXPECT_NEAR(w_photos, w_truth, 0.0006) << "z " << z;
  }
  std::printf("held-out IoU from photos %.3f -> %.3f, model painter %.3f -> %.3f\n",
              from_photos.calibration->heldout_iou_before, from_photos.calibration->heldout_iou_after,
              from_model.calibration->heldout_iou_before, from_model.calibration->heldout_iou_after);
  EXPECT_NEAR(from_photos.calibration->heldout_iou_after, from_model.calibration->heldout_iou_after, 0.08);
}

TEST(CalibratePhotos, MissingExtraOrUnregistrablePhotosExitTwoNamingTheFile) {
  const fs::path dir = fresh_dir("cal_photos_bad");
  ASSERT_EQ(run_sfrida({"calibration-set", "--out", (dir / "set.json").string(), "--grid-size", "2x1x2"}).status, 0);
  const planner::Plan set = planner::read_plan(dir / "set.json");
  fs::create_directories(dir / "photos");
  photograph(painted_canvas(set, planner::BrushModel{}, {}), dir / "photos" / "photo_00.png");
  auto run = [&](const std::vector<std::string>& more) {
    std::vector<std::string> a = {"calibrate", "--painter", "photos", "--set", (dir / "set.json").string(),
                                  "--brush", brush_spec(), "--out", (dir / "out").string(), "--quiet"};
    a.insert(a.end(), more.begin(), more.end());
    return run_sfrida(a);
  };
  CliResult r = run({});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--photos"), std::string::npos) << r.err;
  r = run({"--photos", (dir / "nope").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  // One photo of two: the missing one is named, with what the set needs.
  r = run({"--photos", (dir / "photos").string(), "--batch", "4"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("photo_01.png: missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--batch 4"), std::string::npos) << r.err;
  // A picture without the markers.
  fs::copy_file(source_path("assets/targets/sunset.png"), dir / "photos" / "photo_01.png");
  r = run({"--photos", (dir / "photos").string(), "--batch", "4"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("photo_01.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of the 4 canvas markers"), std::string::npos) << r.err;
  // Photos for two batches but --batch says one.
  fs::remove(dir / "photos" / "photo_01.png");
  photograph(painted_canvas(set, planner::BrushModel{}, set.strokes), dir / "photos" / "photo_01.png");
  fs::copy_file(dir / "photos" / "photo_01.png", dir / "photos" / "photo_02.png");
  r = run({"--photos", (dir / "photos").string(), "--batch", "4"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("photo_02.png: one photo too many"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "no output folder on bad input";
  // --photos with another painter.
  r = run_sfrida({"calibrate", "--painter", "twin", "--photos", (dir / "photos").string(), "--brush", brush_spec(),
                  "--out", (dir / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--photos"), std::string::npos) << r.err;
}

// --- paint --painter manual --------------------------------------------------

std::vector<std::string> manual_args(const fs::path& out, const std::vector<std::string>& more) {
  std::vector<std::string> a = {"paint",    "--painter", "manual", "--target", source_path("assets/targets/shapes.png").string(),
                                "--out",    out.string(), "--strokes", "12", "--iters", "40", "--replan-iters", "20",
                                "--seed",   "3",          "--batches", "3", "--quiet"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// The person in the middle: photographs the blank canvas as soon as the run
// folder has its plan, then, after each batchK_plan.json appears, paints the
// batch (the planner's renderer with the default model, what the plan was
// made with) and photographs the canvas. Stops when told or after 120 s.
void play_the_person(const fs::path& out, int batches, const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto wait_for = [&](const fs::path& p) {
    while (!fs::exists(p)) {
      if (stop || std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return true;
  };
  if (!wait_for(out / "plan.json")) return;
  const planner::Plan plan = planner::read_plan(out / "plan.json");
  std::vector<planner::Stroke> painted;
  photograph(painted_canvas(plan, planner::BrushModel{}, painted), out / "photo_00.png");
  for (int k = 1; k <= batches; ++k) {
    const fs::path batch = out / ("batch" + std::to_string(k) + "_plan.json");
    if (!wait_for(batch)) return;
    const planner::Plan b = planner::read_plan(batch);
    painted.insert(painted.end(), b.strokes.begin(), b.strokes.end());
    photograph(painted_canvas(plan, planner::BrushModel{}, painted), out / ("photo_0" + std::to_string(k) + ".png"));
  }
}

nlohmann::json without_plan_file(nlohmann::json trajectory) {
  trajectory.erase("plan");
  return trajectory;
}

class PaintManual : public ::testing::Test {
 protected:
  // One run with the person in the middle, shared by the tests below.
  static void SetUpTestSuite() {
    out_ = new fs::path(fresh_dir("manual") / "run");
    std::atomic<bool> stop{false};
    std::thread person(play_the_person, *out_, 3, std::cref(stop));
    result_ = new CliResult(run_sfrida(manual_args(*out_, {"--wait", "60"})));
    stop = true;
    person.join();
  }
  static void TearDownTestSuite() {
    delete out_;
    delete result_;
  }
  static fs::path* out_;
  static CliResult* result_;
};
fs::path* PaintManual::out_ = nullptr;
CliResult* PaintManual::result_ = nullptr;

TEST_F(PaintManual, WaitsForEachPhotoRegistersItAndReplansTheRest) {
  const fs::path& out = *out_;
  ASSERT_EQ(result_->status, 0) << result_->err;
  // The prompts a person reads.
  EXPECT_NE(result_->err.find("paint: batch 1 of 3 (strokes 0..3): run " + (out / "batch1_trajectory.json").string()),
            std::string::npos)
      << result_->err;
  EXPECT_NE(result_->err.find("waiting for " + (out / "photo_00.png").string() + ": the photo of the blank canvas"),
            std::string::npos)
      << result_->err;
  for (const char* f : {"plan.json", "planned.png", "executed_plan.json", "executed.png", "canvas.png", "painted.png",
                        "report.json", "report.html", "timings.json", "comparison.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto report = parse_json_file(out / "report.json");
  EXPECT_EQ(report.at("painter"), "manual");
  const auto& batches = report.at("batches").at("list");
  ASSERT_EQ(batches.size(), 3u);
  // The executed plan is the batches' plans one after the other.
  const planner::Plan executed = planner::read_plan(out / "executed_plan.json");
  std::vector<planner::Stroke> concatenated;
  for (int k = 1; k <= 3; ++k) {
    const auto& b = batches.at(static_cast<std::size_t>(k - 1));
    const std::string stem = "batch" + std::to_string(k);
    EXPECT_EQ(b.at("plan"), stem + "_plan.json");
    EXPECT_EQ(b.at("photo"), "photo_0" + std::to_string(k) + ".png");
    EXPECT_GE(b.at("markers_found").get<int>(), 2) << stem;
    EXPECT_TRUE(fs::exists(out / b.at("registered_photo").get<std::string>())) << stem;
    const planner::Plan bp = planner::read_plan(out / (stem + "_plan.json"));
    concatenated.insert(concatenated.end(), bp.strokes.begin(), bp.strokes.end());
    const auto written = parse_json_file(out / (stem + "_trajectory.json"));
    EXPECT_EQ(written.at("plan"), stem + "_plan.json");
    EXPECT_EQ(written.at("strokes").get<std::size_t>(), bp.strokes.size());
    if (k != 2) continue;
    // The batch's trajectory is what `sfrida trajectory` makes of the batch's plan.
    const fs::path again = out.parent_path() / (stem + "_again.json");
    const CliResult t = run_sfrida({"trajectory", "--plan", (out / (stem + "_plan.json")).string(), "--out", again.string()});
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_TRUE(without_plan_file(written) == without_plan_file(parse_json_file(again))) << stem;
  }
  ASSERT_EQ(concatenated.size(), executed.strokes.size());
  EXPECT_TRUE(concatenated == executed.strokes);
  // Batches 2 and 3 were re-planned on the photos: some strokes moved.
  const planner::Plan first = planner::read_plan(out / "plan.json");
  std::size_t moved = 0;
  for (std::size_t i = batches.at(0).at("end_stroke").get<std::size_t>(); i < first.strokes.size(); ++i)
    moved += first.strokes[i] == executed.strokes[i] ? 0 : 1;
  EXPECT_GT(moved, 0u);
  for (std::size_t i = 0; i < batches.at(0).at("end_stroke").get<std::size_t>(); ++i)
    EXPECT_TRUE(first.strokes[i] == executed.strokes[i]) << "stroke " << i << " of batch 1 was painted as planned";
  // The person painted the executed plan with the planner's model: the
  // registered last photo is that plan's rendering, up to the camera.
  const double ssim = report.at("metrics").at("executed_vs_canvas").at("ssim").get<double>();
  std::printf("manual run: executed vs registered last photo SSIM %.3f, planned vs it %.3f\n", ssim,
              report.at("metrics").at("planned_vs_canvas").at("ssim").get<double>());
  EXPECT_GT(ssim, 0.8);
}

// Running the command again with --photos on the photos taken re-makes the
// same run without waiting: how a run that stopped for a photo goes on.
TEST_F(PaintManual, RerunWithThePhotosReproducesTheRun) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const fs::path again = fresh_dir("manual_again") / "run";
  const CliResult r = run_sfrida(manual_args(again, {"--photos", out_->string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("waiting"), std::string::npos) << r.err;
  for (const char* f : {"executed_plan.json", "batch2_plan.json", "batch3_trajectory.json", "batch3_registered.png",
                        "canvas.png"})
    EXPECT_EQ(slurp(again / f), slurp(*out_ / f)) << f;
}

TEST(PaintManualBad, AMissingPhotoEndsWithExitTwoNamingIt) {
  const fs::path dir = fresh_dir("manual_missing");
  const fs::path photos = dir / "photos";
  fs::create_directories(photos);
  // --photos without the blank canvas's photo: named, with how to go on.
  CliResult r = run_sfrida(manual_args(dir / "a", {"--photos", photos.string()}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find((photos / "photo_00.png").string() + ": missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run the same command again"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a" / "report.json"));
  // With the blank photo only: batch 1 is written, photo_01 is missing.
  const CanvasSize canvas{};
  planner::Plan blank;
  blank.canvas = canvas;
  photograph(painted_canvas(blank, planner::BrushModel{}, {}), photos / "photo_00.png");
  r = run_sfrida(manual_args(dir / "b", {"--photos", photos.string()}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find((photos / "photo_01.png").string() + ": missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("after batch 1"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "batch1_trajectory.json"));
  EXPECT_FALSE(fs::exists(dir / "b" / "batch2_plan.json"));
  // Waiting in the run folder, no one brings the photo: the prompt, then the timeout.
  r = run_sfrida(manual_args(dir / "c", {"--wait", "1"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("waiting for " + (dir / "c" / "photo_00.png").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did not appear within 1 s"), std::string::npos) << r.err;
}

TEST(PaintManualBad, BadOptionsExitTwoNamingThem) {
  const fs::path dir = fresh_dir("manual_bad");
  CliResult r = run_sfrida({"paint", "--painter", "robot", "--target", source_path("assets/targets/shapes.png").string(),
                            "--out", (dir / "a").string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--painter = robot"), std::string::npos) << r.err;
  r = run_sfrida(manual_args(dir / "b", {"--wait", "-1"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--wait"), std::string::npos) << r.err;
  r = run_sfrida(manual_args(dir / "c", {"--photos", (dir / "nope").string()}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  r = run_sfrida(manual_args(dir / "d", {"--resume", (dir / "d").string()}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  r = run_sfrida({"paint", "--target", source_path("assets/targets/shapes.png").string(), "--out", (dir / "e").string(),
                  "--photos", dir.string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--photos"), std::string::npos) << r.err;
  for (const char* f : {"a", "b", "c", "d", "e"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

// --- --init PHOTO -------------------------------------------------------------

// The canvas as painted, its photo from the side, and a plain picture.
struct InitFiles {
  fs::path truth, photo;
};

InitFiles init_files(const fs::path& dir, bool cover_three_markers) {
  planner::Plan plan;
  std::vector<planner::Stroke> strokes;
  for (int i = 0; i < 6; ++i) {
    planner::Stroke s;
    s.x = 0.04 + 0.03 * i;
    s.y = 0.05 + 0.015 * i;
    s.angle = 0.3 * i;
    s.length = 0.05;
    s.z = 0.8;
    s.color = {0.2 + 0.1 * i, 0.3, 0.8 - 0.1 * i};
    strokes.push_back(s);
  }
  Image canvas = painted_canvas(plan, planner::BrushModel{}, strokes);
  InitFiles f{dir / "truth.png", dir / "photo.png"};
  write_png(f.truth, canvas);
  if (cover_three_markers)  // white paper over all but the top-left marker
    for (int v = 0; v < canvas.height; ++v)
      for (int u = 0; u < canvas.width; ++u)
        if ((u > canvas.width / 2 || v > canvas.height / 2) && (u < 120 || u > canvas.width - 120) &&
            (v < 120 || v > canvas.height - 120))
          for (int c = 0; c < 3; ++c) canvas.at(u, v, c) = 1.0;
  photograph(canvas, f.photo);
  return f;
}

TEST(InitPhoto, APhotoWithTheMarkersIsRegisteredAPlainImageResized) {
  const fs::path dir = fresh_dir("init_photo");
  const InitFiles f = init_files(dir, false);
  auto plan = [&](const fs::path& init, const std::string& name) {
    const CliResult r = run_sfrida({"plan", "--target", f.truth.string(), "--init", init.string(), "--strokes", "1",
                                    "--iters", "0", "--out", (dir / name).string(), "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return parse_json_file(dir / name / "report.json");
  };
  const auto registered = plan(f.photo, "registered");
  const auto& init = registered.at("inputs").at("init");
  EXPECT_EQ(init.at("registered"), true);
  EXPECT_EQ(init.at("markers"), 4);
  EXPECT_LT(init.at("registration_rms_m").get<double>(), 0.0005);
  // Registered, the photo is the painted canvas again (up to the camera);
  // the same photo only resized would be the grey surround and a skewed canvas.
  const double ssim_registered = registered.at("metrics").at("initial_vs_target").at("ssim").get<double>();
  const auto plain = plan(source_path("assets/targets/sunset.png"), "plain");
  EXPECT_EQ(plain.at("inputs").at("init").at("registered"), false);
  EXPECT_EQ(plain.at("inputs").at("init").at("markers"), 0);
  std::printf("--init photo registered: initial vs the painted canvas SSIM %.3f\n", ssim_registered);
  EXPECT_GT(ssim_registered, 0.8);
}

TEST(InitPhoto, APhotoWithOneMarkerEndsWithExitTwoNamingIt) {
  const fs::path dir = fresh_dir("init_one_marker");
  const InitFiles f = init_files(dir, true);
  const CliResult r = run_sfrida({"plan", "--target", f.truth.string(), "--init", f.photo.string(), "--strokes", "1",
                                  "--iters", "0", "--out", (dir / "out").string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(f.photo.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("found 1 of the 4 canvas markers"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace sfrida::test
