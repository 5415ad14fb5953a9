// The CLI's contract (docs/architecture.md#errors-and-exit-codes): bad input
// ends with one clear message naming what is wrong and exit status 2, and
// writes nothing. BadInputsByKind tries one of each kind of bad input the
// readers and option checks meet, and prints the table that
// docs/reliability.md#bad-input counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

TEST(Cli, VersionPrintsTheVersion) {
  const auto r = run_sfrida({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("sfrida " SFRIDA_VERSION_STRING), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandIsExit2) {
  const auto r = run_sfrida({"paint-a-masterpiece"});
  EXPECT_EQ(r.status, 2);
  // The message names the word and lists the commands.
  EXPECT_NE(r.err.find("command = paint-a-masterpiece: unknown command; the commands are plan, "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("calibrate"), std::string::npos) << r.err;
}

TEST(Cli, UnknownOptionIsExit2) {
  const auto r = run_sfrida({"render", "--plan", "p.json", "--out", "o.png", "--no-such-option"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no-such-option"), std::string::npos) << r.err;
}

const char* kPlan = R"({"format":"sfrida.plan","version":1,"canvas":{"width":0.254,"height":0.2032},
"brush":"round_8mm","palette":[[0.1,0.2,0.7]],
"strokes":[{"x":0.08,"y":0.1,"angle":0.3,"length":0.04,"bend":0.005,"z":0.5,"color":[0.1,0.2,0.7]}],"seed":1,"objectives":[]})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

struct BadInput {
  std::string kind;
  std::vector<std::string> args;  ///< "@OUT" is the output path (".png" added for render), "@DIR/x" a fixture file
  std::string names;              ///< what the message must name
};

TEST(Cli, BadInputsByKind) {
  const fs::path dir = fresh_dir("bad_inputs");
  write_text(dir / "plan.json", kPlan);
  write_text(dir / "truncated.json", std::string(kPlan).substr(0, 90));
  write_text(dir / "long.json", replaced(kPlan, "\"length\":0.04", "\"length\":0.4"));
  write_text(dir / "shallow.json", replaced(kPlan, "\"z\":0.5", "\"z\":-0.5"));
  write_text(dir / "unknown.json", replaced(kPlan, "\"seed\":1", "\"seed\":1,\"colour\":3"));
  write_text(dir / "v2.json", replaced(kPlan, "\"version\":1", "\"version\":2"));
  write_text(dir / "typed.json", replaced(kPlan, "\"x\":0.08", "\"x\":\"left\""));
  write_text(dir / "text.png", "not a PNG at all");
  write_text(dir / "text.wav", "RIFF not a wave file");
  write_text(dir / "palette.json", R"({"format":"sfrida.palette","version":1,"colors":[[0.1,0.2]]})");
  write_text(dir / "brush.json", R"({"format":"sfrida.brush","version":1})");
  write_text(dir / "grid.json", R"({"format":"sfrida.sweep","version":1,"brush":"nope.json","axes":[]})");
  const std::string target = source_path("assets/targets/sunset.png").string();
  const std::vector<BadInput> cases = {
      {"missing file", {"plan", "--target", "@DIR/none.png", "--out", "@OUT"}, "none.png"},
      {"missing file", {"execute", "--plan", "@DIR/none.json", "--out", "@OUT"}, "none.json"},
      {"missing file", {"plan", "--audio", "@DIR/none.wav", "--out", "@OUT"}, "none.wav"},
      {"missing file", {"execute", "--plan", "@DIR/plan.json", "--resume", "@DIR", "--out", "@OUT"}, "state.bin"},
      {"corrupt file", {"execute", "--plan", "@DIR/truncated.json", "--out", "@OUT"}, "truncated.json"},
      {"corrupt file", {"plan", "--target", "@DIR/text.png", "--out", "@OUT"}, "text.png"},
      {"corrupt file", {"plan", "--audio", "@DIR/text.wav", "--out", "@OUT"}, "text.wav"},
      {"corrupt file", {"execute", "--plan", "@DIR/plan.json", "--brush", "@DIR/brush.json", "--out", "@OUT"},
       "brush.json"},
      {"field out of range", {"execute", "--plan", "@DIR/long.json", "--out", "@OUT"}, "strokes[0].length"},
      {"field out of range", {"render", "--plan", "@DIR/shallow.json", "--out", "@OUT"}, "strokes[0].z"},
      {"field out of range", {"plan", "--target", target, "--palette", "@DIR/palette.json", "--out", "@OUT"},
       "palette.json"},
      {"unknown field", {"render", "--plan", "@DIR/unknown.json", "--out", "@OUT"}, "colour"},
      {"wrong type", {"render", "--plan", "@DIR/typed.json", "--out", "@OUT"}, "strokes[0].x"},
      {"other version", {"render", "--plan", "@DIR/v2.json", "--out", "@OUT"}, "version"},
      {"option out of range", {"plan", "--target", target, "--strokes", "0", "--out", "@OUT"}, "--strokes = 0"},
      {"option out of range", {"plan", "--target", target, "--width", "5000", "--out", "@OUT"}, "--width = 5000"},
      {"option out of range", {"plan", "--audio", "@DIR/none.wav", "--w-audio", "-1", "--out", "@OUT"}, "--w-audio"},
      {"option out of range", {"paint", "--target", target, "--batches", "0", "--out", "@OUT"}, "--batches = 0"},
      {"option out of range", {"execute", "--plan", "@DIR/plan.json", "--video-fps", "0", "--out", "@OUT"},
       "--video-fps = 0"},
      {"option out of range",
       {"calibrate", "--heldout", "1", "--brush", source_path("models/brushes/round_8mm.json").string(), "--out", "@OUT"},
       "--heldout = 1"},
      {"bad option value", {"execute", "--plan", "@DIR/plan.json", "--robot", "ur5", "--out", "@OUT"}, "--robot: ur5 not in {xarm7,xarm6}"},
      {"bad option value", {"sweep", "--grid", "@DIR/grid.json", "--out", "@OUT"}, "brush"},
      {"malformed command line", {"paint-a-masterpiece"}, "paint-a-masterpiece: unknown command"},
      {"malformed command line", {"plan", "--target", target, "--out", "@OUT", "--no-such-option"}, "no-such-option"},
      {"malformed command line", {"plan", "--target", target}, "--out"},
      {"malformed command line", {"plan", "--target", target, "--strokes", "many", "--out", "@OUT"}, "many"},
  };
  std::map<std::string, int> by_kind;
  int k = 0;
  for (const BadInput& c : cases) {
    const fs::path out = dir / ("out" + std::to_string(k++));
    std::vector<std::string> args;
    for (std::string a : c.args) {
      if (a == "@OUT") a = out.string() + (c.args.front() == "render" ? ".png" : "");
      else if (a.starts_with("@DIR")) a = dir.string() + a.substr(4);
      args.push_back(a);
    }
    const auto r = run_sfrida(args);
    const std::string message = r.err.substr(0, r.err.find('\n'));
    std::printf("%-22s | exit %d | %s\n", c.kind.c_str(), r.status, message.c_str());
    EXPECT_EQ(r.status, 2) << c.kind << ": " << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.kind << ": the message must name " << c.names << ": "
                                                       << r.err;
    // One line; CLI11 adds its "Run with --help" hint to a malformed command line.
    const long lines = std::count(r.err.begin(), r.err.end(), '\n') -
                       (r.err.find("\nRun with --help") != std::string::npos ? 1 : 0);
    EXPECT_EQ(lines, 1) << c.kind << ": one line: " << r.err;
    EXPECT_FALSE(fs::exists(out) || fs::exists(out.string() + ".png")) << c.kind << ": wrote " << out;
    ++by_kind[c.kind];
  }
  std::printf("%zu bad inputs:", cases.size());
  for (const auto& [kind, n] : by_kind) std::printf(" %s %d;", kind.c_str(), n);
  std::printf("\n");
}

}  // namespace
}  // namespace sfrida::test
