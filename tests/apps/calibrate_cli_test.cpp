// `sfrida calibrate` end to end through the real program (the sweeps are in
// sweep_cli_test.cpp and sweep_slurm_test.cpp); the twin's calibration is
// tested in tests/sim/calibration_twin_test.cpp.

#include <signal.h>

#include <chrono>

#include <gtest/gtest.h>

#include <set>
#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/run_folder_util.hpp"
#include "apps/sweep_test_util.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

TEST(CalibrateCli, CalibrationSetReproducesTheAsset) {
  const fs::path dir = fresh_dir("calib_set");
  const CliResult r = run_sfrida({"calibration-set", "--out", (dir / "grid48.json").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(dir / "grid48.json"), slurp(source_path("assets/calibration/grid48.json")));
  const auto plan = parse_json_file(dir / "grid48.json");
  EXPECT_EQ(plan.at("strokes").size(), 48u);
}

TEST(CalibrateCli, ModelPainterRunWritesTheRunFolder) {
  const fs::path dir = fresh_dir("calib_model");
  const fs::path truth = write_truth(dir);
  const CliResult r = run_sfrida({"calibrate", "--painter", "model", "--truth-model", truth.string(), "--brush",
                                  source_path("models/brushes/round_8mm.json").string(), "--out",
                                  (dir / "out").string(), "--grid-size", "3x2x3", "--width", "384"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"brush_model.json", "report.json", "plan.json", "width_vs_depth.png", "heldout_error.png",
                        "planned_default.png", "planned_fitted.png", "photos/photo_00.png", "photos/registered_01.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const planner::BrushModel fitted = planner::read_brush_model(dir / "out" / "brush_model.json");
  ASSERT_TRUE(fitted.calibration.has_value());
  EXPECT_EQ(fitted.brush, "round_8mm");
  EXPECT_GT(fitted.calibration->heldout_iou_after, fitted.calibration->heldout_iou_before);
  const auto report = parse_json_file(dir / "out" / "report.json");
  EXPECT_EQ(report.at("format"), "sfrida.report");
  EXPECT_EQ(report.at("heldout_per_stroke").size(), report.at("heldout_strokes").size());
  EXPECT_EQ(report.at("cutouts").size(), 18u);
  // Provenance and config.toml (docs/reliability.md#provenance): the brush spec and the truth model hashed.
  const auto& prov = report.at("provenance");
  EXPECT_EQ(prov.at("command"), "calibrate");
  EXPECT_EQ(prov.at("options").at("grid-size"), "3x2x3");
  std::set<std::string> hashed;
  for (const auto& in : prov.at("inputs")) hashed.insert(in.at("from").get<std::string>());
  EXPECT_TRUE(hashed.contains("--brush") && hashed.contains("--truth-model")) << prov.at("inputs").dump();
  EXPECT_NE(slurp(dir / "out" / "config.toml").find("[calibrate]\n"), std::string::npos);
  std::printf("model painter 18 strokes: held-out IoU %.3f -> %.3f\n", fitted.calibration->heldout_iou_before,
              fitted.calibration->heldout_iou_after);
}

// docs/reliability.md#kill-and-resume: calibrate keeps no checkpoint. Stopped
// by SIGINT it exits 130 before writing its outputs; SIGKILLed at seeded
// moments it leaves no temporary; either way the rerun writes what an
// uninterrupted run writes.
class CalibrateRerun : public ::testing::Test {
 protected:
  static std::vector<std::string> args(const fs::path& out) {
    return {"calibrate", "--painter", "model", "--truth-model", truth_->string(), "--brush",
            source_path("models/brushes/round_8mm.json").string(), "--out", out.string(), "--grid-size", "3x2x3",
            "--width", "384", "--batch", "6", "--quiet"};
  }
  static void SetUpTestSuite() {
    truth_ = new fs::path(write_truth(fresh_dir("calib_rerun")));
    reference_ = new fs::path(fresh_dir("calib_rerun_ref"));
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_sfrida(args(*reference_));
    wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete reference_;
  }
  // Every output but timings.json and config.toml; brush_model.json without the
  // run folder it names, report.json without its provenance (which names --out).
  static std::map<std::string, std::string> outputs(const fs::path& dir) {
    auto files = outputs_of(dir, {"timings.json", "config.toml"});
    if (files.contains("brush_model.json")) {
      auto model = nlohmann::json::parse(files["brush_model.json"]);
      model["calibration"].erase("run");
      files["brush_model.json"] = model.dump();
    }
    if (files.contains("report.json")) {
      auto report = nlohmann::json::parse(files["report.json"]);
      report.erase("provenance");
      files["report.json"] = report.dump();
    }
    return files;
  }
  static void expect_rerun_like_the_reference(const fs::path& out, const std::string& what) {
    const auto r = run_sfrida(args(out));
    ASSERT_EQ(r.status, 0) << what << ": " << r.err;
    const auto differ = output_differences(outputs(*reference_), outputs(out));
    EXPECT_TRUE(differ.empty()) << what << ": " << differ.front();
    EXPECT_TRUE(temporaries_in(out).empty()) << what << ": " << temporaries_in(out).front();
  }
  static fs::path* truth_;
  static fs::path* reference_;
  static double wall_;
};
fs::path* CalibrateRerun::truth_ = nullptr;
fs::path* CalibrateRerun::reference_ = nullptr;
double CalibrateRerun::wall_ = 0.0;

TEST_F(CalibrateRerun, SigintStopsBeforeTheOutputsAndTheRerunIsByteIdentical) {
  const fs::path out = fresh_dir("calib_sigint") / "run";
  // The folder is made once every input is read: the run is painting or fitting then.
  const auto r = run_sfrida_and_signal(args(out), [&] { return fs::exists(out); }, SIGINT);
  ASSERT_TRUE(r.signal_sent) << "the run ended before the signal";
  EXPECT_EQ(r.status, 128 + SIGINT) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGINT"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "brush_model.json"));
  EXPECT_FALSE(fs::exists(out / "report.json"));
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  expect_rerun_like_the_reference(out, "SIGINT");
}

TEST_F(CalibrateRerun, SigkillAtSeededMomentsThenTheRerunIsByteIdentical) {
  int kill = 0;
  for (double at : seeded_moments(14, 2, wall_)) {
    const fs::path out = fresh_dir("calib_sigkill_" + std::to_string(kill++)) / "run";
    const auto r = run_sfrida_signalled_during(args(out), at, SIGKILL, out);
    ASSERT_TRUE(r.signal_sent) << "the run ended before the SIGKILL at " << at << " s";
    expect_rerun_like_the_reference(out, "SIGKILL at " + std::to_string(at) + " s");
  }
}

TEST(CalibrateCli, BadInputsExitWithTwo) {
  const fs::path dir = fresh_dir("calib_bad");
  CliResult r = run_sfrida({"calibrate", "--out", (dir / "o").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--brush"), std::string::npos) << r.err;
  r = run_sfrida({"calibration-set", "--grid-size", "4by3", "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--grid-size"), std::string::npos) << r.err;
  // The ranges are the library's (CalibrationLimits): an open end is named as such.
  r = run_sfrida({"calibrate", "--heldout", "1", "--brush", source_path("models/brushes/round_8mm.json").string(),
                  "--out", (dir / "o").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--heldout = 1: must be in (0, 1)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  r = run_sfrida({"calibrate", "--painter", "model", "--brush", source_path("models/brushes/round_8mm.json").string(),
                  "--out", (dir / "o").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--truth-model"), std::string::npos) << r.err;
  write_text(dir / "grid.json", R"({"format": "sfrida.sweep", "version": 1, "brush": "nope.json", "axes": []})");
  r = run_sfrida({"sweep", "--grid", (dir / "grid.json").string(), "--out", (dir / "s").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("brush"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sfrida::test
