// `sfrida execute` end to end: determinism, resume, video, bad input.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/run_folder_util.hpp"
#include "sfrida/core/image.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

const char* kPlan = R"({"format":"sfrida.plan","version":1,"canvas":{"width":0.254,"height":0.2032},
"brush":"round_8mm","palette":[[0.1,0.2,0.7],[0.8,0.2,0.1]],
"strokes":[{"x":0.08,"y":0.1,"angle":0.3,"length":0.04,"bend":0.005,"z":0.5,"color":[0.1,0.2,0.7]},
{"x":0.15,"y":0.06,"angle":1.2,"length":0.03,"bend":0,"z":0.6,"color":[0.8,0.2,0.1]}],"seed":1,"objectives":[]})";

fs::path plan_file(const std::string& name, const std::string& text = kPlan) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "plan.json", text);
  return dir / "plan.json";
}

const std::vector<std::string> kOutputs = {"painted.png", "canvas.png", "video.mp4",    "scene.xml",
                                           "report.json", "log.txt",    "timings.json", "config.toml"};

// One uninterrupted run with video, shared by the tests below (each twin run costs seconds).
class ExecuteRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plan_ = new fs::path(plan_file("det"));
    reference_ = new fs::path(fresh_dir("det_a"));
    const auto r = run_sfrida({"execute", "--plan", plan_->string(), "--out", reference_->string(), "--quiet",
                               "--video-fps", "10", "--video-speed", "8"});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete reference_;
  }
  static std::vector<std::string> args(const fs::path& out) {
    return {"execute", "--plan", plan_->string(), "--out", out.string(), "--quiet",
            "--video-fps", "10", "--video-speed", "8"};
  }
  static fs::path* plan_;
  static fs::path* reference_;
};
fs::path* ExecuteRun::plan_ = nullptr;
fs::path* ExecuteRun::reference_ = nullptr;

TEST_F(ExecuteRun, EveryOutputIsByteIdenticalRunToRun) {
  // The same command line again (report.json records argv, which names the
  // output folder: docs/reliability.md#determinism), the first run moved aside.
  for (const auto& f : kOutputs) EXPECT_TRUE(fs::exists(*reference_ / f)) << f;
  const fs::path b = fresh_dir("det_b");
  fs::remove(b);
  fs::rename(*reference_, b);
  const auto r = run_sfrida(args(*reference_));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto first = outputs_of(*reference_), second = outputs_of(b);
  ASSERT_GE(first.size(), 6u);
  for (const auto& [name, bytes] : first) {
    ASSERT_TRUE(second.contains(name)) << name << " missing in the second run";
    EXPECT_FALSE(bytes.empty()) << name;
    EXPECT_TRUE(bytes == second.at(name)) << name << " differs between two runs";
  }
  EXPECT_EQ(first.size(), second.size());
  // The wall times are in timings.json, and only there.
  const auto report = nlohmann::json::parse(first.at("report.json"));
  EXPECT_FALSE(report.contains("wall_time_s"));
  const auto timings = nlohmann::json::parse(slurp(*reference_ / "timings.json"));
  EXPECT_GT(timings.at("wall_time_s").get<double>(), 0.0);
  // The solver's counts cover every step of the run (docs/performance.md#the-painting-run).
  // Frames 0.8 s of sim time apart: the steps' paint goes to its own thread.
  EXPECT_TRUE(timings.at("paint_on_its_thread").get<bool>());
  EXPECT_GT(timings.at("breakdown_s").at("paint_thread").get<double>(), 0.0);
  const auto& solver = timings.at("physics_solver");
  EXPECT_EQ(solver.at("steps").get<long>(), report.at("steps").get<long>());
  EXPECT_EQ(solver.at("iteration_limit").get<int>(), 12);
  // 0.53 and 0.54 Newton iterations a step measured on 400- and 20-stroke runs.
  EXPECT_GT(solver.at("mean_iterations").get<double>(), 0.1);
  EXPECT_LT(solver.at("mean_iterations").get<double>(), 3.0);
  EXPECT_TRUE(temporaries_in(*reference_).empty());
}

TEST_F(ExecuteRun, StopAfterLeavesALogAndAResumeIsByteIdentical) {
  const fs::path c = fresh_dir("det_c");
  auto r = run_sfrida(with(args(c), {"--no-video", "--checkpoint-every", "1", "--stop-after", "1"}));
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(c / "canvas.png"));
  ASSERT_TRUE(fs::exists(c / "checkpoint" / "state.bin"));
  const std::string log = slurp(c / "log.txt");
  EXPECT_NE(log.find("stroke stroke 0 done"), std::string::npos) << log;
  EXPECT_NE(log.find("(--stop-after)"), std::string::npos) << log;
  // The issue's target for the default canvas: at most 10 MB (it was 142 MB).
  EXPECT_LT(fs::file_size(c / "checkpoint" / "state.bin"), 10u * 1000 * 1000);
  // A temporary a SIGKILL left behind is removed by the resume.
  const fs::path stale = c / ("canvas.png.tmp-" + std::to_string(dead_pid()));
  const fs::path stale_cp = c / "checkpoint" / ("state.bin.tmp-" + std::to_string(dead_pid()));
  write_text(stale, "half");
  write_text(stale_cp, "half");
  // --resume DIR without --out continues into DIR.
  r = run_sfrida({"execute", "--plan", plan_->string(), "--quiet", "--video-fps", "10", "--video-speed", "8",
                  "--no-video", "--resume", c.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_cp));
  for (const char* f : {"canvas.png", "painted.png", "scene.xml"})
    EXPECT_TRUE(slurp(*reference_ / f) == slurp(c / f)) << f << ": interrupted + resumed differs from uninterrupted";
  EXPECT_EQ(report_without_video(*reference_), report_without_video(c));
  EXPECT_NE(slurp(c / "log.txt").find("resumed from"), std::string::npos);
}

TEST_F(ExecuteRun, ResumeRefusesACheckpointOfAnotherRun) {
  const fs::path c = fresh_dir("guard");
  auto r = run_sfrida(with(args(c), {"--no-video", "--checkpoint-every", "1", "--stop-after", "1"}));
  ASSERT_EQ(r.status, 1) << r.err;
  const std::string checkpoint = slurp(c / "checkpoint" / "state.bin");
  // The same palette, one stroke moved by 1 cm: the scene is the same, the plan is not.
  std::string edited = kPlan;
  edited.replace(edited.find("\"x\":0.15"), 8, "\"x\":0.16");
  const fs::path other = plan_file("guard_plan", edited);
  const fs::path out = fresh_dir("guard_out");
  r = run_sfrida({"execute", "--plan", other.string(), "--out", out.string(), "--quiet", "--no-video", "--resume",
                  c.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("state.bin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("plan (the plan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("trajectory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("routine"), std::string::npos) << "only what differs is named: " << r.err;
  EXPECT_FALSE(fs::exists(out / "canvas.png"));
  // The other routine, same plan.
  r = run_sfrida(with(args(out), {"--no-video", "--routine", "twin", "--resume", c.string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("routine (--routine: \"trajectory\" in the checkpoint, \"twin\" now)"), std::string::npos)
      << r.err;
  // Another robot.
  r = run_sfrida(with(args(out), {"--no-video", "--robot", "xarm6", "--resume", c.string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("robot (--robot: \"xarm7\" in the checkpoint, \"xarm6\" now)"), std::string::npos) << r.err;
  // Truncated, then one byte flipped: corrupt, named as such.
  write_text(c / "checkpoint" / "state.bin", checkpoint.substr(0, checkpoint.size() / 2));
  r = run_sfrida(with(args(out), {"--no-video", "--resume", c.string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("corrupt checkpoint"), std::string::npos) << r.err;
  std::string flipped = checkpoint;
  flipped[flipped.size() / 2] ^= 0x10;
  write_text(c / "checkpoint" / "state.bin", flipped);
  r = run_sfrida(with(args(out), {"--no-video", "--resume", c.string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("corrupt checkpoint"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "canvas.png"));
}

// SIGTERM and SIGINT sent for real to a running `sfrida execute` (with its
// ffmpeg): exit 128 + signal, a checkpoint, the partial log, no temporary, no
// ffmpeg left; the resumed run paints the same canvas as the uninterrupted one.
void expect_clean_stop(const fs::path& plan, const fs::path& reference, int signal, const std::string& name) {
  const fs::path out = fresh_dir("signal_" + name);
  const std::vector<std::string> args = {"execute", "--plan", plan.string(), "--out", out.string(), "--quiet",
                                         "--video-fps", "10", "--video-speed", "8", "--checkpoint-every", "1"};
  const fs::path log = out / "log.txt";
  // Ready once the first stroke is done and the video is being written.
  const auto r = run_sfrida_and_signal(
      args, [&] { return fs::exists(log) && slurp(log).find("stroke stroke 0 done") != std::string::npos; }, signal);
  ASSERT_TRUE(r.signal_sent) << name << ": the run ended before the signal";
  EXPECT_EQ(r.status, 128 + signal) << r.err;
  EXPECT_NE(r.err.find("stopped by " + name), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "checkpoint" / "state.bin"));
  EXPECT_NE(slurp(log).find("stopped by " + name), std::string::npos) << slurp(log);
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  EXPECT_FALSE(fs::exists(out / "video.mp4"));
  EXPECT_FALSE(fs::exists(out / "canvas.png"));
  std::vector<std::string> resume = args;
  resume.insert(resume.end(), {"--no-video", "--resume", out.string()});
  const auto resumed = run_sfrida(resume);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_TRUE(slurp(reference / "canvas.png") == slurp(out / "canvas.png")) << name << ": resumed canvas differs";
  EXPECT_TRUE(slurp(reference / "joints.csv") == slurp(out / "joints.csv")) << name << ": resumed joints differ";
  EXPECT_EQ(report_without_video(reference), report_without_video(out)) << name << ": resumed report differs";
}

TEST_F(ExecuteRun, SigtermStopsCleanlyAndResumes) { expect_clean_stop(*plan_, *reference_, SIGTERM, "SIGTERM"); }
TEST_F(ExecuteRun, SigintStopsCleanlyAndResumes) { expect_clean_stop(*plan_, *reference_, SIGINT, "SIGINT"); }

// SIGKILL (no chance to clean up) at two seeded random moments of the run;
// then --resume when a checkpoint was written, else a rerun: the same canvas
// and report as the uninterrupted run, no temporary left. scripts/kill_resume.sh
// does 10 kills per command (docs/reliability.md#kill-and-resume).
TEST_F(ExecuteRun, SigkillAtSeededMomentsThenResumeIsByteIdentical) {
  const double wall = nlohmann::json::parse(slurp(*reference_ / "timings.json")).at("wall_time_s").get<double>();
  int kill = 0;
  for (double at : seeded_moments(14, 2, wall)) {
    const fs::path out = fresh_dir("sigkill_" + std::to_string(kill++));
    const auto a = with(args(out), {"--checkpoint-every", "1"});
    const auto r = run_sfrida_signalled_during(a, at, SIGKILL, out);
    ASSERT_TRUE(r.signal_sent) << "the run ended before the SIGKILL at " << at << " s";
    EXPECT_EQ(r.status, -1) << "killed at " << at << " s";
    const bool resumable = fs::exists(out / "checkpoint" / "state.bin");
    const auto r2 = run_sfrida(resumable ? with(a, {"--resume", out.string()}) : a);
    ASSERT_EQ(r2.status, 0) << "after a SIGKILL at " << at << " s: " << r2.err;
    EXPECT_TRUE(slurp(*reference_ / "canvas.png") == slurp(out / "canvas.png")) << "kill at " << at << " s";
    // The checkpoint's joints.csv grows by appends (twin_run.cpp): the resumed
    // run's rows are the uninterrupted run's.
    EXPECT_TRUE(slurp(*reference_ / "joints.csv") == slurp(out / "joints.csv")) << "kill at " << at << " s";
    EXPECT_EQ(report_without_video(*reference_), report_without_video(out)) << "kill at " << at << " s";
    EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  }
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
  // One frame at each multiple of 0.8 s of sim time from 0 to the end, each
  // once (a segment ending on a multiple showed it twice before).
  EXPECT_EQ(frames, std::lround(std::floor(sim / 0.8 + 1e-9)) + 1) << "sim " << sim << " s";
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
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  EXPECT_EQ(n, frames);
  // The last frame (docs/twin.md#video): a light backdrop above the table,
  // the top view inset in the top-right corner (the canvas, mostly white),
  // the caption band in the top-left corner (dark, with white text).
  const fs::path last = out / "last_frame.png";
  const CliResult grab = run_program("ffmpeg", {"-v", "error", "-sseof", "-0.5", "-i", (out / "video.mp4").string(),
                                                "-frames:v", "1", "-y", last.string()});
  ASSERT_EQ(grab.status, 0) << grab.err;
  const Image frame = read_image(last);
  auto mean = [&](int u0, int v0, int u1, int v1) {
    double sum = 0.0;
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) sum += frame.at(u, v, 0) + frame.at(u, v, 1) + frame.at(u, v, 2);
    return sum / (3.0 * (u1 - u0) * (v1 - v0));
  };
  const double backdrop = mean(500, 5, 780, 40), inset = mean(900, 60, 1230, 290), caption = mean(2, 2, 200, 80);
  std::printf("last frame: backdrop %.2f, inset %.2f, caption band %.2f (mean sRGB)\n", backdrop, inset, caption);
  EXPECT_GT(backdrop, 0.6) << "a light backdrop, not black";
  EXPECT_GT(inset, 0.8) << "the inset shows the (white) canvas";
  EXPECT_LT(caption, 0.45) << "the caption's dark band";
  EXPECT_GT(caption, 0.1) << "with white text on it";
}

// joints.csv: the arm's joint positions every 20 ms of sim time, for a replay.
TEST(ExecuteCli, JointsCsvRecordsTheArmEvery20Ms) {
  const fs::path plan = plan_file("joints");
  const fs::path out = fresh_dir("joints_out");
  auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", out.string(), "--no-video", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  std::ifstream in(out / "joints.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "time_s,joint1_rad,joint2_rad,joint3_rad,joint4_rad,joint5_rad,joint6_rad,joint7_rad");
  std::vector<std::vector<double>> rows;
  for (std::string l; std::getline(in, l);) {
    std::vector<double> row;
    std::stringstream cells(l);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    ASSERT_EQ(row.size(), 8u) << l;
    rows.push_back(row);
  }
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(static_cast<long>(rows.size()), report["video"]["joints"]["rows"].get<long>());
  const double sim = report["sim_time_s"].get<double>();
  EXPECT_NEAR(static_cast<double>(rows.size()), sim / 0.02, 1.0);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_NEAR(rows[i][0], 0.02 * static_cast<double>(i + 1), 1e-9) << i;
  // From home back to home (models/scene.json), within the tracking error.
  const std::vector<double> home = {0.0, 0.03797, 0.0, 0.657693, 0.0, 0.619723, 0.0};
  const double tracking = report["tracking_error_rad"]["max"].get<double>();
  for (std::size_t j = 0; j < home.size(); ++j) {
    EXPECT_NEAR(rows.front()[j + 1], home[j], tracking + 1e-6) << "joint " << j + 1;
    EXPECT_NEAR(rows.back()[j + 1], home[j], 0.01) << "joint " << j + 1;
  }
  // And away from it in between: the arm went to the wells and the canvas.
  double farthest = 0.0;
  for (const auto& row : rows) farthest = std::max(farthest, std::abs(row[1] - home[0]));
  EXPECT_GT(farthest, 0.2);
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
