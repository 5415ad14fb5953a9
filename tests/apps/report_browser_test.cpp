// report.html in a real browser: Debian's chromium, headless, loads the page
// of a plan run and of an execute run from file:// with every network path
// shut (a resolver that resolves nothing, a proxy on a dead loopback port),
// and the test checks that every image and the video loaded, that nothing
// was sent over a socket (its net log), that no script failed, and that a
// screenshot is not blank (docs/report.md#the-browser-test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "sfrida/core/image.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

struct PageLoad {
  int status{-1};
  std::string dom, log;
  nlohmann::json net_log;
};

std::vector<std::string> isolated_browser(const fs::path& work) {
  fs::remove_all(work / "profile");
  return {"--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
          "--disable-component-update", "--disable-sync", "--no-first-run", "--no-default-browser-check",
          "--user-data-dir=" + (work / "profile").string(),
          // Nothing leaves the machine: names resolve to nothing, and anything that
          // still tries goes to a proxy on a loopback port where nobody listens.
          "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=http://127.0.0.1:9",
          "--proxy-bypass-list=<-loopback>", "--enable-logging=stderr", "--v=0",
          // Lets the page's load handler and the video's loadeddata run before the dump.
          "--virtual-time-budget=8000"};
}

PageLoad load_page(const fs::path& page, const fs::path& work) {
  std::vector<std::string> args = isolated_browser(work);
  args.push_back("--log-net-log=" + (work / "net_log.json").string());
  args.push_back("--dump-dom");
  args.push_back("file://" + fs::absolute(page).string());
  const CliResult r = run_program("chromium", args);
  PageLoad load{r.status, r.out, r.err, nlohmann::json::object()};
  try {
    load.net_log = nlohmann::json::parse(slurp(work / "net_log.json"));
  } catch (const nlohmann::json::exception&) {
    // Left empty: the test then fails on the missing net log.
  }
  return load;
}

std::string body_attribute(const std::string& dom, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, re) ? m[1].str() : "";
}

// Events that carry bytes out of the browser over a socket.
int bytes_sent_events(const nlohmann::json& net_log) {
  if (!net_log.contains("constants") || !net_log.contains("events")) return -1;
  std::vector<int> sent;
  for (const auto& [name, id] : net_log["constants"]["logEventTypes"].items())
    if (name.ends_with("BYTES_SENT")) sent.push_back(id.get<int>());
  int count = 0;
  for (const auto& e : net_log["events"])
    if (std::find(sent.begin(), sent.end(), e["type"].get<int>()) != sent.end()) ++count;
  return count;
}

// Pixels of the screenshot that differ from the page's background (#fafafa).
double inked_fraction(const Image& shot) {
  long inked = 0;
  for (int v = 0; v < shot.height; ++v)
    for (int u = 0; u < shot.width; ++u) {
      const Rgb p = shot.pixel(u, v);
      if (std::abs(p.r - 0xfa / 255.0) + std::abs(p.g - 0xfa / 255.0) + std::abs(p.b - 0xfa / 255.0) > 0.05) ++inked;
    }
  return static_cast<double>(inked) / (static_cast<double>(shot.width) * shot.height);
}

void expect_clean_load(const PageLoad& load, const std::string& images, const std::string& videos) {
  ASSERT_EQ(load.status, 0) << load.log;
  EXPECT_EQ(body_attribute(load.dom, "data-images-loaded"), images);
  EXPECT_EQ(body_attribute(load.dom, "data-videos-loaded"), videos);
  EXPECT_EQ(load.dom.find("<p class=\"missing\">"), std::string::npos);
  EXPECT_EQ(bytes_sent_events(load.net_log), 0) << "the browser sent bytes over a socket";
  // chromium logs the page's console errors and uncaught exceptions as CONSOLE lines.
  EXPECT_EQ(load.log.find("Uncaught"), std::string::npos) << load.log;
}

fs::path plan_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("report_plan") / "run";
    const CliResult r = run_sfrida({"plan", "--target", source_path("assets/targets/sunset.png").string(), "--audio",
                                    source_path("assets/sounds/thunder.wav").string(), "--emotion", "awe", "--strokes",
                                    "24", "--iters", "30", "--width", "96", "--out", d.string(), "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return dir;
}

TEST(ReportBrowser, PlanReportLoadsEveryImageWithoutNetwork) {
  const fs::path run = plan_run();
  for (const char* f : {"report.html", "report_montage.png", "report_loss.png", "report_audio.png"})
    ASSERT_TRUE(fs::exists(run / f)) << f;
  const std::string html = slurp(run / "report.html");
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_NE(html.find("awe"), std::string::npos) << "the emotion is among the inputs";
  const PageLoad load = load_page(run / "report.html", fresh_dir("report_plan_browser"));
  expect_clean_load(load, "3/3", "0/0");
}

TEST(ReportBrowser, ScreenshotOfThePlanReportIsNotBlank) {
  const fs::path run = plan_run();
  const fs::path work = fresh_dir("report_plan_shot");
  std::vector<std::string> args = isolated_browser(work);
  args.push_back("--window-size=1200,1800");
  args.push_back("--screenshot=" + (work / "shot.png").string());
  args.push_back("file://" + fs::absolute(run / "report.html").string());
  const CliResult r = run_program("chromium", args);
  ASSERT_EQ(r.status, 0) << r.err;
  const Image shot = read_image(work / "shot.png");
  EXPECT_EQ(shot.width, 1200);
  // The montage, the loss plot and the audio picture fill a good part of the window.
  EXPECT_GT(inked_fraction(shot), 0.15);
}

TEST(ReportBrowser, AMissingImageIsSeenAndNamed) {
  const fs::path run = fresh_dir("report_missing") / "run";
  fs::create_directories(run);
  for (const auto& e : fs::directory_iterator(plan_run())) fs::copy(e.path(), run / e.path().filename());
  fs::remove(run / "report_loss.png");
  const PageLoad load = load_page(run / "report.html", fresh_dir("report_missing_browser"));
  ASSERT_EQ(load.status, 0) << load.log;
  EXPECT_EQ(body_attribute(load.dom, "data-images-loaded"), "2/3");
  EXPECT_NE(load.dom.find("<p class=\"missing\">missing image: report_loss.png</p>"), std::string::npos);
}

const char* kPlan = R"({"format":"sfrida.plan","version":1,"canvas":{"width":0.254,"height":0.2032},
"brush":"round_8mm","palette":[[0.1,0.2,0.7],[0.8,0.2,0.1]],
"strokes":[{"x":0.08,"y":0.1,"angle":0.3,"length":0.04,"bend":0.005,"z":0.5,"color":[0.1,0.2,0.7]},
{"x":0.15,"y":0.06,"angle":1.2,"length":0.03,"bend":0,"z":0.6,"color":[0.8,0.2,0.1]}],"seed":1,"objectives":[]})";

TEST(ReportBrowser, ExecuteReportPlaysItsVideoInline) {
  const fs::path dir = fresh_dir("report_execute");
  write_text(dir / "plan.json", kPlan);
  const CliResult r = run_sfrida({"execute", "--plan", (dir / "plan.json").string(), "--out", (dir / "run").string(),
                                  "--video-speed", "16", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"report.html", "report_montage.png", "video.mp4", "painted.png"})
    ASSERT_TRUE(fs::exists(dir / "run" / f)) << f;
  const PageLoad load = load_page(dir / "run" / "report.html", fresh_dir("report_execute_browser"));
  expect_clean_load(load, "2/2", "1/1");
}

}  // namespace
}  // namespace sfrida::test
