#include "plan/torch_plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <vector>

#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleFile = "libsfrida_torch_plugin.so";

/// The file this function's code was loaded from: the program, or the
/// Python extension module that contains this source.
fs::path this_image() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&this_image), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname) : p;
}

std::vector<fs::path> candidates() {
  std::vector<fs::path> out;
  const fs::path image = this_image();
  if (!image.empty()) {
    out.push_back(image.parent_path() / kModuleFile);
    out.push_back((image.parent_path() / SFRIDA_TORCH_PLUGIN_RELATIVE_DIR / kModuleFile).lexically_normal());
  }
  const fs::path built = SFRIDA_TORCH_PLUGIN_BUILD_PATH;
  if (std::find(out.begin(), out.end(), built) == out.end()) out.push_back(built);
  return out;
}

}  // namespace

TorchPluginLoadFn torch_plugin(const std::string& option) {
  if (!SFRIDA_TORCH_PLUGIN_BUILT)
    throw InputError(option, "", "this sfrida was built without libtorch (cmake -DSFRIDA_WITH_TORCH=ON)");
  std::string looked;
  for (const fs::path& file : candidates()) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      looked += (looked.empty() ? "" : ", ") + file.string();
      continue;
    }
    // RTLD_LOCAL: the module's copies of the sfrida libraries stay its own.
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
      throw InputError(option, "", "the TorchScript plug-in module " + file.string() + " does not load: " + dlerror());
    const auto abi = reinterpret_cast<TorchPluginAbiFn>(dlsym(handle, kTorchPluginAbiSymbol));
    const auto load = reinterpret_cast<TorchPluginLoadFn>(dlsym(handle, kTorchPluginLoadSymbol));
    if (abi == nullptr || load == nullptr)
      throw InputError(option, "", file.string() + " is not a sfrida TorchScript plug-in module (no " +
                                       kTorchPluginLoadSymbol + ")");
    if (std::strcmp(abi(), kTorchPluginAbi) != 0)
      throw InputError(option, "", "the TorchScript plug-in module " + file.string() + " was built for \"" + abi() +
                                       "\", this program is \"" + kTorchPluginAbi + "\": rebuild both");
    return load;
  }
  throw InputError(option, "", std::string("the TorchScript plug-in module ") + kModuleFile +
                                   " was not found (looked for " + looked + ")");
}

}  // namespace sfrida::app
