// One consistent CLI (docs/cli.md): --quiet on every command, --json on the
// commands that print figures (one JSON document, nothing else on stdout),
// test-only options hidden from --help but working, one spelling of --robot
// (checked the same way everywhere), --models on every command that loads
// the robot, --iters with calibrate's old --iterations kept as a hidden
// alias that config.toml records under the new name, and calibration-set.
#include <gtest/gtest.h>
#include <algorithm>
#include <utility>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/plan_fixture.hpp"
#include "apps/run_folder_util.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

// The commands as a user types them (a nested one as two words). Not encode:
// the JSON it prints is its output, not a summary.
const std::vector<std::vector<std::string>> kCommands = {
    {"plan"},    {"render"},  {"kin", "fk"},   {"kin", "ik"}, {"kin", "reach"}, {"otg"},
    {"trajectory"}, {"execute"}, {"paint"},   {"calibrate"}, {"calibration-set"}, {"sweep"},
    {"probe"},   {"markers"},    {"register"},  {"check"}};

std::string help_of(const std::vector<std::string>& command) {
  const CliResult r = run_sfrida(with(command, {"--help"}));
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

// A reachable three-stroke plan on the default canvas.
fs::path small_plan(const fs::path& dir) {
  return write_three_stroke_plan(dir / "plan.json");
}

// brush_model.json but the run folder it names.
nlohmann::json fitted_model(const fs::path& run) {
  nlohmann::json j = nlohmann::json::parse(slurp(run / "brush_model.json"));
  j["calibration"].erase("run");
  return j;
}

nlohmann::json parsed_stdout(const CliResult& r) {
  nlohmann::json j;
  EXPECT_NO_THROW(j = nlohmann::json::parse(r.out)) << "stdout is not one JSON document: " << r.out;
  return j;
}

TEST(OptionsCli, EveryCommandTakesQuiet) {
  for (const auto& command : kCommands) {
    const std::string help = help_of(command);
    EXPECT_NE(help.find("--quiet"), std::string::npos) << command.back() << " --help:\n" << help;
  }
}

TEST(OptionsCli, TestOnlyAndDeprecatedOptionsAreHiddenFromHelp) {
  for (const char* command : {"execute", "paint"}) {
    const std::string help = help_of({command});
    EXPECT_EQ(help.find("--stop-after"), std::string::npos) << help;
    EXPECT_EQ(help.find("--routine"), std::string::npos) << help;
    EXPECT_NE(help.find("--resume"), std::string::npos) << help;
  }
  const std::string cal = help_of({"calibrate"});
  EXPECT_EQ(cal.find("--iterations"), std::string::npos) << cal;
  EXPECT_EQ(cal.find("--write-set"), std::string::npos) << cal;
  EXPECT_NE(cal.find("--iters"), std::string::npos) << cal;
  // --brush and --out are marked required now that the set has its own command.
  for (const char* option : {"--brush", "--out"}) {
    const auto at = cal.find(std::string(option) + " ");
    ASSERT_NE(at, std::string::npos) << cal;
    const std::string line = cal.substr(at, cal.find('\n', at) - at);
    EXPECT_NE(line.find("REQUIRED"), std::string::npos) << line;
  }
}

TEST(OptionsCli, HiddenTestOnlyOptionsStillWork) {
  const fs::path dir = fresh_dir("options_hidden");
  const fs::path plan = small_plan(dir);
  // --routine is checked, --stop-after stops the run: both still parsed.
  auto r = run_sfrida({"execute", "--plan", plan.string(), "--out", (dir / "a").string(), "--routine", "bogus"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--routine = bogus"), std::string::npos) << r.err;
  r = run_sfrida({"execute", "--plan", plan.string(), "--out", (dir / "b").string(), "--quiet", "--no-video",
                  "--checkpoint-every", "1", "--stop-after", "1"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("(--stop-after)"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "checkpoint" / "state.bin"));
}

// `probe --plan`: the plan's strokes (or those --stroke names), each alone on
// a fresh twin where it lies, measured as the grid's; a stroke the plan does
// not have is named (exit 2, nothing written).
TEST(OptionsCli, ProbeMeasuresTheStrokesOfAPlan) {
  const fs::path dir = fresh_dir("options_probe_plan");
  const fs::path plan = small_plan(dir);
  const auto planned = nlohmann::json::parse(slurp(plan));
  const CliResult r = run_sfrida({"probe", "--plan", plan.string(), "--stroke", "2,0", "--out", (dir / "p").string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto probe = nlohmann::json::parse(slurp(dir / "p" / "probe.json"));
  ASSERT_EQ(probe["strokes"].size(), 2u);
  EXPECT_EQ(probe["strokes"][0]["index"], 2);
  EXPECT_EQ(probe["strokes"][1]["index"], 0);
  EXPECT_DOUBLE_EQ(probe["strokes"][0]["x_m"].get<double>(), planned["strokes"][2]["x"].get<double>());
  EXPECT_DOUBLE_EQ(probe["strokes"][1]["length_m"].get<double>(), planned["strokes"][0]["length"].get<double>());
  for (const auto& s : probe["strokes"]) {
    EXPECT_GE(s["continuity"].get<double>(), 0.7) << s.dump();
    EXPECT_LT(s["offset_m"].get<double>(), 0.003) << s.dump();
  }
  EXPECT_TRUE(fs::exists(dir / "p" / "strokes.png"));
  EXPECT_FALSE(fs::exists(dir / "p" / "grid.png"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--plan", plan.string(), "--stroke", "3"}, std::vector<std::string>{"--stroke", "0"}}) {
    std::vector<std::string> args{"probe", "--out", (dir / "bad").string()};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliResult b = run_sfrida(args);
    EXPECT_EQ(b.status, 2) << b.err;
    EXPECT_NE(b.err.find("--stroke"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
}

TEST(OptionsCli, RobotIsCheckedTheSameWayOnEveryCommand) {
  const fs::path dir = fresh_dir("options_robot");
  const std::string plan = small_plan(dir).string(), out = (dir / "out").string();
  const std::vector<std::vector<std::string>> commands = {
      {"kin", "fk", "--joints-file", "q.csv", "--out", out},
      {"kin", "ik", "--poses-file", "p.csv", "--out", out},
      {"kin", "reach", "--plan", plan},
      {"trajectory", "--plan", plan, "--out", out},
      {"execute", "--plan", plan, "--out", out},
      {"paint", "--out", out},
      {"calibrate", "--brush", "b.json", "--out", out},
      {"probe", "--out", out}};
  std::string first_message;
  for (const auto& command : commands) {
    const CliResult r = run_sfrida(with(command, {"--robot", "ur5"}));
    EXPECT_EQ(r.status, 2) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("--robot"), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("ur5"), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << command[0];
    // The same words everywhere (the first line; CLI11 may add a usage hint after it).
    const std::string message = r.err.substr(0, r.err.find('\n'));
    if (first_message.empty()) first_message = message;
    EXPECT_EQ(message, first_message) << command[0];
  }
}

TEST(OptionsCli, ModelsFolderIsReadOnEveryCommandThatLoadsTheRobot) {
  const fs::path dir = fresh_dir("options_models");
  const std::string plan = small_plan(dir).string(), out = (dir / "out").string();
  // A models folder whose URDFs and scene are broken: each command must read
  // it (and say so, exit 2) rather than the models found from the program.
  const fs::path models = dir / "models";
  fs::create_directories(models / "brushes");
  for (const char* f : {"xarm7.urdf", "xarm6.urdf", "scene.json", "brush_model.json", "brushes/round_8mm.json"})
    write_text(models / f, "broken");
  write_text(dir / "q.csv", "q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,0\n");
  const std::vector<std::vector<std::string>> commands = {
      {"kin", "fk", "--joints-file", (dir / "q.csv").string(), "--out", out},
      {"kin", "reach", "--plan", plan},
      {"trajectory", "--plan", plan, "--out", out},
      {"execute", "--plan", plan, "--out", out},
      {"probe", "--out", out},
      {"calibrate", "--brush", source_path("models/brushes/round_8mm.json").string(), "--out", out}};
  for (const auto& command : commands) {
    const CliResult r = run_sfrida(with(command, {"--models", models.string()}));
    EXPECT_EQ(r.status, 2) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find(models.string()), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << command[0];
  }
}

// --scene: every command that builds the scene reads the file it names, not
// MODELS/scene.json. A broken one is named (exit 2, nothing written); one
// whose canvas is 1 cm wider is read, and the plan then does not fit it.
TEST(OptionsCli, SceneFileIsReadOnEveryCommandThatBuildsTheScene) {
  const fs::path dir = fresh_dir("options_scene");
  const std::string plan = small_plan(dir).string(), out = (dir / "out").string();
  write_text(dir / "broken_scene.json", "broken");
  std::string scene = slurp(source_path("models/scene.json"));
  const std::size_t at = scene.find("0.254");
  ASSERT_NE(at, std::string::npos) << "the scene's canvas width";
  scene.replace(at, 5, "0.264");
  write_text(dir / "wide_scene.json", scene);
  const std::vector<std::vector<std::string>> commands = {
      {"trajectory", "--plan", plan, "--out", out},
      {"execute", "--plan", plan, "--out", out},
      {"paint", "--target", source_path("assets/targets/shapes.png").string(), "--strokes", "2", "--iters", "1",
       "--out", out},
      {"probe", "--out", out},
      {"calibrate", "--brush", source_path("models/brushes/round_8mm.json").string(), "--out", out}};
  for (const auto& command : commands) {
    const CliResult r = run_sfrida(with(command, {"--scene", (dir / "broken_scene.json").string()}));
    EXPECT_EQ(r.status, 2) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("broken_scene.json"), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << command[0];
  }
  const CliResult wide = run_sfrida({"execute", "--plan", plan, "--out", out, "--scene", (dir / "wide_scene.json").string()});
  EXPECT_EQ(wide.status, 2) << wide.err;
  EXPECT_NE(wide.err.find("canvas size differs"), std::string::npos) << wide.err;
  const CliResult other = run_sfrida({"calibrate", "--painter", "model", "--truth-model",
                                      source_path("models/brush_model.json").string(), "--brush",
                                      source_path("models/brushes/round_8mm.json").string(), "--out", out, "--scene",
                                      (dir / "wide_scene.json").string()});
  EXPECT_EQ(other.status, 2) << other.err;
  EXPECT_NE(other.err.find("--painter twin only"), std::string::npos) << other.err;
}

TEST(OptionsCli, OtgQuietPrintsNothingAndJsonPrintsTheFigures) {
  const fs::path dir = fresh_dir("options_otg");
  write_text(dir / "in.csv",
             "id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax\na,1,0,0,0,1,0,1,2,10\nbad,1,0,0,0,1,0,-1,2,10\n");
  const std::vector<std::string> args = {"otg", "--cases", (dir / "in.csv").string(), "--out", (dir / "o.csv").string()};
  auto r = run_sfrida(with(args, {"--quiet"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(slurp(dir / "o.csv").find("a,"), std::string::npos);
  r = run_sfrida(with(args, {"--json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = parsed_stdout(r);
  EXPECT_EQ(j.value("cases", -1), 2);
  EXPECT_EQ(j.value("ok", -1), 1);
  EXPECT_GE(j.value("mean_solve_us", -1.0), 0.0);
  EXPECT_GE(j.value("mean_solve_wall_us", -1.0), 0.0);
  r = run_sfrida(with(args, {"--json", "--quiet"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
}

// --json holds the figures the text lines print (at the text's precision).
TEST(OptionsCli, TrajectoryJsonHoldsTheFiguresOfTheTextAndQuietPrintsNothing) {
  const fs::path dir = fresh_dir("options_trajectory");
  const std::vector<std::string> args = {"trajectory", "--plan", small_plan(dir).string(), "--out",
                                         (dir / "t.json").string()};
  const CliResult text = run_sfrida(args);
  ASSERT_EQ(text.status, 0) << text.err;
  const CliResult json = run_sfrida(with(args, {"--json"}));
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = parsed_stdout(json);
  EXPECT_EQ(j.value("strokes", -1), 3);
  for (const char* key : {"duration_s", "dips", "cleanings", "samples", "peak_velocity_ratio", "max_tcp_step_mm"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    const auto at = text.out.find(std::string(key) + " ");
    ASSERT_NE(at, std::string::npos) << key << " not in " << text.out;
    const double printed = std::stod(text.out.substr(at + std::string(key).size() + 1));
    EXPECT_NEAR(j[key].get<double>(), printed, 5e-3 * std::max(1.0, std::abs(printed))) << key;
  }
  const CliResult quiet = run_sfrida(with(args, {"--quiet"}));
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.out, "");
  EXPECT_TRUE(fs::exists(dir / "t.json"));
}

TEST(OptionsCli, KinReachJsonAndQuiet) {
  const fs::path dir = fresh_dir("options_reach");
  const std::vector<std::string> args = {"kin", "reach", "--plan", small_plan(dir).string(), "--brush",
                                         source_path("models/brushes/round_8mm.json").string()};
  const CliResult json = run_sfrida(with(args, {"--json"}));
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = parsed_stdout(json);
  EXPECT_EQ(j.value("reachable", false), true);
  EXPECT_EQ(j.value("strokes", -1), 3);
  EXPECT_EQ(j.value("robot", ""), "xarm7");
  EXPECT_EQ(j.value("brush", ""), "round_8mm");
  EXPECT_GT(j.value("min_manipulability", -1.0), 0.0);
  const CliResult quiet = run_sfrida(with(args, {"--quiet"}));
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.out, "");
  // A brush spec file that is not there: exit 2 naming it.
  const CliResult bad = run_sfrida({"kin", "reach", "--plan", (dir / "plan.json").string(), "--brush",
                                    (dir / "none.json").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("none.json"), std::string::npos) << bad.err;
}

TEST(OptionsCli, CalibrationSetIsItsOwnCommandAndWriteSetStillWorks) {
  const fs::path dir = fresh_dir("options_set");
  auto r = run_sfrida({"calibration-set", "--out", (dir / "set.json").string(), "--grid-size", "2x1x2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(planner::read_plan(dir / "set.json").strokes.size(), 4u);
  // The default set is the asset, as calibrate --write-set wrote it.
  r = run_sfrida({"calibration-set", "--out", (dir / "grid48.json").string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(slurp(dir / "grid48.json"), slurp(source_path("assets/calibration/grid48.json")));
  r = run_sfrida({"calibrate", "--write-set", (dir / "old.json").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(dir / "old.json"), slurp(dir / "grid48.json"));
  // Bad input: exit 2 naming the option.
  r = run_sfrida({"calibration-set", "--out", (dir / "x.json").string(), "--grid-size", "4by3"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--grid-size = 4by3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  r = run_sfrida({"calibration-set"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = run_sfrida({"calibrate", "--out", (dir / "run").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--brush"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

// --lengths/--bends/--depths replace the generated grid's axes (mm, mm, z);
// a stroke outside the valid ranges or a set too large for the canvas is an
// input error naming what is wrong, and nothing is written.
TEST(OptionsCli, CalibrationSetAxesAreGivenInMillimetres) {
  const fs::path dir = fresh_dir("options_set_axes");
  auto r = run_sfrida({"calibration-set", "--out", (dir / "span.json").string(), "--lengths", "12,70", "--bends",
                       "-12,0,12", "--depths", "0.3"});
  ASSERT_EQ(r.status, 0) << r.err;
  const planner::Plan span = planner::read_plan(dir / "span.json");
  ASSERT_EQ(span.strokes.size(), 6u);
  std::vector<double> lengths, bends;
  for (const auto& s : span.strokes) {
    lengths.push_back(s.length);
    bends.push_back(s.bend);
    EXPECT_EQ(s.z, 0.3);
  }
  EXPECT_DOUBLE_EQ(*std::min_element(lengths.begin(), lengths.end()), 0.012);
  EXPECT_DOUBLE_EQ(*std::max_element(lengths.begin(), lengths.end()), 0.070);
  EXPECT_DOUBLE_EQ(*std::min_element(bends.begin(), bends.end()), -0.012);
  EXPECT_DOUBLE_EQ(*std::max_element(bends.begin(), bends.end()), 0.012);
  // Only the axes given change: --grid-size 2x1x2's bend (0) is kept.
  r = run_sfrida({"calibration-set", "--out", (dir / "l.json").string(), "--grid-size", "2x1x2", "--lengths", "60"});
  ASSERT_EQ(r.status, 0) << r.err;
  const planner::Plan l = planner::read_plan(dir / "l.json");
  ASSERT_EQ(l.strokes.size(), 2u);
  for (const auto& s : l.strokes) EXPECT_EQ(std::pair(s.length, s.bend), std::pair(0.060, 0.0));
  // A bend larger than its stroke is not a valid stroke.
  r = run_sfrida({"calibration-set", "--out", (dir / "x.json").string(), "--lengths", "8", "--bends", "12"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bend 0.012 m"), std::string::npos) << r.err;
  // 48 long, strongly bent strokes do not fit the canvas.
  r = run_sfrida({"calibration-set", "--out", (dir / "x.json").string(), "--lengths", "12,30,50,70", "--bends",
                  "-12,0,12"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("do not fit the canvas"), std::string::npos) << r.err;
  r = run_sfrida({"calibration-set", "--out", (dir / "x.json").string(), "--set",
                  source_path("assets/calibration/grid48.json").string(), "--depths", "0.5"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--set"), std::string::npos) << r.err;
  r = run_sfrida({"calibration-set", "--out", (dir / "x.json").string(), "--depths", "0.5,deep"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--depths"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

// calibrate's old --iterations is the same option as --iters: config.toml
// records it as iters, and that config reproduces the run byte for byte.
TEST(OptionsCli, IterationsIsAHiddenAliasOfItersThatConfigTomlRecordsAsIters) {
  const fs::path dir = fresh_dir("options_iters");
  write_text(dir / "truth.json", slurp(source_path("models/brush_model.json")));
  const std::vector<std::string> args = {"calibrate", "--brush", source_path("models/brushes/round_8mm.json").string(),
                                         "--painter", "model", "--truth-model", (dir / "truth.json").string(),
                                         "--grid-size", "2x1x2", "--width", "256", "--photo-width", "700", "--quiet"};
  auto r = run_sfrida(with(args, {"--out", (dir / "old").string(), "--iterations", "3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string config = slurp(dir / "old" / "config.toml");
  EXPECT_NE(config.find("\niters=3\n"), std::string::npos) << config;
  EXPECT_EQ(config.find("iterations"), std::string::npos) << config;
  r = run_sfrida(with(args, {"--out", (dir / "new").string(), "--iters", "3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(fitted_model(dir / "new"), fitted_model(dir / "old"));
  std::string same_but_out = config;  // the same config.toml, but out=
  const std::string old_out = "out=\"" + (dir / "old").string() + "\"";
  ASSERT_NE(same_but_out.find(old_out), std::string::npos) << config;
  same_but_out.replace(same_but_out.find(old_out), old_out.size(), "out=\"" + (dir / "new").string() + "\"");
  EXPECT_EQ(slurp(dir / "new" / "config.toml"), same_but_out);
  r = run_sfrida({"calibrate", "--config", (dir / "old" / "config.toml").string(), "--out", (dir / "again").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(fitted_model(dir / "again"), fitted_model(dir / "old"));
  // An old config.toml that says iterations= still reads.
  write_text(dir / "old_style.toml", "[calibrate]\niterations=3\n");
  r = run_sfrida(with(args, {"--config", (dir / "old_style.toml").string(), "--out", (dir / "from_old").string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(fitted_model(dir / "from_old"), fitted_model(dir / "old"));
  // Both spellings at once, or a value out of range: exit 2 naming the option.
  r = run_sfrida(with(args, {"--out", (dir / "both").string(), "--iters", "3", "--iterations", "4"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--iter"), std::string::npos) << r.err;
  r = run_sfrida(with(args, {"--out", (dir / "too_many").string(), "--iterations", "501"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--iters = 501"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "too_many"));
}

}  // namespace
}  // namespace sfrida::test
