// The plug-in options: which model drives which term (docs/plugins.md#what-each-plug-in-drives).
#include "plan/plugin_models.hpp"

#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/objective/objective.hpp"
#ifdef SFRIDA_HAS_TORCH
#include "sfrida/torch_guidance/torch_models.hpp"
#endif

namespace sfrida::app {
namespace {

#ifdef SFRIDA_HAS_TORCH
constexpr Range kAugs = planner::AugmentationLimits::views;
#else
constexpr Range kAugs{0, 64};  // planner::AugmentationLimits::views, whose library this build lacks
#endif

}  // namespace

void add_plugin_options(CLI::App* cmd, PluginOptions& options) {
  const std::string g = "Plug-ins (TorchScript, docs/plugins.md)";
  cmd->add_option("--image-encoder", options.image_encoder,
                  "TorchScript image encoder M.pt (sidecar M.json): drives --audio/--audio-embedding and --text-embedding")
      ->group(g);
  cmd->add_option("--audio-encoder", options.audio_encoder,
                  "TorchScript audio encoder M.pt (log-mel input, sidecar M.json) for --audio; needs --image-encoder")
      ->group(g);
  cmd->add_option("--emotion-model", options.emotion_model,
                  "TorchScript ArtEmis classifier M.pt (9 logits): replaces E_img for --emotion, --speech, --text")
      ->group(g);
  cmd->add_option("--audio-embedding", options.audio_embedding,
                  "precomputed audio embedding (sfrida.embedding JSON) instead of --audio")
      ->group(g);
  cmd->add_option("--text-embedding", options.text_embedding,
                  "precomputed text embedding (sfrida.embedding JSON): 1 - cos against the image encoder (weight --w-text)")
      ->group(g);
  cmd->add_option("--augs", options.augs,
                  "FRIDA's augmentations: N random perspective + crop views of the painting for --image-encoder, "
                  "their losses averaged, drawn from --seed, " + kAugs.help() + " (0: the painting as it is)")
      ->capture_default_str()
      ->group(g);
  cmd->add_option("--w-style-embedding", options.w_style_embedding,
                  "weight of 1 - cos(E(painting), E(--style)) with --image-encoder (beside --w-style's filter-bank term), " +
                      planner::ObjectiveLimits::weight.help())
      ->capture_default_str()
      ->group(g);
}

void check_plugin_combination(const PluginOptions& options, bool has_audio, const std::string& who) {
  require_integer_in_range(options.augs, kAugs, who, "--augs");
  require_in_range(options.w_style_embedding, planner::ObjectiveLimits::weight, who, "--w-style-embedding");
#ifndef SFRIDA_HAS_TORCH
  const std::pair<const std::string&, const char*> models[] = {{options.image_encoder, "--image-encoder"},
                                                               {options.audio_encoder, "--audio-encoder"},
                                                               {options.emotion_model, "--emotion-model"}};
  for (const auto& [path, option] : models)
    if (!path.empty())
      throw InputError(option, "", "this sfrida was built without libtorch (cmake -DSFRIDA_WITH_TORCH=ON)");
#endif
  if (has_audio && !options.audio_embedding.empty())
    throw InputError("--audio-embedding", "", "give --audio or --audio-embedding, not both");
  if (!options.audio_encoder.empty() && !has_audio)
    throw InputError("--audio-encoder", "", "encodes --audio, which was not given");
  if (!options.audio_encoder.empty() && options.image_encoder.empty())
    throw InputError("--audio-encoder", "", "needs --image-encoder: a learned audio embedding has no meaning for the analytic image encoder");
  if (options.augs > 0 && options.image_encoder.empty())
    throw InputError("--augs", "", "augments the input of the plug-in image encoder: needs --image-encoder");
  if (has_audio && options.audio_encoder.empty() && !options.image_encoder.empty())
    throw InputError("--image-encoder", "",
                     "with --audio needs --audio-encoder (or --audio-embedding): the analytic audio axes are not in the model's space");
}

PluginModels load_plugin_models([[maybe_unused]] const PluginOptions& options, [[maybe_unused]] std::uint64_t seed) {
  PluginModels m;
#ifdef SFRIDA_HAS_TORCH
  const planner::ImageAugmentation augmentation{.views = static_cast<int>(options.augs), .seed = seed};
  if (!options.image_encoder.empty())
    m.image_encoder = std::make_shared<planner::TorchImageEncoder>(options.image_encoder, augmentation);
  if (!options.audio_encoder.empty()) m.audio_encoder = std::make_shared<planner::TorchAudioEncoder>(options.audio_encoder);
  if (!options.emotion_model.empty()) m.emotion = std::make_shared<planner::TorchEmotionModel>(options.emotion_model);
#endif
  return m;
}

void check_embedding_size(const std::string& source, const std::string& field, std::size_t size,
                          const planner::ImageEncoder& encoder) {
  const std::size_t dim = encoder.axes().size();
  if (size != dim)
    throw InputError(source, field,
                     "has " + std::to_string(size) + " entries; the image encoder gives " + std::to_string(dim) +
                         (dim == planner::kSharedAxes ? " (the analytic shared space; use --image-encoder)" : ""));
}

}  // namespace sfrida::app
