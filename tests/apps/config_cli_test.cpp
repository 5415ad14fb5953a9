// Provenance and --config end to end on a small `sfrida plan`: report.json
// records argv as given, the effective options, the version, the git commit
// and the sha256 of the inputs; the run folder's config.toml passed back with
// --config reproduces the run byte for byte (report.json but the argv that
// says how it was started); a bad config file ends in exit 2 naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/run_folder_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

// A palette file: an input the provenance must hash, and one that excludes --palette-size.
const char* kPalette = R"({"format":"sfrida.palette","version":1,"colors":[[0.9,0.5,0.1],[0.1,0.2,0.6],[0.95,0.9,0.8]]})";

std::vector<std::string> plan_args(const fs::path& out, const fs::path& palette) {
  return {"plan",    "--target", source_path("assets/targets/sunset.png").string(), "--palette", palette.string(),
          "--strokes", "20",     "--iters", "15", "--width", "96", "--seed", "5", "--quiet", "--out", out.string()};
}

TEST(ConfigCli, ReportRecordsProvenanceAndConfigTomlReproducesTheRun) {
  const fs::path dir = fresh_dir("config_cli");
  const fs::path palette = dir / "palette.json";
  write_text(palette, kPalette);
  const fs::path run = dir / "run", first = dir / "first";
  const auto args = plan_args(run, palette);
  const auto r = run_sfrida(args);
  ASSERT_EQ(r.status, 0) << r.err;
  fs::rename(run, first);

  // Provenance: argv as given, the effective options, version, commit, input hashes.
  const auto report = nlohmann::json::parse(slurp(first / "report.json"));
  const auto& p = report.at("provenance");
  std::vector<std::string> argv = {SFRIDA_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  EXPECT_EQ(p.at("argv").get<std::vector<std::string>>(), argv);
  EXPECT_EQ(p.at("program"), "sfrida");
  EXPECT_EQ(p.at("version"), SFRIDA_VERSION_STRING);
  EXPECT_EQ(p.at("command"), "plan");
  const std::string commit = p.at("git_commit");
  // The build's commit is one of this checkout's (HEAD itself unless a commit came after the build).
  const auto git = run_program("git", {"-C", SFRIDA_SOURCE_DIR, "rev-parse", "HEAD"});
  if (git.status == 0) {
    EXPECT_EQ(commit.size(), 40u) << commit;
    EXPECT_EQ(run_program("git", {"-C", SFRIDA_SOURCE_DIR, "merge-base", "--is-ancestor", commit, "HEAD"}).status, 0)
        << commit << " is not in the history of " << git.out;
    EXPECT_TRUE(p.at("git_tree") == "clean" || p.at("git_tree") == "modified") << p.at("git_tree");
  } else {
    EXPECT_EQ(commit, "unknown");
  }
  const auto& o = p.at("options");
  EXPECT_EQ(o.at("strokes"), "20");
  EXPECT_EQ(o.at("iters"), "15");
  EXPECT_EQ(o.at("quiet"), true);
  EXPECT_EQ(o.at("lr-scale"), "0.2");  // a default, not given
  EXPECT_FALSE(o.contains("palette-size")) << "excluded by --palette";
  EXPECT_EQ(o.at("out"), run.string());
  std::map<std::string, std::string> hashes;
  for (const auto& in : p.at("inputs")) hashes[in.at("from").get<std::string>()] = in.at("sha256").get<std::string>();
  ASSERT_TRUE(hashes.contains("--target") && hashes.contains("--palette")) << p.at("inputs").dump();
  const auto sum = run_program("sha256sum", {source_path("assets/targets/sunset.png").string(), palette.string()});
  ASSERT_EQ(sum.status, 0) << sum.err;
  EXPECT_EQ(sum.out.substr(0, 64), hashes["--target"]);
  EXPECT_EQ(sum.out.substr(sum.out.find('\n') + 1, 64), hashes["--palette"]);

  // config.toml: the command's section and its effective options.
  const std::string toml = slurp(first / "config.toml");
  EXPECT_NE(toml.find("\n[plan]\n"), std::string::npos) << toml;
  EXPECT_NE(toml.find("\nstrokes=20\n"), std::string::npos) << toml;
  EXPECT_NE(toml.find("\nw-structure=0.02\n"), std::string::npos) << toml;
  EXPECT_EQ(toml.find("palette-size"), std::string::npos) << toml;

  // Passed back, it repeats the run into the folder it names: every file the
  // same bytes, report.json but its argv (which says --config).
  const fs::path config = first / "config.toml";
  const auto again = run_sfrida({"plan", "--config", config.string()});
  ASSERT_EQ(again.status, 0) << again.err;
  const auto a = outputs_of(first, {"timings.json"}), b = outputs_of(run, {"timings.json"});
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.contains(name)) << name;
    if (name == "report.json") continue;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs in the run from config.toml";
  }
  auto ra = nlohmann::json::parse(a.at("report.json")), rb = nlohmann::json::parse(b.at("report.json"));
  EXPECT_EQ(rb["provenance"]["argv"], nlohmann::json({SFRIDA_EXE, "plan", "--config", config.string()}));
  ra["provenance"].erase("argv");
  rb["provenance"].erase("argv");
  EXPECT_EQ(ra, rb);

  // The command line wins over the file: another folder, another seed.
  const fs::path other = dir / "other";
  ASSERT_EQ(run_sfrida({"plan", "--config", config.string(), "--out", other.string(), "--seed", "6"}).status, 0);
  const auto ro = nlohmann::json::parse(slurp(other / "report.json"));
  EXPECT_EQ(ro.at("seed"), 6);
  EXPECT_EQ(ro.at("options").at("strokes"), 20);
  EXPECT_NE(slurp(other / "plan.json"), a.at("plan.json"));
}

TEST(ConfigCli, BadConfigFilesExitTwoNamingTheProblem) {
  const fs::path dir = fresh_dir("config_bad");
  const std::string target = source_path("assets/targets/sunset.png").string();
  struct Case {
    std::string toml, message;
  };
  const std::vector<Case> cases = {
      {"[plan]\nstrokez=20\n", "plan.strokez"},                       // an unknown key
      {"[plan]\nstrokes=\"many\"\n", "--strokes"},                    // not a number
      {"[plan]\nstrokes=0\n", "--strokes"},                           // out of range
      {"strokes=20\n", "strokes"},                                    // no section: not an option of the program
      {"[plan]\nrobot=\"ur5\"\n", "plan.robot"},                      // an option of another command
  };
  int k = 0;
  for (const auto& c : cases) {
    const std::string n = std::to_string(k++);  // appended, not "c" + n: GCC 12 warns falsely (-Wrestrict)
    const fs::path file = dir / "toml" / n;
    fs::create_directories(file.parent_path());
    write_text(file, c.toml);
    const fs::path out = dir / "out" / n;
    const auto r = run_sfrida({"plan", "--config", file.string(), "--target", target, "--iters", "2", "--out",
                               out.string(), "--quiet"});
    EXPECT_EQ(r.status, 2) << c.toml << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.toml << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.toml;
  }
  const auto missing = run_sfrida({"plan", "--config", (dir / "none.toml").string(), "--target", target, "--out",
                                   (dir / "o").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("none.toml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace sfrida::test
