// Guidance through the real optimizer (small plans: 120 strokes x 80
// iterations at 128 px, full learning rates): contrasting sounds, the encoding moving toward the
// sound, the paper's six-sound survey by machine, sketch and style guidance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/guidance/image_descriptors.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/guidance/sketch_term.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/style_term.hpp"

namespace sfrida::planner {
namespace {

constexpr int kWidth = 128;

PlanOptions small_plan(std::uint64_t seed = 3) {
  PlanOptions o;
  o.strokes = 120;
  o.iterations = 80;
  o.width_px = kWidth;
  o.seed = seed;
  // FRIDA's 0.2 scale is for 400+ iterations; a short plan takes full steps.
  o.lr_scale = 1.0;
  return o;
}

CanvasRaster raster() { return CanvasRaster::with_width(CanvasSize{}, kWidth); }
Image white() { return Image(raster().width_px, raster().height_px); }

std::vector<double> sound(const std::string& name) {
  return CrossModalAudioEncoder().encode(
      read_audio(std::filesystem::path(SFRIDA_SOURCE_DIR) / "assets" / "sounds" / (name + ".wav")));
}

struct SoundPlan {
  std::vector<double> f_a, start, end;
  Image planned;
};

SoundPlan plan_sound(const std::string& name) {
  SoundPlan p;
  p.f_a = sound(name);
  const auto encoder = std::make_shared<CrossModalImageEncoder>();
  Objective objective;
  objective.add(std::make_shared<SoundTerm>(p.f_a, encoder), 1.0, name);
  const PlanResult r = optimize_plan(objective, small_plan(), BrushModel{}, white());
  p.start = encoder->encode(r.initial);
  p.end = encoder->encode(r.planned);
  p.planned = r.planned;
  return p;
}

void print(const std::string& what, const std::vector<double>& v) {
  std::printf("%-22s", what.c_str());
  for (std::size_t i = 0; i < v.size(); ++i) std::printf(" %s %+.2f", std::string(shared_axis_names()[i]).c_str(), v[i]);
  std::printf("\n");
}

void expect_moves_toward(const std::string& name, const SoundPlan& p) {
  const double c0 = cosine_similarity(p.start, p.f_a), c1 = cosine_similarity(p.end, p.f_a);
  std::printf("%-12s cos(Image(p), Audio(a)): start %+.3f -> end %+.3f\n", name.c_str(), c0, c1);
  EXPECT_GT(c1, c0 + 0.1) << name;
}

TEST(GuidancePlanning, ContrastingSoundsGiveContrastingPaintings) {
  const SoundPlan thunder = plan_sound("thunder"), bird = plan_sound("birdsong");
  const SoundPlan drone = plan_sound("drone"), bell = plan_sound("bell");
  print("thunder painting", thunder.end);
  print("birdsong painting", bird.end);
  print("drone painting", drone.end);
  print("bell painting", bell.end);
  // In descriptor units: thunder darker (L*), less saturated (C*), with
  // larger shapes (block contrast) than birdsong; the drone darker and with
  // larger shapes than the bell, and with more coherent (longer, smoother)
  // strokes than birdsong.
  const auto d = [](const SoundPlan& p) { return compute_descriptors(p.planned); };
  const auto dt = d(thunder), db = d(bird), dd = d(drone), dl = d(bell);
  for (const auto& [n, x] : {std::pair{"thunder", &dt}, {"birdsong", &db}, {"drone", &dd}, {"bell", &dl}})
    std::printf("%-9s painting: mean L* %.1f, mean C* %.1f, block contrast %.1f, b* %.1f, coherence %.3f, "
                "horizontality %+.3f\n",
                n, (*x)[Descriptor::mean_lightness], (*x)[Descriptor::mean_chroma], (*x)[Descriptor::coarse_contrast],
                (*x)[Descriptor::mean_b], (*x)[Descriptor::coherence], (*x)[Descriptor::horizontality]);
  EXPECT_LT(dt[Descriptor::mean_lightness], db[Descriptor::mean_lightness] - 3.0);
  // The saturation targets differ by 0.70 (thunder -0.15, birdsong +0.55;
  // 1.31 before issue #18's encoder): measured 4.3 C*.
  EXPECT_LT(dt[Descriptor::mean_chroma], db[Descriptor::mean_chroma] - 2.0);
  EXPECT_GT(dt[Descriptor::coarse_contrast], db[Descriptor::coarse_contrast] + 3.0);
  EXPECT_LT(dt[Descriptor::mean_b], db[Descriptor::mean_b]);
  EXPECT_LT(dd[Descriptor::mean_lightness], dl[Descriptor::mean_lightness] - 3.0);
  EXPECT_GT(dd[Descriptor::coarse_contrast], dl[Descriptor::coarse_contrast] + 3.0);
  EXPECT_LT(dd[Descriptor::mean_b], dl[Descriptor::mean_b]);
  // Sustained tonal sound -> long smooth strokes; chirps -> short broken ones.
  EXPECT_GT(dd[Descriptor::coherence], db[Descriptor::coherence] + 0.1);  // measured 0.770 vs 0.553
  for (const auto& [n, p] : {std::pair{"thunder", &thunder}, {"birdsong", &bird}, {"drone", &drone}, {"bell", &bell}})
    expect_moves_toward(n, *p);
}

TEST(GuidancePlanning, SixSoundSurveyByMachine) {
  const std::vector<std::string> names = {"drill", "explosion", "fire", "raining", "thunder", "thunderstorm"};
  std::vector<std::vector<double>> audio, painting;
  for (const auto& n : names) {
    const SoundPlan p = plan_sound("survey_" + n);
    audio.push_back(p.f_a);
    painting.push_back(p.end);
  }
  std::printf("similarity cos(Image(painting_i), Audio(sound_j)); rows paintings, columns sounds\n%-13s", "");
  for (const auto& n : names) std::printf(" %12s", n.c_str());
  std::printf("\n");
  int correct = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::printf("%-13s", names[i].c_str());
    std::size_t best = 0;
    for (std::size_t j = 0; j < names.size(); ++j) {
      const double c = cosine_similarity(painting[i], audio[j]);
      std::printf(" %12.3f", c);
      if (c > cosine_similarity(painting[i], audio[best])) best = j;
    }
    correct += best == i;
    std::printf("   -> %s\n", names[best].c_str());
  }
  std::printf("own sound ranked first for %d of 6 paintings (paper's raters 43.3%%, chance 16.7%%)\n", correct);
  EXPECT_GE(correct, 5);
}

Image sketch_image() {
  // A line drawing: a rectangle outline and a diagonal, 2 px black lines.
  Image s = white();
  const int w = s.width, h = s.height;
  auto dot = [&](int u, int v) {
    for (int du = 0; du < 2; ++du)
      for (int dv = 0; dv < 2; ++dv)
        if (u + du < w && v + dv < h)
          for (int c = 0; c < 3; ++c) s.at(u + du, v + dv, c) = 0.05;
  };
  for (int u = w / 5; u <= 4 * w / 5; ++u) {
    dot(u, h / 5);
    dot(u, 4 * h / 5);
  }
  for (int v = h / 5; v <= 4 * h / 5; ++v) {
    dot(w / 5, v);
    dot(4 * w / 5, v);
  }
  for (int u = w / 5; u <= 4 * w / 5; ++u) dot(u, h / 5 + (u - w / 5) * (3 * h / 5) / (3 * w / 5));
  return s;
}

TEST(GuidancePlanning, SketchGuidedEdgesFallOnTheLines) {
  const Image sketch = sketch_image();
  Objective guided;
  guided.add(std::make_shared<SketchTerm>(sketch), 20.0, "sketch");
  const PlanResult g = optimize_plan(guided, small_plan(), BrushModel{}, white());
  Objective unguided;  // same optimizer and strokes, an emotion instead of the sketch
  unguided.add(std::make_shared<EmotionTerm>(parse_emotion_name("contentment"), std::make_shared<ColorEmotionModel>()),
               1.0, "contentment");
  const PlanResult u = optimize_plan(unguided, small_plan(), BrushModel{}, white());
  const double f_guided = edge_f1(g.planned, sketch), f_unguided = edge_f1(u.planned, sketch);
  const double f_initial = edge_f1(g.initial, sketch);
  std::printf("edge F1 with the sketch (2 px tolerance): sketch-guided %.3f, unguided %.3f, initial strokes %.3f\n",
              f_guided, f_unguided, f_initial);
  EXPECT_GT(f_guided, 1.5 * f_unguided);
  EXPECT_GT(f_guided, 1.5 * f_initial);
}

Image style_image() {
  // Diagonal blue and orange stripes, 4 px period.
  Image s = white();
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const bool a = ((u + v) / 4) % 2 == 0;
      const Rgb c = a ? Rgb{0.15, 0.25, 0.70} : Rgb{0.95, 0.55, 0.15};
      for (int k = 0; k < 3; ++k) s.at(u, v, k) = c[k];
    }
  return s;
}

TEST(GuidancePlanning, StyleGuidedTextureMovesTowardTheStyle) {
  const Image style = style_image();
  Objective objective;
  const auto term = std::make_shared<StyleTerm>(style);
  objective.add(term, 1.0, "style");
  const PlanResult r = optimize_plan(objective, small_plan(), BrushModel{}, white());
  const auto s0 = style_statistics(r.initial), s1 = style_statistics(r.planned);
  const double t0 = texture_distance(s0, term->target()), t1 = texture_distance(s1, term->target());
  const double c0 = color_distance(s0, term->target()), c1 = color_distance(s1, term->target());
  std::printf("style distances: texture %.3f -> %.3f, color %.4f -> %.4f\n", t0, t1, c0, c1);
  EXPECT_LT(t1, 0.8 * t0);
  EXPECT_LT(c1, c0);
}

}  // namespace
}  // namespace sfrida::planner
