// The TorchScript plug-ins on tiny models that make_models.py scripted at
// build time (seeded weights, nothing downloaded): loading, every bad-model
// case, the gradient through the whole chain (stroke parameters -> renderer
// -> model -> cosine loss) against finite differences, planning toward a
// plug-in's target embedding, determinism, the log-mel front end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "sfrida/core/error.hpp"
#include "sfrida/guidance/embedding.hpp"
#include "sfrida/guidance/embedding_file.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/torch_guidance/image_augmentation.hpp"
#include "sfrida/torch_guidance/log_mel.hpp"
#include "sfrida/torch_guidance/torch_models.hpp"

namespace sfrida::planner {
namespace {

std::filesystem::path model(const std::string& stem) {
  return std::filesystem::path(SFRIDA_TORCH_MODELS) / (stem + ".pt");
}

Image smooth_image(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double fx = 0.1 + 0.3 * u(rng), fy = 0.1 + 0.3 * u(rng);
  Image img(w, h);
  for (int v = 0; v < h; ++v)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, v, c) = 0.5 + 0.3 * std::sin(fx * x + c) * std::cos(fy * v - c);
  return img;
}

// Expects an InputError whose message contains every one of `parts`.
template <class F>
void expect_input_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
    std::printf("  %s\n", e.what());
  }
}

TEST(TorchPlugins, LoadsEachRoleWithItsSidecar) {
  const TorchImageEncoder enc(model("image_encoder"));
  EXPECT_EQ(enc.sidecar().name, "tiny-conv");
  EXPECT_EQ(enc.axes().size(), 8u);
  const auto e = enc.encode(smooth_image(96, 77, 1));
  ASSERT_EQ(e.size(), 8u);
  const auto e2 = enc.encode(smooth_image(96, 77, 2));
  EXPECT_NE(e, e2);  // the model sees the image
  const TorchEmotionModel emo(model("emotion"));
  const EmotionVector p = emo.predict(smooth_image(64, 64, 3));
  double sum = 0.0;
  for (double x : p) {
    EXPECT_GT(x, 0.0);
    sum += x;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);  // softmax of the logits
  const TorchAudioEncoder audio(model("audio_encoder"));
  AudioClip clip;
  for (int i = 0; i < 16000; ++i) clip.samples.push_back(0.3F * static_cast<float>(std::sin(2.0 * std::numbers::pi * 440.0 * i / 16000.0)));
  EXPECT_EQ(audio.encode(clip).size(), 8u);
}

TEST(TorchPlugins, BadModelsAreInputErrorsNamingFileAndFault) {
  expect_input_error([] { TorchImageEncoder e(model("does_not_exist")); }, {"does_not_exist.pt", "not found"});
  expect_input_error([] { TorchImageEncoder e(model("corrupt")); }, {"corrupt.pt", "not a loadable TorchScript model"});
  expect_input_error([] { TorchImageEncoder e(model("no_sidecar")); }, {"no_sidecar.json", "missing"});
  expect_input_error([] { TorchImageEncoder e(model("missing_field")); },
                     {"missing_field.json", "output_dim", "missing required field"});
  expect_input_error([] { TorchImageEncoder e(model("wrong_output")); },
                     {"wrong_output.pt", "output", "[1, 7]", "output_dim says [1, 8]"});
  expect_input_error([] { TorchImageEncoder e(model("wrong_input")); },
                     {"wrong_input.pt", "input", "does not take a [1, 3, 32, 32] tensor"});
  expect_input_error([] { TorchImageEncoder e(model("nan_output")); }, {"nan_output.pt", "output", "not finite"});
  expect_input_error([] { TorchEmotionModel e(model("emotion_not_9")); }, {"emotion_not_9.json", "output_dim", "9"});
  expect_input_error([] { TorchEmotionModel e(model("image_encoder")); }, {"image_encoder.json", "kind", "emotion"});
  expect_input_error([] { TorchAudioEncoder e(model("image_encoder")); }, {"image_encoder.json", "kind"});
}

TEST(TorchPlugins, EmbeddingFilesAreChecked) {
  const auto t = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "text_embedding.json");
  EXPECT_EQ(t.vector.size(), 8u);
  const auto dir = std::filesystem::temp_directory_path() / ("sfrida_emb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_embedding_file(dir / "zero.json", {"zeros", {0.0, 0.0}});
  expect_input_error([&] { read_embedding_file(dir / "zero.json"); }, {"zero.json", "vector", "all zeros"});
  write_embedding_file(dir / "rt.json", t);
  EXPECT_EQ(read_embedding_file(dir / "rt.json").vector, t.vector);
  std::filesystem::remove_all(dir);
}

// d(loss)/d(image) of a plug-in term against central differences, in
// float64 so the differences are not lost in float32 rounding.
void check_image_gradient(const ObjectiveTerm& t) {
  const Image x0 = smooth_image(70, 45, 4);  // not the model's 32 x 32: the resize is in the chain
  std::vector<double> grad(x0.size(), 0.0), sink(x0.size());
  const double scale = 1.7;
  t.image_loss_once(x0, scale, grad);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> dir(x0.size());
    for (double& d : dir) d = n(rng);
    const double h = 1e-6;
    Image xp = x0, xm = x0;
    for (std::size_t i = 0; i < dir.size(); ++i) {
      xp.rgb[i] += h * dir[i];
      xm.rgb[i] -= h * dir[i];
    }
    const double fd = (t.image_loss_once(xp, 0.0, sink) - t.image_loss_once(xm, 0.0, sink)) / (2.0 * h);
    double an = 0.0;
    for (std::size_t i = 0; i < dir.size(); ++i) an += grad[i] * dir[i] / scale;
    std::printf("%s: directional derivative analytic %.9e, central difference %.9e\n", t.name().c_str(), an, fd);
    EXPECT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(fd))) << t.name();
    EXPECT_GT(std::abs(an), 1e-6) << "a gradient this small checks nothing";
  }
}

TEST(TorchPlugins, ImageGradientMatchesFiniteDifferences) {
  const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder_f64"));
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "text_embedding.json").vector;
  check_image_gradient(EmbeddingTerm("text_embedding", target, enc));
  const auto emo = std::make_shared<TorchEmotionModel>(model("emotion_f64"));
  EmotionVector sad{};
  sad[7] = 1.0;
  check_image_gradient(EmotionTerm(sad, emo));
}

// The views of a gradient check must not change with the painting (a
// central difference across two draws measures the draw, not the slope).
ImageAugmentation fixed_views(int views) {
  return {.views = views, .seed = 11, .draw = AugmentationDraw::fixed};
}

TEST(TorchAugmentation, ImageGradientThroughTheViewsMatchesFiniteDifferences) {
  const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder_f64"), fixed_views(4));
  EXPECT_EQ(enc->loss_views(), 4);
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "text_embedding.json").vector;
  check_image_gradient(EmbeddingTerm("text_embedding", target, enc));
}

// Stroke parameters -> render -> model -> loss: the renderer's backward pass
// fed by the plug-in's gradient image, against differences of the whole chain.
void check_stroke_gradient(const ImageAugmentation& augmentation) {
  const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder_f64"), augmentation);
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "audio_embedding.json").vector;
  const SoundTerm term(target, enc);
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 64);
  const Image background(raster.width_px, raster.height_px);
  std::vector<Stroke> strokes(3);
  for (int i = 0; i < 3; ++i) {
    strokes[static_cast<std::size_t>(i)].x = 0.06 + 0.05 * i;
    strokes[static_cast<std::size_t>(i)].y = 0.08 + 0.02 * i;
    strokes[static_cast<std::size_t>(i)].angle = 0.4 * i - 0.3;
    strokes[static_cast<std::size_t>(i)].length = 0.05;
    strokes[static_cast<std::size_t>(i)].z = 0.7;
    strokes[static_cast<std::size_t>(i)].color = {0.1 + 0.3 * i, 0.6, 0.8 - 0.25 * i};
  }
  StrokeRenderer renderer(raster, BrushModel{}, RenderOptions{1});
  const auto loss_of = [&](const std::vector<Stroke>& s) {
    std::vector<double> sink(background.size());
    return term.image_loss_once(renderer.render(s, background), 0.0, sink);
  };
  const Image& painted = renderer.forward(strokes, background);
  std::vector<double> dimage(painted.size(), 0.0);
  term.image_loss_once(painted, 1.0, dimage);
  const auto g = renderer.backward(dimage);
  struct Param {
    const char* name;
    double Stroke::*field;
    double StrokeGradient::*grad;
    double step;
  };
  const Param params[] = {{"x", &Stroke::x, &StrokeGradient::x, 1e-7},
                          {"angle", &Stroke::angle, &StrokeGradient::angle, 1e-6},
                          {"z", &Stroke::z, &StrokeGradient::z, 1e-5}};
  for (std::size_t k = 0; k < strokes.size(); ++k)
    for (const Param& p : params) {
      auto sp = strokes, sm = strokes;
      sp[k].*p.field += p.step;
      sm[k].*p.field -= p.step;
      const double fd = (loss_of(sp) - loss_of(sm)) / (2.0 * p.step);
      const double an = g[k].*p.grad;
      std::printf("stroke %zu d/d%-5s analytic %+.6e central difference %+.6e\n", k, p.name, an, fd);
      EXPECT_NEAR(an, fd, 2e-3 * std::abs(fd) + 1e-6) << "stroke " << k << " " << p.name;
    }
  // The color gradient is linear in the renderer: tight.
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    auto sp = strokes, sm = strokes;
    sp[k].color.g += 1e-6;
    sm[k].color.g -= 1e-6;
    const double fd = (loss_of(sp) - loss_of(sm)) / 2e-6;
    EXPECT_NEAR(g[k].color.g, fd, 1e-4 * std::abs(fd) + 1e-8) << "stroke " << k << " green";
    EXPECT_GT(std::abs(fd), 1e-5);
  }
}

TEST(TorchPlugins, StrokeGradientThroughRendererAndModel) { check_stroke_gradient({}); }

TEST(TorchAugmentation, StrokeGradientThroughRendererViewsAndModel) { check_stroke_gradient(fixed_views(3)); }

PlanOptions tiny_plan(std::uint64_t seed) {
  PlanOptions o;
  o.strokes = 40;
  o.iterations = 30;
  o.width_px = 64;
  o.seed = seed;
  o.lr_scale = 1.0;
  o.threads = 2;
  return o;
}

TEST(TorchPlugins, PlanningMovesThePaintingTowardTheTargetEmbedding) {
  const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder"));
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "text_embedding.json").vector;
  Objective objective;
  objective.add(std::make_shared<EmbeddingTerm>("text_embedding", target, enc), 1.0, "text_embedding.json");
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 64);
  const PlanResult r = optimize_plan(objective, tiny_plan(5), BrushModel{}, Image(raster.width_px, raster.height_px));
  const double c0 = cosine_similarity(enc->encode(r.initial), target);
  const double c1 = cosine_similarity(enc->encode(r.planned), target);
  std::printf("cos(E(painting), target): initial grid %+.4f -> planned %+.4f\n", c0, c1);
  EXPECT_GT(c1, c0 + 0.05);
}

PlanResult plan_sound_and_emotion(const ImageAugmentation& augmentation) {
  const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder"), augmentation);
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "audio_embedding.json").vector;
  Objective objective;
  objective.add(std::make_shared<SoundTerm>(target, enc), 1.0, "audio_embedding.json");
  objective.add(std::make_shared<EmotionTerm>(parse_emotion_name("awe"), std::make_shared<TorchEmotionModel>(model("emotion"))), 0.5,
                "awe");
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 64);
  return optimize_plan(objective, tiny_plan(9), BrushModel{}, Image(raster.width_px, raster.height_px));
}

void expect_identical(const PlanResult& a, const PlanResult& b) {
  EXPECT_TRUE(a.plan.strokes == b.plan.strokes);
  EXPECT_TRUE(a.planned == b.planned);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) EXPECT_EQ(a.curve[i].total, b.curve[i].total);
}

TEST(TorchPlugins, PlanningIsByteIdenticalRunToRun) {
  expect_identical(plan_sound_and_emotion({}), plan_sound_and_emotion({}));
}

TEST(TorchAugmentation, PlanningWithViewsIsByteIdenticalRunToRun) {
  const ImageAugmentation views{.views = 3, .seed = 9};
  const PlanResult a = plan_sound_and_emotion(views);
  expect_identical(a, plan_sound_and_emotion(views));
  // ... and the views do something, drawn from the seed.
  EXPECT_FALSE(a.plan.strokes == plan_sound_and_emotion({}).plan.strokes);
  EXPECT_FALSE(a.plan.strokes == plan_sound_and_emotion({.views = 3, .seed = 10}).plan.strokes);
}

TEST(TorchAugmentation, ViewsComeFromTheSeedAndThePainting) {
  const Image a = smooth_image(64, 52, 1), b = smooth_image(64, 52, 2);
  const ImageAugmentation per{.views = 3, .seed = 7};
  EXPECT_EQ(augmentation_key(a, per), augmentation_key(a, per));
  EXPECT_NE(augmentation_key(a, per), augmentation_key(b, per));  // a new painting, new views
  EXPECT_NE(augmentation_key(a, per), augmentation_key(a, {.views = 3, .seed = 8}));
  const ImageAugmentation fixed{.views = 3, .seed = 7, .draw = AugmentationDraw::fixed};
  EXPECT_EQ(augmentation_key(a, fixed), augmentation_key(b, fixed));
  const auto v1 = draw_views(5, 42, 32, 32), v2 = draw_views(5, 42, 32, 32), v3 = draw_views(5, 43, 32, 32);
  ASSERT_EQ(v1.size(), 5u);
  for (std::size_t k = 0; k < v1.size(); ++k) {
    EXPECT_EQ(v1[k].to_source, v2[k].to_source);
    EXPECT_NE(v1[k].to_source, v3[k].to_source);
  }
  EXPECT_NE(v1[0].to_source, v1[1].to_source);  // each view its own draw
}

// Maps view position (u, v) to the source through the view's homography.
std::array<double, 2> to_source(const AugmentedView& view, double u, double v) {
  const auto& h = view.to_source;
  const double w = h[6] * u + h[7] * v + h[8];
  return {(h[0] * u + h[1] * v + h[2]) / w, (h[3] * u + h[4] * v + h[5]) / w};
}

// FRIDA's ranges, and the composition: the point of the view that the crop
// takes to a warped corner shows the source's corner.
TEST(TorchAugmentation, ViewsAreAPerspectiveWarpThenACrop) {
  const auto views = draw_views(200, 3, 32, 32);
  const std::array<std::array<double, 2>, 4> corners{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  double largest_shift = 0.0, smallest_area = 1.0, largest_area = 0.0;
  for (const AugmentedView& view : views) {
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t k = 0; k < 2; ++k) {
        const double shift = std::abs(view.corners[i][k] - corners[i][k]);
        EXPECT_LE(shift, 0.25);
        largest_shift = std::max(largest_shift, shift);
      }
      const double u = (view.corners[i][0] - view.crop_x) / view.crop_w, v = (view.corners[i][1] - view.crop_y) / view.crop_h;
      const auto q = to_source(view, u, v);
      EXPECT_NEAR(q[0], corners[i][0], 1e-12);
      EXPECT_NEAR(q[1], corners[i][1], 1e-12);
    }
    const double area = view.crop_w * view.crop_h, ratio = view.crop_w / view.crop_h;
    EXPECT_GE(area, 0.7);
    EXPECT_LE(area, 0.9);
    EXPECT_GE(ratio, 0.75 - 1e-12);
    EXPECT_LE(ratio, 4.0 / 3.0 + 1e-12);
    EXPECT_GE(view.crop_x, 0.0);
    EXPECT_LE(view.crop_x + view.crop_w, 1.0 + 1e-12);
    EXPECT_GE(view.crop_y, 0.0);
    EXPECT_LE(view.crop_y + view.crop_h, 1.0 + 1e-12);
    smallest_area = std::min(smallest_area, area);
    largest_area = std::max(largest_area, area);
    // The grid grid_sample reads: pixel centres through the same map, in [-1, 1] units.
    const auto grid = sampling_grid(view, 32, 32);
    const auto q = to_source(view, 5.5 / 32, 20.5 / 32);
    EXPECT_NEAR(grid[2 * (20 * 32 + 5)], 2 * q[0] - 1, 1e-12);
    EXPECT_NEAR(grid[2 * (20 * 32 + 5) + 1], 2 * q[1] - 1, 1e-12);
  }
  // The draws cover their ranges (200 draws: not stuck at one value).
  EXPECT_GT(largest_shift, 0.24);
  EXPECT_LT(smallest_area, 0.72);
  EXPECT_GT(largest_area, 0.88);
}

// The warp is white outside the painting (FRIDA's fill=1): every view of a
// white image is white, so the mean over the views is the plain embedding;
// a painting with content gets other views.
TEST(TorchAugmentation, ViewsAreFilledWhiteAndSeeTheWarpedPainting) {
  const auto target = read_embedding_file(std::filesystem::path(SFRIDA_TORCH_MODELS) / "text_embedding.json").vector;
  const TorchImageEncoder plain(model("image_encoder_f64")), warped(model("image_encoder_f64"), fixed_views(4));
  GuidanceWorkspace ws;
  const auto views_of = [&](const Image& img) {
    std::vector<double> grad(img.size(), 0.0);
    double loss = 0.0;
    return warped.encode_backward(img, cosine_loss_grad(target, loss), 1.0, grad, ws);
  };
  const Image white(48, 40, Rgb{1.0, 1.0, 1.0});
  const auto e_white = plain.encode(white), v_white = views_of(white);
  for (std::size_t j = 0; j < e_white.size(); ++j) EXPECT_NEAR(v_white[j], e_white[j], 1e-10);
  const Image painting = smooth_image(48, 40, 6);
  const auto e = plain.encode(painting), v = views_of(painting);
  double diff = 0.0;
  for (std::size_t j = 0; j < e.size(); ++j) diff = std::max(diff, std::abs(v[j] - e[j]));
  std::printf("largest |mean view embedding - plain embedding|: %.4f\n", diff);
  EXPECT_GT(diff, 1e-3);
  EXPECT_EQ(warped.encode(painting), e);  // encode() sees the painting as it is
}

TEST(TorchAugmentation, BadViewsAreRefused) {
  // A model that takes a batch of one only: fine plain, an InputError with views.
  EXPECT_NO_THROW(TorchImageEncoder(model("batch_of_one")));
  expect_input_error([] { TorchImageEncoder e(model("batch_of_one"), {.views = 4}); },
                     {"batch_of_one.pt", "output", "for a batch of 4 --augs views", "free batch dimension"});
  // The CLI checks --augs against AugmentationLimits; a caller that does not broke a precondition.
  EXPECT_THROW(TorchImageEncoder(model("image_encoder"), {.views = -1}), std::logic_error);
  EXPECT_THROW(TorchImageEncoder(model("image_encoder"), {.views = 65}), std::logic_error);
  EXPECT_THROW(draw_views(-1, 0, 32, 32), std::logic_error);
}

// Style through the encoder (docs/plugins.md#style-through-the-image-encoder):
// 1 - cos(E(painting), E(style image)) moves the painting's embedding toward the style's.
TEST(TorchPlugins, StyleThroughTheEncoderMovesTheEmbeddingTowardTheStyleImage) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 64);
  const Image style = read_image(std::filesystem::path(SFRIDA_SOURCE_DIR) / "assets" / "targets" / "sunset.png",
                                 raster.width_px, raster.height_px);
  // Measured gains of the cosine: +0.150 plain, +0.052 with three views (the
  // cosine is read on the plain painting, the loss on the views); asserted at about half.
  const std::pair<ImageAugmentation, double> cases[] = {{ImageAugmentation{}, 0.07},
                                                        {ImageAugmentation{.views = 3, .seed = 5}, 0.025}};
  for (const auto& [augmentation, gain] : cases) {
    const auto enc = std::make_shared<TorchImageEncoder>(model("image_encoder"), augmentation);
    const std::vector<double> target = enc->encode(style);
    Objective objective;
    objective.add(std::make_shared<EmbeddingTerm>("style_embedding", target, enc), 1.0, "sunset.png");
    const PlanResult r = optimize_plan(objective, tiny_plan(5), BrushModel{}, Image(raster.width_px, raster.height_px));
    const double c0 = cosine_similarity(enc->encode(r.initial), target);
    const double c1 = cosine_similarity(enc->encode(r.planned), target);
    std::printf("--augs %d: cos(E(painting), E(style)): initial grid %+.4f -> planned %+.4f\n", augmentation.views, c0, c1);
    EXPECT_GT(c1, c0 + gain) << "--augs " << augmentation.views;
  }
}

TEST(TorchPlugins, LogMelOfAToneHasItsEnergyInTheRightBand) {
  const MelSpec spec{16000, 512, 160, 32, 50};
  AudioClip clip;
  const double f = 1000.0;
  for (int i = 0; i < 16000; ++i) clip.samples.push_back(0.5F * static_cast<float>(std::sin(2.0 * std::numbers::pi * f * i / 16000.0)));
  const auto mel = log_mel_spectrogram(clip, spec);
  ASSERT_EQ(mel.size(), 32u * 50u);
  // The band whose centre is nearest 1 kHz on the HTK scale.
  const double top = 2595.0 * std::log10(1.0 + 8000.0 / 700.0);
  int expected = 0;
  double best = 1e9;
  for (int m = 0; m < 32; ++m) {
    const double centre = 700.0 * (std::pow(10.0, top * (m + 1) / 33.0 / 2595.0) - 1.0);
    if (std::abs(centre - f) < best) best = std::abs(centre - f), expected = m;
  }
  const int t = 20;
  int loudest = 0;
  for (int m = 1; m < 32; ++m)
    if (mel[static_cast<std::size_t>(m) * 50 + t] > mel[static_cast<std::size_t>(loudest) * 50 + t]) loudest = m;
  EXPECT_EQ(loudest, expected);
  EXPECT_GT(mel[static_cast<std::size_t>(loudest) * 50 + t], mel[31 * 50 + t] + 5.0);  // e^5 more energy than the top band
}

}  // namespace
}  // namespace sfrida::planner
