// The guidance options of `sfrida plan` and `sfrida paint`: each input given
// becomes a weighted term of the objective, w_a L_{NS|S} + sum w_i l_i.
#include "plan/guidance_options.hpp"

#include <cmath>
#include <iostream>

#include "sfrida/guidance/audio_clip.hpp"
#include "plan/plugin_models.hpp"
#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/embedding_file.hpp"
#include "sfrida/capture/registration.hpp"
#include "sfrida/capture/white_balance.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/guidance/sketch_term.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/speech_prosody.hpp"
#include "sfrida/guidance/style_term.hpp"
#include "sfrida/guidance/transcriber.hpp"

namespace sfrida::app {

struct GuidanceCli {
  std::string audio, speech, emotion, emotion_weights, text, sketch, style, init, transcriber;
  std::string asr{"grammar"};
  PluginOptions plugins;
  double w_audio{1.0}, w_speech{1.0}, w_emotion{1.0}, w_text{1.0}, w_sketch{20.0}, w_style{1.0};
};

std::shared_ptr<GuidanceCli> add_guidance_options(CLI::App* cmd) {
  auto cli = std::make_shared<GuidanceCli>();
  const std::string g = "Guidance";
  cmd->add_option("--audio", cli->audio, "natural sound (WAV/FLAC/OGG): L_NS = 1 - cos(Image(p), Audio(a))")->group(g);
  cmd->add_option("--speech", cli->speech, "speech (WAV/FLAC/OGG): L_S = text loss of the transcript + tone emotion loss")
      ->group(g);
  cmd->add_option("--emotion", cli->emotion,
                  "an ArtEmis emotion: amusement, awe, contentment, excitement, anger, disgust, fear, sadness, "
                  "something_else")
      ->group(g);
  cmd->add_option("--emotion-weights", cli->emotion_weights, "nine weights w1,...,w9 >= 0 in the order of --emotion")
      ->group(g);
  cmd->add_option("--text", cli->text, "a prompt read with the built-in lexicon (colors, objects, moods)")->group(g);
  cmd->add_option("--sketch", cli->sketch, "line drawing whose soft edge map the painting should match")->group(g);
  cmd->add_option("--style", cli->style, "style image: filter-bank Gram matrices and color statistics")->group(g);
  cmd->add_option("--init", cli->init, "start from this image instead of a white canvas; a photo of a canvas with the printed markers "
                  "(sfrida markers) is registered onto the canvas, a plain image resized")
      ->group(g);
  cmd->add_option("--transcriber", cli->transcriber,
                  "external speech-to-text command, run as CMD FILE, that prints the transcript (default: PocketSphinx)")
      ->group(g);
  cmd->add_option("--asr", cli->asr, "PocketSphinx search: grammar (the lexicon's words) or open (en-us LM)")
      ->check(CLI::IsMember({"grammar", "open"}))
      ->capture_default_str()
      ->group(g);
  add_plugin_options(cmd, cli->plugins);
  cmd->add_option("--w-audio", cli->w_audio, "weight of --audio, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  cmd->add_option("--w-speech", cli->w_speech, "weight of --speech, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  cmd->add_option("--w-emotion", cli->w_emotion, "weight of --emotion / --emotion-weights, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  cmd->add_option("--w-text", cli->w_text, "weight of --text, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  cmd->add_option("--w-sketch", cli->w_sketch, "weight of --sketch, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  cmd->add_option("--w-style", cli->w_style, "weight of --style, " + planner::ObjectiveLimits::weight.help())->capture_default_str()->group(g);
  return cli;
}

bool has_guidance(const GuidanceCli& cli) {
  return !cli.audio.empty() || !cli.speech.empty() || !cli.emotion.empty() || !cli.emotion_weights.empty() ||
         !cli.text.empty() || !cli.sketch.empty() || !cli.style.empty() || !cli.plugins.audio_embedding.empty() ||
         !cli.plugins.text_embedding.empty();
}


GuidanceRecord add_guidance_terms(const GuidanceCli& cli, const CanvasRaster& raster, std::uint64_t seed,
                                  planner::Objective& objective, const std::string& who) {
  // Check every option before reading any file.
  const std::pair<double, const char*> weights[] = {{cli.w_audio, "--w-audio"}, {cli.w_speech, "--w-speech"},
                                                    {cli.w_emotion, "--w-emotion"}, {cli.w_text, "--w-text"},
                                                    {cli.w_sketch, "--w-sketch"}, {cli.w_style, "--w-style"}};
  for (const auto& [w, name] : weights) require_in_range(w, planner::ObjectiveLimits::weight, who, name);
  check_plugin_combination(cli.plugins, !cli.audio.empty(), who);
  if (!cli.emotion.empty() && !cli.emotion_weights.empty())
    throw InputError("--emotion", "", "give --emotion or --emotion-weights, not both");
  double given = 0.0;
  bool any = false;
  const auto count = [&](const std::string& input, double w) {
    if (!input.empty()) {
      any = true;
      given += w;
    }
  };
  count(cli.audio + cli.plugins.audio_embedding, cli.w_audio);
  count(cli.speech, cli.w_speech);
  count(cli.emotion + cli.emotion_weights, cli.w_emotion);
  count(cli.text + cli.plugins.text_embedding, cli.w_text);
  count(cli.sketch, cli.w_sketch);
  const bool style_embedding = !cli.style.empty() && !cli.plugins.image_encoder.empty() && cli.plugins.w_style_embedding > 0.0;
  count(cli.style, cli.w_style + (style_embedding ? cli.plugins.w_style_embedding : 0.0));
  if (any && given <= 0.0) throw InputError("--w-*", "", "the weights of the guidance inputs given are all zero");
  planner::EmotionVector emotion{};
  if (!cli.emotion.empty()) emotion = planner::parse_emotion_name(cli.emotion);
  if (!cli.emotion_weights.empty()) emotion = planner::parse_emotion_weights(cli.emotion_weights);

  GuidanceRecord record;
  record.emotion = cli.emotion.empty() ? cli.emotion_weights : cli.emotion;
  record.text = cli.text;
  record.sketch = cli.sketch;
  record.style = cli.style;
  record.init = cli.init;
  const PluginModels models = load_plugin_models(cli.plugins, seed);
  const auto emotion_model = models.emotion ? models.emotion : std::make_shared<planner::ColorEmotionModel>();
  const auto image_encoder =
      models.image_encoder ? models.image_encoder : std::make_shared<planner::CrossModalImageEncoder>();
  if (!cli.audio.empty() || !cli.plugins.audio_embedding.empty()) {
    std::vector<double> target;
    std::string input;
    if (!cli.plugins.audio_embedding.empty()) {
      target = planner::read_embedding_file(cli.plugins.audio_embedding).vector;
      input = cli.plugins.audio_embedding;
      check_embedding_size(cli.plugins.audio_embedding, "vector", target.size(), *image_encoder);
    } else {
      const auto clip = planner::read_audio(cli.audio);
      record.audio = clip;
      target = models.audio_encoder ? models.audio_encoder->encode(clip) : planner::CrossModalAudioEncoder().encode(clip);
      input = cli.audio;
      if (models.audio_encoder) check_embedding_size(cli.plugins.audio_encoder, "output_dim", target.size(), *image_encoder);
    }
    objective.add(std::make_shared<planner::SoundTerm>(std::move(target), image_encoder), cli.w_audio, input);
  }
  if (!cli.plugins.text_embedding.empty()) {
    auto target = planner::read_embedding_file(cli.plugins.text_embedding).vector;
    check_embedding_size(cli.plugins.text_embedding, "vector", target.size(), *image_encoder);
    objective.add(std::make_shared<planner::EmbeddingTerm>("text_embedding", std::move(target), image_encoder),
                  cli.w_text, cli.plugins.text_embedding);
  }
  if (!cli.speech.empty()) {
    const auto clip = planner::read_audio(cli.speech);
    std::unique_ptr<planner::Transcriber> asr;
    if (!cli.transcriber.empty())
      asr = std::make_unique<planner::CommandTranscriber>(cli.transcriber);
    else
      asr = std::make_unique<planner::PocketSphinxTranscriber>(cli.asr == "open" ? planner::AsrMode::open : planner::AsrMode::grammar);
    const std::string transcript = asr->transcribe(clip, cli.speech);
    const planner::EmotionVector tone = planner::ProsodyEmotionModel().predict(clip);
    record.speech = clip;
    record.transcript = transcript;
    record.speech_tone = planner::emotion_names()[planner::top_emotion(tone)];
    objective.add(std::make_shared<planner::SpeechTerm>(transcript, tone, emotion_model), cli.w_speech,
                  cli.speech + " (transcript: \"" + transcript + "\", tone: " +
                      std::string(planner::emotion_names()[planner::top_emotion(tone)]) + ")");
  }
  if (!cli.emotion.empty() || !cli.emotion_weights.empty())
    objective.add(std::make_shared<planner::EmotionTerm>(emotion, emotion_model), cli.w_emotion,
                  cli.emotion.empty() ? cli.emotion_weights : cli.emotion);
  if (!cli.text.empty()) {
    planner::TextMeaning meaning = planner::interpret_text(cli.text);
    if (meaning.colors.empty() && !meaning.has_emotion)
      throw InputError("--text", "", "\"" + cli.text + "\" has no color, object or mood word the lexicon knows");
    objective.add(std::make_shared<planner::TextTerm>(std::move(meaning), emotion_model), cli.w_text, cli.text);
  }
  if (!cli.sketch.empty())
    objective.add(std::make_shared<planner::SketchTerm>(read_image(cli.sketch, raster.width_px, raster.height_px)),
                  cli.w_sketch, cli.sketch);
  if (!cli.style.empty()) {
    const Image style = read_image(cli.style, raster.width_px, raster.height_px);
    // The filter-bank term, unless a plug-in encoder's term replaces it
    // (--w-style 0); docs/plugins.md#style-through-the-image-encoder.
    if (!style_embedding || cli.w_style > 0.0)
      objective.add(std::make_shared<planner::StyleTerm>(style), cli.w_style, cli.style);
    if (style_embedding)
      objective.add(std::make_shared<planner::EmbeddingTerm>("style_embedding", image_encoder->encode(style), image_encoder),
                    cli.plugins.w_style_embedding, cli.style);
  }
  return record;
}

Image initial_canvas(const GuidanceCli& cli, const CanvasRaster& raster, GuidanceRecord& record) {
  if (cli.init.empty()) return Image(raster.width_px, raster.height_px, Rgb{1.0, 1.0, 1.0});
  const Image picture = read_image(cli.init);
  // A photo of a canvas with the printed markers is registered onto the
  // raster and white-balanced, as the batch loop treats its photos; a plain
  // picture is resized (docs/calibration.md#photos-of-a-real-canvas).
  const auto registration = sim::registration_if_marked(picture, raster.canvas, {}, cli.init);
  if (!registration) return resize_area(picture, raster.width_px, raster.height_px);
  record.init_markers = static_cast<int>(registration->marker_ids.size());
  record.init_rms_m = registration->rms_residual;
  Image canvas = sim::warp_to_raster(picture, *registration, raster);
  sim::white_balance(canvas);
  return canvas;
}

}  // namespace sfrida::app
