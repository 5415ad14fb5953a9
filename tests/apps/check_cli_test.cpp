// `sfrida check` on the report.json of a real (small) `sfrida plan` run: bounds
// that hold and bounds that fail (named with the measured value), the JUnit
// file (valid against tests/apps/junit.xsd with libxml2's xmllint, counts and
// messages read back through XPath), and bad input ending in exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

// "key=value" with 17 significant digits.
std::string bound(const std::string& key, double value) {
  std::ostringstream s;
  s.precision(17);
  s << key << "=" << value;
  return s.str();
}

// xmllint --xpath EXPR FILE: what libxml2 reads from the file.
std::string xpath(const fs::path& file, const std::string& expr) {
  const auto r = run_program("xmllint", {"--xpath", expr, file.string()});
  EXPECT_EQ(r.status, 0) << expr << ": " << r.err;
  std::string out = r.out;
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

class CheckCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fresh_dir("check_cli"));
    const auto r = run_sfrida({"plan", "--target", source_path("assets/targets/sunset.png").string(), "--strokes",
                               "20", "--iters", "20", "--width", "128", "--seed", "2", "--out",
                               (*dir_ / "run").string(), "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto report = nlohmann::json::parse(slurp(*dir_ / "run" / "report.json"));
    ssim_ = report.at("metrics").at("planned_vs_target").at("ssim").get<double>();
    final_loss_ = report.at("loss").at("final").at("total").get<double>();
    first_curve_loss_ = report.at("loss").at("curve").at(0).at("total").get<double>();
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string report() { return (*dir_ / "run" / "report.json").string(); }
  static fs::path* dir_;
  static double ssim_, final_loss_, first_curve_loss_;
};
fs::path* CheckCli::dir_ = nullptr;
double CheckCli::ssim_ = 0.0, CheckCli::final_loss_ = 0.0, CheckCli::first_curve_loss_ = 0.0;

TEST_F(CheckCli, BoundsThatHoldExitZeroAndPrintEachMeasuredValue) {
  ASSERT_GT(ssim_, 0.0);
  const auto r = run_sfrida({"check", report(), "--min", bound("metrics.planned_vs_target.ssim", ssim_ - 0.01),
                             "--max", bound("loss.final.total", final_loss_ * 1.01), "--max",
                             bound("loss.curve.0.total", first_curve_loss_), "--min", "seed=2"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("pass metrics.planned_vs_target.ssim = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pass loss.curve.0.total = "), std::string::npos) << r.out;  // an array index
  EXPECT_NE(r.out.find("pass seed = 2 (min 2)"), std::string::npos) << r.out;       // equality holds
  EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
}

TEST_F(CheckCli, AFailedBoundExitsOneNamingEachFailedBoundWithItsValue) {
  const auto r = run_sfrida({"check", report(), "--min", bound("metrics.planned_vs_target.ssim", ssim_ + 0.01),
                             "--max", bound("loss.final.total", final_loss_ * 0.5), "--max",
                             bound("loss.final.total", final_loss_ * 2.0)});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("2 of 3 bounds failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("metrics.planned_vs_target.ssim = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", below the min "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("loss.final.total = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", above the max "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("FAIL metrics.planned_vs_target.ssim"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pass loss.final.total"), std::string::npos) << r.out;
}

TEST_F(CheckCli, JunitFileIsValidAndNamesEveryBound) {
  const fs::path xml = *dir_ / "check.xml";
  const auto r = run_sfrida({"check", report(), "--quiet", "--junit", xml.string(), "--min",
                             bound("metrics.planned_vs_target.ssim", ssim_ + 0.01), "--max",
                             bound("loss.final.total", final_loss_ * 1.01), "--min", "seed=1"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
  ASSERT_TRUE(fs::exists(xml));
  const auto valid = run_program("xmllint", {"--noout", "--schema", source_path("tests/apps/junit.xsd").string(),
                                             xml.string()});
  EXPECT_EQ(valid.status, 0) << valid.err << slurp(xml);
  EXPECT_EQ(xpath(xml, "count(/testsuites/testsuite/testcase)"), "3");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@tests)"), "3");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@failures)"), "1");
  EXPECT_EQ(xpath(xml, "string(/testsuites/testsuite/@failures)"), "1");
  EXPECT_EQ(xpath(xml, "string(/testsuites/testsuite/@name)"), report());
  EXPECT_EQ(xpath(xml, "count(//testcase/failure)"), "1");
  const std::string failed = xpath(xml, "string(//testcase[failure]/@name)");
  EXPECT_EQ(failed.rfind("metrics.planned_vs_target.ssim >= ", 0), 0u) << failed;
  const std::string message = xpath(xml, "string(//failure/@message)");
  EXPECT_NE(message.find("metrics.planned_vs_target.ssim = "), std::string::npos) << message;
  EXPECT_NE(message.find("below the min"), std::string::npos) << message;
  // The --min bounds, then the --max bounds.
  EXPECT_EQ(xpath(xml, "string(//testcase[2]/@name)"), "seed >= 1");
  EXPECT_EQ(xpath(xml, "string(//testcase[3]/@name)").rfind("loss.final.total <= ", 0), 0u);

  // The schema has teeth: a testcase without a name does not validate.
  const fs::path broken = *dir_ / "broken.xml";
  std::string text = slurp(xml);
  const std::string attr = " name=\"seed &gt;= 1\"";
  ASSERT_NE(text.find(attr), std::string::npos) << text;
  text.erase(text.find(attr), attr.size());
  write_text(broken, text);
  EXPECT_NE(run_program("xmllint", {"--noout", "--schema", source_path("tests/apps/junit.xsd").string(),
                                    broken.string()}).status, 0);

  // Every bound holding: no failure element, and the same bytes for the same check.
  const fs::path pass = *dir_ / "pass.xml";
  const std::vector<std::string> ok = {"check", report(), "--quiet", "--junit", pass.string(), "--min", "seed=1"};
  ASSERT_EQ(run_sfrida(ok).status, 0);
  EXPECT_EQ(xpath(pass, "count(//failure)"), "0");
  const std::string first = slurp(pass);
  ASSERT_EQ(run_sfrida(ok).status, 0);
  EXPECT_EQ(slurp(pass), first);
}

TEST_F(CheckCli, BadInputExitsTwoNamingWhatIsWrongAndWritesNoJunit) {
  const fs::path corrupt = *dir_ / "corrupt.json";
  write_text(corrupt, "{\"metrics\": {\"ssim\": 0.5");
  const fs::path array = *dir_ / "array.json";
  write_text(array, "[1, 2]");
  const fs::path xml = *dir_ / "bad.xml";
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> messages;
  };
  const std::vector<Case> cases = {
      {{"check", (*dir_ / "missing.json").string(), "--min", "seed=1"}, {"missing.json"}},
      {{"check", corrupt.string(), "--min", "metrics.ssim=0.1"}, {"corrupt.json"}},
      {{"check", array.string(), "--min", "seed=1"}, {"must be a JSON object"}},
      {{"check", report(), "--min", "metrics.planned_vs_target.ssmi=0.7"},
       {"no metrics.planned_vs_target.ssmi in the report", "metrics.planned_vs_target has keys l1, ssim"}},
      {{"check", report(), "--max", "loss.curve.999999.total=1"}, {"no loss.curve.999999", "an array of"}},
      {{"check", report(), "--max", "loss.curve.99999999999999999999999=1"}, {"no loss.curve.9999999"}},
      {{"check", report(), "--min", "command=1"}, {"command: is string, not a number"}},
      {{"check", report(), "--min", "seed"}, {"--min = seed: must be KEY=VALUE"}},
      {{"check", report(), "--max", "seed=1e999"}, {"--max = seed=1e999: VALUE \"1e999\" must be a finite number"}},
      {{"check", report(), "--min", "metrics..ssim=1"}, {"without empty parts"}},
      {{"check", report()}, {"give at least one bound"}},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--junit", xml.string()});
    const auto r = run_sfrida(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.status, 2) << joined << "\n" << r.err;
    for (const auto& m : c.messages) EXPECT_NE(r.err.find(m), std::string::npos) << joined << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(xml)) << joined;
  }
}

}  // namespace
}  // namespace sfrida::test
