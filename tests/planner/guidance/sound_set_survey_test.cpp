// The varied sound set (scripts/make_sound_set.sh) generated at test time:
// it is byte-identical on a second run, and the built-in encoder separates
// the six survey classes on the held-out recordings by the nearest design
// centroid (docs/guidance.md#the-varied-sound-set).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "planner/guidance/sound_set_survey.hpp"

namespace sfrida::planner {
namespace {

namespace fs = std::filesystem;

void make_set(const fs::path& dir, const std::string& classes) {
  fs::remove_all(dir);
  const std::string cmd = std::string("bash '") + SFRIDA_SOURCE_DIR + "/scripts/make_sound_set.sh' '" + dir.string() +
                          "' all '" + classes + "' >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(SoundSet, SameSeedsGiveTheSameFiles) {
  const fs::path a = fs::current_path() / "sound_set_a", b = fs::current_path() / "sound_set_b";
  make_set(a, "rain");
  make_set(b, "rain");
  int files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    EXPECT_TRUE(bytes(e.path()) == bytes(b / e.path().filename())) << e.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 11);  // 10 recordings + the manifest
  // Different seeds give different recordings.
  EXPECT_FALSE(bytes(a / "rain_06.wav") == bytes(a / "rain_07.wav"));
}

TEST(SoundSet, HeldOutSurveyClassesSeparate) {
  const fs::path dir = fs::current_path() / "sound_set_survey";
  std::string classes;
  for (const auto& c : survey::kSurveyClasses) classes += c + " ";
  make_set(dir, classes);
  const auto all = survey::load_set(dir);
  std::vector<survey::Recording> design, heldout;
  for (const auto& r : all) (r.split == "design" ? design : heldout).push_back(r);
  ASSERT_EQ(design.size(), 30u);
  ASSERT_EQ(heldout.size(), 30u);
  const survey::Confusion m = survey::nearest_centroid(design, heldout, survey::kSurveyClasses);
  const double worst = survey::max_mean_cosine(survey::class_means(heldout, survey::kSurveyClasses));
  std::printf("held-out 6-way nearest design centroid: %d/30 recordings, %d/6 classes; largest class-mean cosine %.3f\n",
              m.correct(), m.classes_matched(), worst);
  // Measured 25/30, 5/6 and 0.750 (chance 5/30; 20/30, 5/6 and 0.962 before
  // issue #18's encoder; tests/bench/sound_survey, docs/guidance.md); bounds
  // with margin, so a change to the encoder that loses separation fails.
  EXPECT_GE(m.correct(), 21);
  EXPECT_GE(m.classes_matched(), 5);
  EXPECT_LE(worst, 0.85);
}

}  // namespace
}  // namespace sfrida::planner
