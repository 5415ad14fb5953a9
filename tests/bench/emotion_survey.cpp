// The emotion survey (docs/guidance.md#the-emotion-survey): one painting per
// ArtEmis emotion (the emotion term alone, 120 strokes x 80 iterations at
// 128 px, seed 3 unless --seed says otherwise, white canvas, as the sound survey), then, for each emotion,
// the painting chosen among the nine
//   (a) by the built-in E_img (ColorEmotionModel): the highest score of that
//       emotion, and whether the painting's own top emotion is its target;
//   (b) by an independent colour-emotion judge (tests/bench/color_emotion_judge.hpp:
//       Valdez & Mehrabian 1994 PAD from HSL brightness and saturation,
//       Russell's 1980 circumplex directions).
// It also prints stroke statistics of each plan (mean length, bend, press,
// the spread of stroke directions, their horizontality) and their
// correlation with the emotions' circumplex arousal, each painting's stroke
// arousal, and E_img's colour (P, A) against the emotion's target. A
// reported figure, not a test.
//
//   build/tests/bench/emotion_survey [--place-weight W] [--seed N]
//
// --place-weight W sets the weight of the emotion term's place term
// (default kEmotionPlaceWeight; 0 is the cosine loss alone), so the
// variants of docs/guidance.md#the-emotion-survey can be re-run; --seed N
// the planner's seed (default 3), to see how the figures move with it.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string_view>
#include <vector>

#include "bench/color_emotion_judge.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/optimize/optimize.hpp"

namespace {

using namespace sfrida::planner;

struct StrokeStats {
  double length_mm{}, bend_mm{}, press{}, direction_spread{}, horizontal{};
};

// Means over the strokes; direction spread = 1 - |mean of exp(2i angle)|
// (0 all parallel, 1 evenly spread; strokes are undirected lines);
// horizontal = mean cos(2 angle) (+1 all horizontal, -1 all vertical).
StrokeStats stroke_stats(const Plan& plan) {
  StrokeStats s;
  double c = 0, d = 0;
  for (const auto& k : plan.strokes) {
    s.length_mm += 1000.0 * k.length;
    s.bend_mm += 1000.0 * std::abs(k.bend);
    s.press += k.z;
    c += std::cos(2.0 * k.angle);
    d += std::sin(2.0 * k.angle);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, plan.strokes.size()));
  s.length_mm /= n;
  s.bend_mm /= n;
  s.press /= n;
  s.direction_spread = 1.0 - std::hypot(c, d) / n;
  s.horizontal = c / n;
  return s;
}

struct SurveyArgs {
  double place_weight{kEmotionPlaceWeight};
  std::uint64_t seed{3};
};

// The options from the command line; exits 2 on bad input.
SurveyArgs survey_args(int argc, char** argv) {
  SurveyArgs args;
  const char* usage = "usage: emotion_survey [--place-weight W] [--seed N]";
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a != "--place-weight" && a != "--seed") {
      std::fprintf(stderr, "emotion_survey: unknown argument '%s' (%s)\n", argv[i], usage);
      std::exit(2);
    }
    if (i + 1 == argc) {
      std::fprintf(stderr, "emotion_survey: %s needs a value (%s)\n", argv[i], usage);
      std::exit(2);
    }
    const std::string_view v = argv[++i];
    const char* end = v.data() + v.size();
    if (a == "--place-weight") {
      double& w = args.place_weight;
      const auto [ptr, ec] = std::from_chars(v.data(), end, w);
      if (ec != std::errc() || ptr != end || !std::isfinite(w) || w < 0.0) {
        std::fprintf(stderr, "emotion_survey: --place-weight: '%s' is not a number >= 0\n", argv[i]);
        std::exit(2);
      }
    } else {
      const auto [ptr, ec] = std::from_chars(v.data(), end, args.seed);
      if (ec != std::errc() || ptr != end) {
        std::fprintf(stderr, "emotion_survey: --seed: '%s' is not a whole number >= 0\n", argv[i]);
        std::exit(2);
      }
    }
  }
  return args;
}

// What the judge would choose if every painting sat exactly on its target:
// each target's brightness and saturation (Valdez & Mehrabian inverted, in
// E_img's B, S), standardised over the nine as the judge standardises its
// candidates, through the judge's own choice rule. A bound on what placing
// the paintings can give the judge, approximate because the judge reads HSL
// means, not E_img's B and S.
std::vector<int> judge_on_the_targets() {
  std::array<double, kEmotionCount> B{}, S{};
  const double det = 0.69 * 0.60 - 0.22 * -0.31;
  for (int k = 0; k < kEmotionCount; ++k) {
    const Pad t = emotion_prototype(k);
    B[k] = (0.60 * t.pleasure - 0.22 * t.arousal) / det;
    S[k] = (0.31 * t.pleasure + 0.69 * t.arousal) / det;
  }
  const auto standardise = [](std::array<double, kEmotionCount>& x) {
    double m = 0, mm = 0;
    for (double v : x) m += v, mm += v * v;
    m /= kEmotionCount;
    const double sd = std::sqrt(std::max(1e-12, mm / kEmotionCount - m * m));
    for (double& v : x) v = (v - m) / sd;
  };
  standardise(B);
  standardise(S);
  std::vector<std::array<double, 3>> pad;
  for (int k = 0; k < kEmotionCount; ++k)
    pad.push_back({0.69 * B[k] + 0.22 * S[k], -0.31 * B[k] + 0.60 * S[k], -0.76 * B[k] + 0.32 * S[k]});
  return sfrida::bench::judge_choices(pad);
}

}  // namespace

int main(int argc, char** argv) {
  const SurveyArgs args = survey_args(argc, argv);
  const double place_weight = args.place_weight;
  std::printf("place weight %.3g, planner seed %llu\n", place_weight, static_cast<unsigned long long>(args.seed));
  const auto model = std::make_shared<ColorEmotionModel>();
  const auto raster = sfrida::CanvasRaster::with_width(sfrida::CanvasSize{}, 128);
  std::vector<sfrida::Image> paintings;
  std::vector<EmotionVector> scores;
  int own_top = 0;
  std::printf("%-15s %-15s %6s %6s %6s %6s | %8s %6s %5s %6s %6s %6s %6s\n", "emotion", "E_img top", "L_hsl",
              "S_hsl", "score", "K", "length", "bend", "press", "spread", "horiz", "coher", "edges");
  std::vector<StrokeStats> stats;
  for (int e = 0; e < kEmotionCount; ++e) {
    PlanOptions o;
    o.strokes = 120;
    o.iterations = 80;
    o.width_px = 128;
    o.seed = args.seed;
    o.lr_scale = 1.0;
    EmotionVector target{};
    target[e] = 1.0;
    Objective objective;
    objective.add(std::make_shared<EmotionTerm>(target, model, place_weight), 1.0, "emotion");
    const PlanResult r = optimize_plan(objective, o, BrushModel{}, sfrida::Image(raster.width_px, raster.height_px));
    paintings.push_back(r.planned);
    scores.push_back(model->predict(r.planned));
    const int top = top_emotion(scores.back());
    own_top += top == e;
    const auto hs = sfrida::bench::hsl_means(r.planned);
    const auto st = stroke_stats(r.plan);
    stats.push_back(st);
    const ImageDescriptors d = compute_descriptors(r.planned);
    std::printf("%-15s %-15s %6.3f %6.3f %6.3f %+6.2f | %6.1fmm %4.1fmm %5.2f %6.2f %+6.2f %6.3f %6.2f\n",
                std::string(emotion_names()[e]).c_str(), std::string(emotion_names()[top]).c_str(), hs.brightness,
                hs.saturation, scores.back()[e], ColorEmotionModel::stroke_arousal(d), st.length_mm, st.bend_mm,
                st.press, st.direction_spread, st.horizontal, d[Descriptor::coherence], d[Descriptor::edge_density]);
  }
  const auto pad = sfrida::bench::valdez_mehrabian_pad(paintings);
  const auto judge = sfrida::bench::judge_choices(pad);
  int by_model = 0, by_judge = 0;
  double miss = 0.0;  // mean distance of a painting's colour (P, A) from its emotion's target
  double k_miss = 0.0;  // mean |K - A_k| of its stroke arousal
  std::printf("\n%-15s %-15s %-15s   judged P, A, D of the emotion's own painting\n", "emotion", "E_img chooses",
              "judge chooses");
  std::printf("%48s   then E_img's colour P, A (its target's)\n", "");
  for (int e = 0; e < kEmotionCount; ++e) {
    int best = 0;
    for (int i = 1; i < kEmotionCount; ++i)
      if (scores[i][e] > scores[best][e]) best = i;
    by_model += best == e;
    by_judge += judge[e] == e;
    const Pad own = ColorEmotionModel::pad_from_descriptors(compute_descriptors(paintings[e]));
    const Pad goal = emotion_prototype(e);
    miss += std::hypot(own.pleasure - goal.pleasure, own.arousal - goal.arousal) / kEmotionCount;
    k_miss += std::abs(ColorEmotionModel::stroke_arousal(compute_descriptors(paintings[e])) - goal.arousal) / kEmotionCount;
    std::printf("%-15s %-15s %-15s   %+.2f %+.2f %+.2f   %+.2f %+.2f (%+.2f %+.2f)\n", std::string(emotion_names()[e]).c_str(),
                std::string(emotion_names()[best]).c_str(), std::string(emotion_names()[judge[e]]).c_str(), pad[e][0],
                pad[e][1], pad[e][2], own.pleasure, own.arousal, goal.pleasure, goal.arousal);
  }
  // Do the strokes follow arousal? Pearson correlation, over the eight
  // emotions with a circumplex place, of each stroke statistic with the
  // emotion's circumplex arousal.
  const auto corr = [&](auto field) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    const int n = kEmotionCount - 1;
    for (int e = 0; e < n; ++e) {
      const double x = emotion_prototype(e).arousal, y = stats[e].*field;
      sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
    }
    const double cov = sxy / n - sx * sy / (n * n);
    return cov / std::sqrt(std::max(1e-30, (sxx / n - sx * sx / (n * n)) * (syy / n - sy * sy / (n * n))));
  };
  std::printf("\ncorrelation with circumplex arousal (8 emotions): length %+.2f, bend %+.2f, spread %+.2f, horizontal %+.2f\n",
              corr(&StrokeStats::length_mm), corr(&StrokeStats::bend_mm), corr(&StrokeStats::direction_spread),
              corr(&StrokeStats::horizontal));
  std::printf("mean distance of the paintings' colour (P, A) from their targets: %.3f\n", miss);
  std::printf("mean |K - A_k| of the paintings' stroke arousal: %.3f\n", k_miss);
  std::printf("\npaintings whose E_img top emotion is their target: %d/9\n", own_top);
  std::printf("emotions whose painting E_img ranks first among the nine: %d/9\n", by_model);
  std::printf("emotions whose painting the independent colour-emotion judge chooses: %d/9 (chance 1/9 each)\n", by_judge);
  const auto ideal = judge_on_the_targets();
  int by_ideal = 0;
  std::printf("\nthe judge's choices if every painting were on its target (approximate):");
  for (int e = 0; e < kEmotionCount; ++e) {
    by_ideal += ideal[e] == e;
    std::printf(" %s->%s", std::string(emotion_names()[e]).c_str(), std::string(emotion_names()[ideal[e]]).c_str());
  }
  std::printf("\n  matched %d/9\n", by_ideal);
  return 0;
}
