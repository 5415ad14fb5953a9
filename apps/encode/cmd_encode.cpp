// `sfrida encode`: what the guidance encoders hear and see. Prints JSON: the
// shared-space vector with its named axes, the nine emotion scores, the
// descriptors behind them and, for speech, the transcript.
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/commands.hpp"
#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/audio_features.hpp"
#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/image_descriptors.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/speech_prosody.hpp"
#include "sfrida/guidance/transcriber.hpp"

namespace sfrida::app {
namespace {

struct EncodeCli {
  std::string audio, speech, image, transcriber, asr{"grammar"};
};

nlohmann::json axes_json(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::object();
  const auto names = planner::shared_axis_names();
  for (std::size_t i = 0; i < v.size() && i < names.size(); ++i) out[std::string(names[i])] = v[i];
  return out;
}

nlohmann::json emotions_json(const planner::EmotionVector& e) {
  nlohmann::json out = nlohmann::json::object();
  for (int k = 0; k < planner::kEmotionCount; ++k) out[std::string(planner::emotion_names()[k])] = e[k];
  return out;
}

nlohmann::json features_json(const planner::AudioFeatures& f) {
  return {{"duration_s", f.duration_s},       {"loudness_db", f.loudness_db},   {"level_p10_db", f.level_p10_db},
          {"level_p95_db", f.level_p95_db},   {"fluctuation_db", f.fluctuation_db},
          {"centroid_hz", f.centroid_hz},     {"bandwidth_hz", f.bandwidth_hz}, {"flatness", f.flatness},
          {"rolloff_hz", f.rolloff_hz},       {"onset_rate", f.onset_rate},     {"tempo_bpm", f.tempo_bpm},
          {"tempo_strength", f.tempo_strength}, {"pitch_hz", f.pitch_hz},       {"pitch_range_st", f.pitch_range_st},
          {"voiced_fraction", f.voiced_fraction}, {"attack_db", f.attack_db},     {"sustain", f.sustain},
          {"mfcc", f.mfcc}};
}

nlohmann::json encode_audio(const std::string& path, bool speech, const EncodeCli& cli) {
  const planner::AudioClip clip = planner::read_audio(path);
  const planner::AudioFeatures f = planner::extract_audio_features(clip);
  const planner::Pad pad = planner::prosody_pad(planner::measure_prosody(f));
  const planner::EmotionVector e = planner::emotions_from_pad(pad);
  nlohmann::json out = {{"format", "sfrida.encoding"},
                        {"version", 1},
                        {"input", path},
                        {"kind", speech ? "speech" : "audio"},
                        {"shared_space", axes_json(planner::CrossModalAudioEncoder::encode_features(f))},
                        {"emotions", emotions_json(e)},
                        {"top_emotion", std::string(planner::emotion_names()[planner::top_emotion(e)])},
                        {"pad", {{"pleasure", pad.pleasure}, {"arousal", pad.arousal}, {"dominance", pad.dominance}}},
                        {"features", features_json(f)}};
  if (speech) {
    std::unique_ptr<planner::Transcriber> asr;
    if (!cli.transcriber.empty())
      asr = std::make_unique<planner::CommandTranscriber>(cli.transcriber);
    else
      asr = std::make_unique<planner::PocketSphinxTranscriber>(cli.asr == "open" ? planner::AsrMode::open : planner::AsrMode::grammar);
    out["transcript"] = asr->transcribe(clip, path);
  }
  return out;
}

nlohmann::json encode_image(const std::string& path) {
  const Image image = read_image(path);
  const planner::ImageDescriptors d = planner::compute_descriptors(image);
  const planner::EmotionVector e = planner::ColorEmotionModel::from_descriptors(d);
  const planner::Pad pad = planner::ColorEmotionModel::pad_from_descriptors(d);
  nlohmann::json desc = nlohmann::json::object();
  for (int k = 0; k < planner::kDescriptorCount; ++k) desc[std::string(planner::descriptor_name(static_cast<planner::Descriptor>(k)))] = d.values[k];
  return {{"format", "sfrida.encoding"},
          {"version", 1},
          {"input", path},
          {"kind", "image"},
          {"shared_space", axes_json(planner::CrossModalImageEncoder::encode_descriptors(d))},
          {"emotions", emotions_json(e)},
          {"top_emotion", std::string(planner::emotion_names()[planner::top_emotion(e)])},
          {"pad", {{"pleasure", pad.pleasure}, {"arousal", pad.arousal}, {"dominance", pad.dominance}}},
          {"descriptors", desc}};
}

}  // namespace

void add_encode_command(CLI::App& app) {
  auto cli = std::make_shared<EncodeCli>();
  auto* cmd = app.add_subcommand(
      "encode",
      "Shows what the guidance encoders hear and see: prints JSON with the shared audio-visual\n"
      "vector (named axes), the nine ArtEmis emotion scores and, for speech, the transcript.");
  auto* a = cmd->add_option("--audio", cli->audio, "a natural sound (WAV/FLAC/OGG)");
  auto* s = cmd->add_option("--speech", cli->speech, "speech (WAV/FLAC/OGG): adds the transcript");
  auto* i = cmd->add_option("--image", cli->image, "an image (PNG/JPEG)");
  a->excludes(s)->excludes(i);
  s->excludes(i);
  cmd->add_option("--transcriber", cli->transcriber, "external speech-to-text command, run as CMD FILE");
  cmd->add_option("--asr", cli->asr, "PocketSphinx search: grammar or open")
      ->check(CLI::IsMember({"grammar", "open"}))
      ->capture_default_str();
  cmd->callback([cli] {
    nlohmann::json out;
    if (!cli->audio.empty())
      out = encode_audio(cli->audio, false, *cli);
    else if (!cli->speech.empty())
      out = encode_audio(cli->speech, true, *cli);
    else if (!cli->image.empty())
      out = encode_image(cli->image);
    else
      throw InputError("sfrida encode", "", "give --audio FILE, --speech FILE or --image FILE");
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace sfrida::app
