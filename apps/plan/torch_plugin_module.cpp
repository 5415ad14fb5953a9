// The TorchScript plug-in module, libsfrida_torch_plugin.so: the one part of
// the program that links libtorch, opened by torch_plugin_loader.cpp only when
// a model is given (apps/plan/torch_plugin.hpp says why).
#include "plan/torch_plugin.hpp"

#include "sfrida/torch_guidance/torch_models.hpp"

namespace sfrida::app {
namespace {

// The program checks --augs against its own copy of this range (it does not
// link sfrida_torch); the two must agree.
static_assert(planner::AugmentationLimits::views.lo == 0 && planner::AugmentationLimits::views.hi == 64,
              "update kAugs in plugin_models.cpp");

PluginModels load(const PluginOptions& options, std::uint64_t seed) {
  PluginModels m;
  const planner::ImageAugmentation augmentation{.views = static_cast<int>(options.augs), .seed = seed};
  if (!options.image_encoder.empty())
    m.image_encoder = std::make_shared<planner::TorchImageEncoder>(options.image_encoder, augmentation);
  if (!options.audio_encoder.empty()) {
    auto audio = std::make_shared<planner::TorchAudioEncoder>(options.audio_encoder);
    m.audio_encoder_name = audio->sidecar().name;
    m.audio_encoder = std::move(audio);
  }
  if (!options.emotion_model.empty()) m.emotion = std::make_shared<planner::TorchEmotionModel>(options.emotion_model);
  return m;
}

}  // namespace
}  // namespace sfrida::app

extern "C" {
// Checked against the function pointer types of torch_plugin.hpp.
[[gnu::visibility("default")]] const char* sfrida_torch_plugin_abi() { return sfrida::app::kTorchPluginAbi; }
[[gnu::visibility("default")]] sfrida::app::PluginModels sfrida_torch_plugin_load(const sfrida::app::PluginOptions& options,
                                                                                 std::uint64_t seed) {
  return sfrida::app::load(options, seed);
}
}
static_assert(std::is_same_v<decltype(&sfrida_torch_plugin_abi), sfrida::app::TorchPluginAbiFn>);
static_assert(std::is_same_v<decltype(&sfrida_torch_plugin_load), sfrida::app::TorchPluginLoadFn>);
