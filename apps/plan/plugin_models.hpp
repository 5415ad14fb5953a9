#pragma once
/// The TorchScript plug-in options of `sfrida plan` and `sfrida paint`
/// (--image-encoder, --audio-encoder, --emotion-model, --audio-embedding,
/// --text-embedding, --augs, --w-style-embedding; docs/plugins.md). In a build without libtorch the
/// options exist and say so (exit 2) when given.
#include <cstdint>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/sound_encoder.hpp"

namespace sfrida::app {

struct PluginOptions {
  std::string image_encoder, audio_encoder, emotion_model, audio_embedding, text_embedding;
  long long augs{0};               ///< --augs: augmented views of the image encoder's input (0: none)
  double w_style_embedding{1.0};   ///< --w-style-embedding: weight of --style through the image encoder
};

/// The loaded models; a null pointer where none was given.
struct PluginModels {
  std::shared_ptr<const planner::ImageEncoder> image_encoder;
  std::shared_ptr<const planner::AudioEncoder> audio_encoder;
  std::shared_ptr<const planner::ImageEmotionModel> emotion;
  std::string audio_encoder_name;  ///< its sidecar's name
};

void add_plugin_options(CLI::App* cmd, PluginOptions& options);

/// Checks the values and that the options go together (before any file is
/// read); throws InputError. `who` names the command in range messages.
void check_plugin_combination(const PluginOptions& options, bool has_audio, const std::string& who);

/// Loads and checks every model given; throws InputError naming a bad one.
/// `seed` (the run's) draws the image encoder's --augs views.
PluginModels load_plugin_models(const PluginOptions& options, std::uint64_t seed);

/// An embedding read from `source` must have the image encoder's size.
void check_embedding_size(const std::string& source, const std::string& field, std::size_t size,
                          const planner::ImageEncoder& encoder);

}  // namespace sfrida::app
