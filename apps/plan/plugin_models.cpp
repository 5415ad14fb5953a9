// The plug-in options: which model drives which term (docs/plugins.md#what-each-plug-in-drives).
#include "plan/plugin_models.hpp"

#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/objective/objective.hpp"
#include "plan/torch_plugin_loader.hpp"

namespace sfrida::app {
namespace {

// planner::AugmentationLimits::views, whose library the program does not
// link (the plug-in module checks that the two agree).
constexpr Range kAugs{0, 64};

/// The first model option given, for the messages of the plug-in module.
std::string first_model_option(const PluginOptions& o) {
  if (!o.image_encoder.empty()) return "--image-encoder";
  if (!o.audio_encoder.empty()) return "--audio-encoder";
  if (!o.emotion_model.empty()) return "--emotion-model";
  return {};
}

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
  // The module is found (and opened) before any input is read, so a missing
  // one is reported as the options are.
  if (const std::string option = first_model_option(options); !option.empty()) (void)torch_plugin(option);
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

PluginModels load_plugin_models(const PluginOptions& options, std::uint64_t seed) {
  const std::string option = first_model_option(options);
  if (option.empty()) return {};
  return torch_plugin(option)(options, seed);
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
