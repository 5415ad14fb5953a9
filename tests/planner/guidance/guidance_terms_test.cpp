// The guidance terms: finite-difference checks of every differentiable term,
// E_img on images of known color statistics, the lexicon and emotion inputs.
#include <gtest/gtest.h>

#include "guidance_frame.hpp"  // private to the guidance (planner/guidance/src)

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/guidance_workspace.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/guidance/image_descriptors.hpp"
#include "sfrida/guidance/sketch_term.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/style_term.hpp"
#include "sfrida/guidance/text_lexicon.hpp"

namespace sfrida::planner {
namespace {

// A smooth random image with a few blobs and edges, values inside (0.05, 0.95)
// so the sRGB clamp never bites.
Image random_image(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Image img(w, h);
  const double fx = 1.0 + 3.0 * u(rng), fy = 1.0 + 3.0 * u(rng);
  for (int v = 0; v < h; ++v)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const double s = 0.5 + 0.25 * std::sin(fx * x * 0.3 + c) * std::cos(fy * v * 0.25 - c) + 0.15 * (u(rng) - 0.5);
        img.at(x, v, c) = std::clamp(s, 0.06, 0.94);
      }
  return img;
}

using LossFn = std::function<double(const Image&, double, std::span<double>)>;

// Directional derivative along random directions against central differences,
// and a handful of single pixels.
void check_gradient(const std::string& what, const LossFn& loss, const Image& x0, double tol = 1e-5) {
  std::vector<double> grad(x0.size(), 0.0);
  const double scale = 1.7;  // checks that `scale` multiplies the gradient
  loss(x0, scale, grad);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = 1e-5;
  std::vector<double> sink(x0.size());
  double largest = 0.0;  // |directional derivative|: a zero gradient would pass the comparisons vacuously
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> dir(x0.size());
    for (double& d : dir) d = n(rng) * 0.01;
    Image xp = x0, xm = x0;
    for (std::size_t i = 0; i < dir.size(); ++i) {
      xp.rgb[i] += h * dir[i];
      xm.rgb[i] -= h * dir[i];
    }
    const double fd = (loss(xp, 0.0, sink) - loss(xm, 0.0, sink)) / (2.0 * h);
    double an = 0.0;
    for (std::size_t i = 0; i < dir.size(); ++i) an += grad[i] * dir[i] / scale;
    const double denom = std::max({std::abs(fd), std::abs(an), 1e-9});
    EXPECT_LT(std::abs(fd - an), tol * denom + 1e-9) << what << ": directional fd " << fd << " analytic " << an;
    largest = std::max(largest, std::abs(fd));
  }
  EXPECT_GT(largest, 1e-6) << what << ": the loss hardly changes along any direction; the check would be vacuous";
  for (std::size_t i : {std::size_t{5}, x0.size() / 3 + 1, x0.size() / 2 + 7, x0.size() - 11}) {
    Image xp = x0, xm = x0;
    xp.rgb[i] += h;
    xm.rgb[i] -= h;
    const double fd = (loss(xp, 0.0, sink) - loss(xm, 0.0, sink)) / (2.0 * h);
    const double an = grad[i] / scale;
    EXPECT_NEAR(fd, an, 1e-6 + 1e-4 * std::abs(fd)) << what << ": pixel component " << i;
  }
}

LossFn of(const ObjectiveTerm& t) {
  return [&t](const Image& img, double s, std::span<double> g) { return t.image_loss_once(img, s, g); };
}

TEST(GuidanceGradient, EveryDescriptor) {
  const Image img = random_image(32, 26, 1);
  for (int k = 0; k < kDescriptorCount; ++k) {
    const LossFn f = [k](const Image& im, double s, std::span<double> g) {
      const LabImage lab = to_lab_image(im);
      std::array<double, kDescriptorCount> d{};
      d[k] = 1.0;
      if (s != 0.0) descriptors_backward(lab, d, s, g);
      return compute_descriptors(lab).values[k];
    };
    check_gradient(std::string(descriptor_name(static_cast<Descriptor>(k))), f, img);
  }
}

TEST(GuidanceGradient, SoundTerm) {
  const SoundTerm t({-0.8, -0.5, 0.7, 0.9, -0.6, 0.2, -0.9, 0.6, -0.4}, std::make_shared<CrossModalImageEncoder>());
  check_gradient("audio", of(t), random_image(32, 26, 2));
}

TEST(GuidanceGradient, EmotionTerm) {
  const auto model = std::make_shared<ColorEmotionModel>();
  check_gradient("emotion awe", of(EmotionTerm(parse_emotion_name("awe"), model)), random_image(32, 26, 3));
  check_gradient("emotion mix", of(EmotionTerm(parse_emotion_weights("0,0,0,0,.5,0,.5,0,0"), model)),
                 random_image(32, 26, 4));
  // The place term dominating (weight 5), and absent (weight 0).
  check_gradient("emotion place", of(EmotionTerm(parse_emotion_weights("1,0,0,0,0,0,0,2,0"), model, 5.0)),
                 random_image(32, 26, 24));
  check_gradient("emotion no place", of(EmotionTerm(parse_emotion_name("sadness"), model, 0.0)),
                 random_image(32, 26, 25));
}

// The place term is smallest at the target's place: a flat colour whose
// (P, A) is sadness's costs less than one farther from it.
TEST(ImageEmotion, PlaceTermIsSmallestNearThePlace) {
  const auto flat = [](const Rgb& c) { return Image(32, 26, c); };
  const EmotionVector sad = parse_emotion_name("sadness");
  const Pad goal = emotion_prototype(7);
  double prev = -1.0, prev_dist = -1.0;
  for (const Rgb c : {Rgb{0.35, 0.35, 0.40}, Rgb{0.6, 0.6, 0.6}, Rgb{0.95, 0.9, 0.2}}) {
    const ImageDescriptors d = compute_descriptors(flat(c));
    const Pad p = ColorEmotionModel::pad_from_descriptors(d);
    const double dist = std::hypot(p.pleasure - goal.pleasure, p.arousal - goal.arousal);
    std::array<double, kDescriptorCount> g{};
    const double loss = ColorEmotionModel::place_backward(d, sad, 1.0, g);
    std::printf("colour %.2f %.2f %.2f: (P, A) %+.2f %+.2f, distance %.3f, place loss %.3f\n", c.r, c.g, c.b,
                p.pleasure, p.arousal, dist, loss);
    EXPECT_GT(dist, prev_dist);  // the colours are listed nearest first
    EXPECT_GT(loss, prev);
    prev = loss;
    prev_dist = dist;
  }
  std::array<double, kDescriptorCount> g{};
  EXPECT_EQ(ColorEmotionModel::place_backward(compute_descriptors(flat({0.5, 0.5, 0.5})), sad, 0.0, g), 0.0);
}

TEST(GuidanceGradient, TextAndSpeechTerms) {
  const auto model = std::make_shared<ColorEmotionModel>();
  check_gradient("text", of(TextTerm(interpret_text("paint a happy blue sea under a red sky"), model)),
                 random_image(32, 26, 5));
  EmotionVector tone{};
  tone[7] = 1.0;
  check_gradient("speech", of(SpeechTerm("a green tree on a yellow field", tone, model)), random_image(32, 26, 6));
}

TEST(GuidanceGradient, SketchTerm) {
  Image sketch(32, 26);
  for (int u = 4; u < 28; ++u) sketch.at(u, 12, 0) = sketch.at(u, 12, 1) = sketch.at(u, 12, 2) = 0.1;
  check_gradient("sketch", of(SketchTerm(sketch)), random_image(32, 26, 7));
}

TEST(GuidanceGradient, StyleTerm) {
  check_gradient("style", of(StyleTerm(random_image(32, 26, 8))), random_image(32, 26, 9), 2e-5);
}

// Images 256 px and wider are read on a 2x2 area-averaged analysis frame;
// odd sizes give partial boxes at the right and bottom edges. The checks
// cover the box average's adjoint as well as the terms.
TEST(GuidanceGradient, TermsOnTheAnalysisFrame) {
  const int w = 263, h = 17;  // frame 132 x 9, last column and row partial
  const auto model = std::make_shared<ColorEmotionModel>();
  check_gradient("audio 2x", of(SoundTerm({-0.8, -0.5, 0.7, 0.9, -0.6, 0.2, -0.9, 0.6, -0.4}, std::make_shared<CrossModalImageEncoder>())),
                 random_image(w, h, 12));
  check_gradient("emotion 2x", of(EmotionTerm(parse_emotion_name("fear"), model)), random_image(w, h, 13));
  EmotionVector tone{};
  tone[3] = 1.0;
  check_gradient("speech 2x", of(SpeechTerm("a happy green tree on a yellow field", tone, model)), random_image(w, h, 14));
  Image sketch(w, h);
  for (int u = 10; u < 250; ++u) sketch.at(u, 8, 0) = sketch.at(u, 8, 1) = sketch.at(u, 8, 2) = 0.1;
  check_gradient("sketch 2x", of(SketchTerm(sketch)), random_image(w, h, 15));
  check_gradient("style 2x", of(StyleTerm(random_image(w, h, 16))), random_image(w, h, 17), 2e-5);
}

// docs/guidance.md#the-guidance-workspace: the guidance terms of an
// objective share one workspace, and what it holds never changes a result.
TEST(GuidanceWorkspace, OneForAllGuidanceTermsAndItsContentsNeverChangeAResult) {
  const int w = 263, h = 17;  // a 2 x 2 frame with partial boxes
  const auto model = std::make_shared<ColorEmotionModel>();
  EmotionVector tone{};
  tone[3] = 1.0;
  Objective o;
  o.add(std::make_shared<TargetL2Term>(random_image(w, h, 20)), 1.0);
  o.add(std::make_shared<SoundTerm>(std::vector<double>{-0.8, -0.5, 0.7, 0.9, -0.6, 0.2, -0.9, 0.6, -0.4},
                                    std::make_shared<CrossModalImageEncoder>()),
        1.0);
  o.add(std::make_shared<TargetStructureTerm>(random_image(w, h, 21)), 0.5);
  o.add(std::make_shared<EmotionTerm>(parse_emotion_name("fear"), model), 0.7);
  o.add(std::make_shared<SpeechTerm>("a happy green tree on a yellow field", tone, model), 0.9);
  o.add(std::make_shared<TextTerm>(interpret_text("a blue sky over a red field"), model), 1.1);
  o.add(std::make_shared<SketchTerm>(random_image(w, h, 22)), 2.0);
  o.add(std::make_shared<StyleTerm>(random_image(w, h, 23)), 1.3);
  ObjectiveWorkspace shared = o.make_workspace();
  ASSERT_EQ(shared.terms.size(), 8u);
  EXPECT_EQ(shared.terms[0], nullptr);  // L2 needs none
  ASSERT_NE(shared.terms[1], nullptr);
  for (const std::size_t k : {3u, 4u, 5u, 6u, 7u}) EXPECT_EQ(shared.terms[k], shared.terms[1]) << "term " << k;
  ASSERT_NE(shared.terms[2], nullptr);
  EXPECT_NE(shared.terms[2], shared.terms[1]);  // the structure term's own
  struct Result {
    double loss{};
    std::vector<double> terms, grad;
  };
  const auto evaluate = [&](const Image& img, ObjectiveWorkspace& ws) {
    Result r;
    r.grad.assign(img.size(), 0.0);
    r.loss = o.evaluate(img, {}, r.grad, {}, ws, &r.terms);
    return r;
  };
  const Image a = random_image(w, h, 30), b = random_image(w, h, 31);
  Image a_changed = a;  // one channel of one pixel: the frame's key must see it
  a_changed.at(131, 9, 1) += 0.02;
  std::vector<Result> fresh;
  for (const Image* img : {&a, &b, static_cast<const Image*>(&a_changed)}) {
    ObjectiveWorkspace own = o.make_workspace();
    fresh.push_back(evaluate(*img, own));
  }
  EXPECT_NE(fresh[0].loss, fresh[2].loss);
  // One workspace through a, b, a, a changed, a: each equals its fresh evaluation bit for bit.
  const std::pair<const Image*, std::size_t> order[] = {{&a, 0}, {&b, 1}, {&a, 0}, {&a_changed, 2}, {&a, 0}};
  for (const auto& [img, k] : order) {
    const Result r = evaluate(*img, shared);
    EXPECT_EQ(r.loss, fresh[k].loss) << "image " << k;
    EXPECT_EQ(r.terms, fresh[k].terms) << "image " << k;
    EXPECT_TRUE(r.grad == fresh[k].grad) << "image " << k;
  }
  // One image object whose pixels change in place between evaluations, as
  // the renderer's painting does in the optimizer: within an evaluation the
  // frame is not keyed by the pixels, so each evaluation must build its own.
  Image canvas = a;
  for (const auto& [content, k] : order) {
    canvas.rgb = content->rgb;  // same buffer, new pixels
    const Result r = evaluate(canvas, shared);
    EXPECT_EQ(r.loss, fresh[k].loss) << "in place, image " << k;
    EXPECT_TRUE(r.grad == fresh[k].grad) << "in place, image " << k;
  }
  // And a term called on its own after an evaluation, on changed pixels of
  // the same object, sees them (the frame is keyed by the pixels again).
  canvas.rgb = b.rgb;
  std::vector<double> g_direct(b.size(), 0.0), g_fresh(b.size(), 0.0);
  auto* shared_ws = shared.terms[1].get();
  shared_ws->set_deferred_gradients(false);
  const double direct = o.entries()[1].term->image_loss(canvas, 1.0, g_direct, shared_ws);
  EXPECT_EQ(direct, o.entries()[1].term->image_loss_once(b, 1.0, g_fresh));
  EXPECT_TRUE(g_direct == g_fresh);
  shared_ws->set_deferred_gradients(true);
  // A workspace another term made, or one of another objective, is a caller's mistake.
  std::vector<double> g(a.size());
  const auto structure_ws = TargetStructureTerm(a).make_workspace();
  EXPECT_THROW((void)o.entries()[1].term->image_loss(a, 1.0, g, structure_ws.get()), std::logic_error);
  EXPECT_THROW((void)o.entries()[1].term->image_loss(a, 1.0, g, nullptr), std::logic_error);
  ObjectiveWorkspace other = Objective().make_workspace();
  EXPECT_THROW((void)o.evaluate(a, {}, g, {}, other), std::logic_error);
}

// Objective::evaluate lets the guidance terms that share a workspace sum
// their frame gradients and spread the sum once (TermWorkspace::finish):
// the same gradient as each term's own, up to rounding.
TEST(GuidanceWorkspace, OneSpreadOfTheSummedFrameGradientsIsEachTermsOwn) {
  const int w = 200, h = 150;
  const auto model = std::make_shared<ColorEmotionModel>();
  EmotionVector tone{};
  tone[5] = 1.0;
  Objective o;
  o.add(std::make_shared<SoundTerm>(std::vector<double>{0.7, -0.5, 0.3, -0.9, 0.6, 0.2, -0.4, 0.5, -0.1},
                                    std::make_shared<CrossModalImageEncoder>()),
        1.0);
  o.add(std::make_shared<EmotionTerm>(parse_emotion_name("awe"), model), 0.7);
  o.add(std::make_shared<SpeechTerm>("a calm blue lake", tone, model), 0.9);
  o.add(std::make_shared<SketchTerm>(random_image(w, h, 42)), 2.0);
  o.add(std::make_shared<StyleTerm>(random_image(w, h, 43)), 1.3);
  const Image img = random_image(w, h, 44);
  std::vector<double> together(img.size(), 0.0);
  ObjectiveWorkspace ws = o.make_workspace();
  const double loss = o.evaluate(img, {}, together, {}, ws);
  std::vector<double> separate(img.size(), 0.0);
  double separate_loss = 0.0;
  for (const auto& e : o.entries()) separate_loss += e.weight * e.term->image_loss_once(img, e.weight, separate);
  EXPECT_DOUBLE_EQ(loss, separate_loss);
  double largest = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < img.size(); ++i) {
    largest = std::max(largest, std::abs(separate[i]));
    worst = std::max(worst, std::abs(together[i] - separate[i]));
  }
  ASSERT_GT(largest, 1e-6);  // the terms do move the painting
  EXPECT_LT(worst, 1e-12 * largest) << "largest " << largest;
  EXPECT_NE(together, separate) << "the spread was not done once for all (the sums round alike everywhere)";
}

// The analysis frame's CIELAB conversion, four pixels at a time (AVX2) and
// one at a time: the same bits, over values inside [0, 1], both break points
// (sRGB 0.04045, CIELAB's t = (6/29)^3 on dark greys), the ends and beyond.
TEST(AnalysisFrame, TheVectorAndThePlainCielabGiveTheSameBits) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> U(-0.1, 1.1), near_break(0.03, 0.05), dark(0.0, 0.02);
  const int n = 4003;  // a tail of 3 after the groups of four
  std::vector<double> R(n), G(n), B(n);
  for (int i = 0; i < n; ++i) {
    auto& dist = i % 3 == 0 ? U : (i % 3 == 1 ? near_break : dark);
    R[i] = dist(rng);
    G[i] = dist(rng);
    B[i] = i % 7 == 0 ? 0.0 : (i % 11 == 0 ? 1.0 : dist(rng));
  }
  std::vector<double> L1(n), A1(n), B1(n), L2(n), A2(n), B2(n);
  std::vector<std::array<double, 9>> J1(n), J2(n);
  detail::table_lab_row(R.data(), G.data(), B.data(), n, L1.data(), A1.data(), B1.data(), J1.data(), true);
  detail::table_lab_row(R.data(), G.data(), B.data(), n, L2.data(), A2.data(), B2.data(), J2.data(), false);
  EXPECT_TRUE(L1 == L2);
  EXPECT_TRUE(A1 == A2);
  EXPECT_TRUE(B1 == B2);
  EXPECT_TRUE(J1 == J2);
  // And against the exact conversion, within the tables' error (2.5e-6 measured).
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const Lab exact = rgb_to_lab(Rgb{std::clamp(R[i], 0.0, 1.0), std::clamp(G[i], 0.0, 1.0), std::clamp(B[i], 0.0, 1.0)});
    worst = std::max({worst, std::abs(L1[i] - exact.L), std::abs(A1[i] - exact.a), std::abs(B1[i] - exact.b)});
  }
  EXPECT_LT(worst, 1e-5);
}

Image flat(const Rgb& c) { return Image(48, 40, c); }

TEST(ImageEmotion, OrdersImagesOfKnownColorStatistics) {
  const ColorEmotionModel model;
  const auto warm = model.predict(flat({0.98, 0.62, 0.12}));   // bright, saturated, warm (orange)
  const auto dark = model.predict(flat({0.16, 0.16, 0.18}));   // dark, desaturated
  const auto blue = model.predict(flat({0.20, 0.30, 0.65}));   // mid-dark blue
  auto show = [](const char* n, const EmotionVector& e) {
    std::printf("E_img %-6s", n);
    for (int k = 0; k < kEmotionCount; ++k) std::printf(" %s %.3f", std::string(emotion_names()[k]).c_str(), e[k]);
    std::printf("\n");
  };
  show("warm", warm);
  show("dark", dark);
  show("blue", blue);
  constexpr int amusement = 0, excitement = 3, fear = 6, sadness = 7;
  EXPECT_GT(warm[amusement], dark[amusement]);
  EXPECT_GT(warm[excitement], dark[excitement]);
  EXPECT_GT(dark[sadness], warm[sadness]);
  EXPECT_GT(dark[fear], warm[fear]);
  EXPECT_NE(top_emotion(warm), top_emotion(dark));
  double sum = 0.0;
  for (double v : warm) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(ImageEmotion, PadFollowsValdezMehrabian) {
  // Brighter -> more pleasant and less dominant; more saturated -> more arousing.
  const auto bright = ColorEmotionModel::pad_from_descriptors(compute_descriptors(flat({0.8, 0.8, 0.8})));
  const auto darker = ColorEmotionModel::pad_from_descriptors(compute_descriptors(flat({0.3, 0.3, 0.3})));
  const auto vivid = ColorEmotionModel::pad_from_descriptors(compute_descriptors(flat({0.9, 0.2, 0.2})));
  EXPECT_GT(bright.pleasure, darker.pleasure);
  EXPECT_LT(bright.dominance, darker.dominance);
  EXPECT_GT(vivid.arousal, bright.arousal);
}

TEST(EmotionInput, NamesAndWeights) {
  EXPECT_EQ(parse_emotion_name("awe")[1], 1.0);
  EXPECT_EQ(parse_emotion_name("Something_Else")[8], 1.0);
  EXPECT_THROW(parse_emotion_name("joy"), InputError);
  try {
    parse_emotion_name("joy");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown emotion 'joy'"), std::string::npos) << e.what();
  }
  const auto w = parse_emotion_weights("0,0,0,0,.5,0,.5,0,0");
  EXPECT_EQ(w[4], 0.5);
  EXPECT_EQ(w[6], 0.5);
  EXPECT_THROW(parse_emotion_weights("0,0,0,0,0,0,0,0,0"), InputError);
  EXPECT_THROW(parse_emotion_weights("0,0,0,0,-1,0,1,0,0"), InputError);
  EXPECT_THROW(parse_emotion_weights("1,2,3"), InputError);
  EXPECT_THROW(parse_emotion_weights("1,2,3,4,5,6,7,8,x"), InputError);
}

TEST(EmotionInput, PaperTable1IsData) {
  EXPECT_EQ(artemis_emotion_of("IEMOCAP", "exc"), 0);
  EXPECT_EQ(artemis_emotion_of("iemocap", "fru"), 4);
  EXPECT_EQ(artemis_emotion_of("RAVDESS", "calm"), 2);
  EXPECT_EQ(artemis_emotion_of("SAVEE", "su"), 3);
  EXPECT_EQ(artemis_emotion_of("CREMA-D", "NEU"), 8);
  EXPECT_FALSE(artemis_emotion_of("SAVEE", "happy").has_value());
  for (const auto& row : speech_emotion_labels()) EXPECT_NE(row.emotion, 1) << "no dataset has awe";
}

TEST(Lexicon, PromptBecomesRegionalColorGoals) {
  const TextMeaning m = interpret_text("Paint a blue sea under a red sky!");
  ASSERT_EQ(m.colors.size(), 2u);
  EXPECT_EQ(m.colors[0].words, "blue sea");
  EXPECT_EQ(m.colors[0].region, Region::bottom);
  EXPECT_EQ(m.colors[1].words, "red sky");
  EXPECT_EQ(m.colors[1].region, Region::top);
  EXPECT_FALSE(m.has_emotion);
  const TextMeaning s = interpret_text("a sad gray city");
  EXPECT_TRUE(s.has_emotion);
  EXPECT_EQ(top_emotion(s.emotion), 7);
  const TextMeaning u = interpret_text("xylophone trees");
  EXPECT_EQ(u.unknown_words, std::vector<std::string>{"xylophone"});
  EXPECT_EQ(u.colors.size(), 1u);  // "trees" -> tree
}

TEST(Lexicon, ColorGoalLossPrefersTheRightLayout) {
  // Blue bottom and red top satisfies "a blue sea under a red sky"; swapped does not.
  Image right(40, 32), wrong(40, 32);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 40; ++u)
      for (int c = 0; c < 3; ++c) {
        const Rgb red{0.85, 0.12, 0.10}, blue{0.12, 0.30, 0.80};  // the lexicon's "red" and "blue"
        right.at(u, v, c) = v < 16 ? red[c] : blue[c];
        wrong.at(u, v, c) = v < 16 ? blue[c] : red[c];
      }
  const auto goals = interpret_text("a blue sea under a red sky").colors;
  std::vector<double> g(right.size());
  const double lr = color_goal_loss(goals, right, 0.0, g), lw = color_goal_loss(goals, wrong, 0.0, g);
  std::printf("color goal loss: right layout %.3f, swapped %.3f\n", lr, lw);
  EXPECT_LT(lr, 0.3);
  EXPECT_GT(lw, 0.7);
}

TEST(StyleStatistics, TextureDistanceSeparatesOrientations) {
  Image horiz(64, 48), diag(64, 48), horiz2(64, 48);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u)
      for (int c = 0; c < 3; ++c) {
        horiz.at(u, v, c) = (v / 4) % 2 ? 0.9 : 0.2;
        horiz2.at(u, v, c) = ((v + 3) / 4) % 2 ? 0.9 : 0.2;  // shifted by 3 px
        diag.at(u, v, c) = ((u + v) / 4) % 2 ? 0.9 : 0.2;
      }
  const auto sh = style_statistics(horiz), sh2 = style_statistics(horiz2), sd = style_statistics(diag);
  std::printf("texture distance: shifted stripes %.3f, rotated stripes %.3f\n", texture_distance(sh2, sh),
              texture_distance(sd, sh));
  EXPECT_LT(texture_distance(sh2, sh), 0.2 * texture_distance(sd, sh));
}

}  // namespace
}  // namespace sfrida::planner
