// The survey of the varied sound set as a benchmark program (docs/guidance.md#the-varied-sound-set):
//
//   scripts/make_sound_set.sh build/sound_set
//   build/tests/bench/sound_survey build/sound_set [--paint N | --cues]
//
// --cues prints the design split's median and spread of the audio encoder's
// raw cues, which set its normalisation.
// Prints, on the held-out split, the nearest design-centroid classification in
// the shared audio-visual space (6-way over the survey classes and 11-way over
// all) and the cosines between the held-out class means. With --paint N it
// plans a painting for each of the first N recordings per survey class of both
// splits and runs the paper's survey on the held-out ones: in round r the six
// candidates are the paintings of held-out recording r of each class, and for
// each of the six sounds of that round the candidates are ranked
//   (a) by the built-in encoder, cos(Image(painting), Audio(sound)), and
//   (b) by an independent judge (tests/bench/painting_judge.hpp): a
//       nearest-centroid classifier on simple image statistics fitted on the
//       design paintings, which picks the candidate nearest the centroid of
//       the sound's class.
// A reported figure, not a test.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/painting_judge.hpp"
#include "planner/guidance/sound_set_survey.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/optimize/optimize.hpp"

namespace {

using namespace sfrida::planner;

void print_confusion(const char* title, const survey::Confusion& m) {
  std::printf("%s: rows true class, columns chosen class\n%-13s", title, "");
  for (const auto& l : m.labels) std::printf(" %5.5s", l.c_str());
  std::printf("\n");
  for (std::size_t c = 0; c < m.labels.size(); ++c) {
    std::printf("%-13s", m.labels[c].c_str());
    for (int v : m.counts[c]) std::printf(" %5d", v);
    std::printf("\n");
  }
  std::printf("  correct %d/%d (%.1f %%), classes matched %d/%zu\n\n", m.correct(), m.total(),
              100.0 * m.correct() / std::max(m.total(), 1), m.classes_matched(), m.labels.size());
}

survey::Confusion empty_confusion(const std::vector<std::string>& labels) {
  return {labels, std::vector<std::vector<int>>(labels.size(), std::vector<int>(labels.size(), 0))};
}

struct Painting {
  int label{};
  std::vector<double> sound;     // Audio(recording)
  std::vector<double> encoding;  // Image(painting)
  std::vector<double> stats;     // the judge's image statistics
};

Painting plan_painting(const survey::Recording& r, int label) {
  PlanOptions o;  // as guidance_planning_test: 120 strokes x 80 iterations at 128 px
  o.strokes = 120;
  o.iterations = 80;
  o.width_px = 128;
  o.seed = 3;
  o.lr_scale = 1.0;
  const auto encoder = std::make_shared<CrossModalImageEncoder>();
  Objective objective;
  objective.add(std::make_shared<SoundTerm>(r.encoding, encoder), 1.0, "audio");
  const auto raster = sfrida::CanvasRaster::with_width(sfrida::CanvasSize{}, 128);
  const PlanResult p = optimize_plan(objective, o, BrushModel{}, sfrida::Image(raster.width_px, raster.height_px));
  Painting out{label, r.encoding, encoder->encode(p.planned), sfrida::bench::image_statistics(p.planned)};
  std::printf("  %-20s cos(Image(p), Audio(a)) %+.3f -> %+.3f; painting", r.file.c_str(),
              cosine_similarity(encoder->encode(p.initial), r.encoding), cosine_similarity(out.encoding, r.encoding));
  for (double v : out.encoding) std::printf(" %+.2f", v);
  std::printf("\n");
  return out;
}

// The paintings of the first `per_class` recordings of each survey class in `set`, grouped by round.
std::vector<std::vector<Painting>> plan_rounds(const std::vector<survey::Recording>& set, int per_class) {
  const auto& labels = survey::kSurveyClasses;
  std::vector<std::vector<Painting>> rounds(static_cast<std::size_t>(per_class));
  std::vector<int> done(labels.size(), 0);
  for (const auto& r : set) {
    const auto c = std::find(labels.begin(), labels.end(), r.label) - labels.begin();
    if (c == static_cast<long>(labels.size()) || done[c] >= per_class) continue;
    rounds[done[c]++].push_back(plan_painting(r, static_cast<int>(c)));
  }
  std::erase_if(rounds, [&](const auto& round) { return round.size() != labels.size(); });
  return rounds;
}

void paint_survey(const std::vector<survey::Recording>& design, const std::vector<survey::Recording>& heldout,
                  int per_class) {
  const auto& labels = survey::kSurveyClasses;
  const auto fit = plan_rounds(design, per_class), test = plan_rounds(heldout, per_class);
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  for (const auto& round : fit)
    for (const auto& p : round) {
      x.push_back(p.stats);
      y.push_back(p.label);
    }
  const sfrida::bench::NearestCentroidJudge judge(x, y, static_cast<int>(labels.size()));
  auto by_encoder = empty_confusion(labels), by_judge = empty_confusion(labels), judge_classes = empty_confusion(labels);
  for (const auto& round : test) {
    for (const auto& sound : round) {
      std::size_t enc = 0, jud = 0;
      for (std::size_t j = 1; j < round.size(); ++j) {
        if (cosine_similarity(round[j].encoding, sound.sound) > cosine_similarity(round[enc].encoding, sound.sound))
          enc = j;
        if (judge.distance(round[j].stats, sound.label) < judge.distance(round[jud].stats, sound.label)) jud = j;
      }
      ++by_encoder.counts[sound.label][round[enc].label];
      ++by_judge.counts[sound.label][round[jud].label];
      ++judge_classes.counts[sound.label][judge.classify(sound.stats)];
    }
  }
  std::printf("%zu rounds of 6 held-out paintings (judge fitted on %zu design paintings)\n\n", test.size(), x.size());
  print_confusion("survey, built-in encoder: painting chosen for each held-out sound", by_encoder);
  print_confusion("survey, independent judge: painting chosen for each held-out sound", by_judge);
  print_confusion("independent judge, class of each held-out painting", judge_classes);
}

// The encoder's raw cues over the design split: the median and standard
// deviation that centre and scale them (docs/guidance.md, "Normalisation").
void print_design_cues(const std::filesystem::path& dir, const std::vector<survey::Recording>& design) {
  const std::vector<std::string> names = {"log2(centroid/1 kHz)", "loudness dB", "attack dB", "log10 flatness",
                                          "fluctuation dB", "log2(onsets/s + 0.25)", "log2(roll-off/1 kHz)",
                                          "voiced fraction", "sustain"};
  std::vector<std::vector<double>> cues(names.size());
  for (const auto& r : design) {
    const AudioFeatures f = extract_audio_features(read_audio(dir / r.file));
    const double v[] = {std::log2(std::max(f.centroid_hz, 20.0) / 1000.0), f.loudness_db, f.attack_db,
                        std::log10(std::max(f.flatness, 1e-6)), f.fluctuation_db, std::log2(f.onset_rate + 0.25),
                        std::log2(std::max(f.rolloff_hz, 20.0) / 1000.0), f.voiced_fraction, f.sustain};
    for (std::size_t k = 0; k < names.size(); ++k) cues[k].push_back(v[k]);
  }
  std::printf("design split cues (%zu recordings): median, standard deviation\n", design.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    auto v = cues[k];
    std::sort(v.begin(), v.end());
    double m = 0, mm = 0;
    for (double x : v) {
      m += x;
      mm += x * x;
    }
    m /= v.size();
    std::printf("  %-24s %8.3f %8.3f\n", names[k].c_str(), v[v.size() / 2], std::sqrt(std::max(0.0, mm / v.size() - m * m)));
  }
  std::printf("\n");
}

int usage() {
  std::fprintf(stderr, "usage: sound_survey SET_DIR [--paint N | --cues]   (N >= 1 recordings per class)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const bool cues = argc == 3 && std::string(argv[2]) == "--cues";
  if (argc != 2 && !cues && !(argc == 4 && std::string(argv[2]) == "--paint")) return usage();
  const std::filesystem::path dir = argv[1];
  const int paint = argc == 4 ? std::atoi(argv[3]) : 0;
  if (argc == 4 && paint < 1) return usage();
  std::vector<survey::Recording> all;
  try {
    all = survey::load_set(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sound_survey: %s\n", e.what());
    return 2;
  }
  std::vector<survey::Recording> design, heldout;
  for (const auto& r : all) (r.split == "design" ? design : heldout).push_back(r);
  std::vector<std::string> every;
  for (const auto& r : all)
    if (std::find(every.begin(), every.end(), r.label) == every.end()) every.push_back(r.label);
  std::printf("%zu design and %zu held-out recordings, %zu classes\n\n", design.size(), heldout.size(), every.size());
  if (cues) {
    print_design_cues(dir, design);
    return 0;
  }
  print_confusion("held-out, 6 survey classes, nearest design centroid", survey::nearest_centroid(design, heldout, survey::kSurveyClasses));
  print_confusion("held-out, all classes, nearest design centroid", survey::nearest_centroid(design, heldout, every));
  const auto means = survey::class_means(heldout, survey::kSurveyClasses);
  std::printf("cosine of the held-out class-mean encodings\n%-13s", "");
  for (const auto& l : survey::kSurveyClasses) std::printf(" %6.6s", l.c_str());
  std::printf("\n");
  for (std::size_t a = 0; a < means.size(); ++a) {
    std::printf("%-13s", survey::kSurveyClasses[a].c_str());
    for (std::size_t b = 0; b < means.size(); ++b) std::printf(" %6.3f", cosine_similarity(means[a], means[b]));
    std::printf("\n");
  }
  std::printf("largest cosine between two survey class means: %.3f\n\n", survey::max_mean_cosine(means));
  if (paint > 0) paint_survey(design, heldout, paint);
  return 0;
}
