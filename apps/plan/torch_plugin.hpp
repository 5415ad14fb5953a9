#pragma once
/// What the sfrida program and its TorchScript plug-in module agree on
/// (docs/plugins.md#the-plug-in-module). libtorch takes about half a second
/// to load (its operator registry is built by static initialisers), so the
/// program does not link it: the TorchScript models are loaded by a module,
/// `libsfrida_torch_plugin.so`, opened only when --image-encoder,
/// --audio-encoder or --emotion-model is given.
///
/// Both sides are built from the same tree by the same compiler: C++ types
/// cross the boundary. The module's ABI tag must equal the program's; it
/// changes with the project version, the compiler and
/// SFRIDA_TORCH_PLUGIN_INTERFACE.
#include <cstdint>

#include "plan/plugin_models.hpp"

namespace sfrida::app {

/// Bumped whenever PluginOptions, PluginModels or the entry points change.
#define SFRIDA_TORCH_PLUGIN_INTERFACE 2

#define SFRIDA_TORCH_PLUGIN_STR2(x) #x
#define SFRIDA_TORCH_PLUGIN_STR(x) SFRIDA_TORCH_PLUGIN_STR2(x)
/// The tag both sides compare before any C++ type crosses.
inline constexpr const char* kTorchPluginAbi =
    "sfrida " SFRIDA_VERSION " interface " SFRIDA_TORCH_PLUGIN_STR(SFRIDA_TORCH_PLUGIN_INTERFACE) " cxx11-abi "
    SFRIDA_TORCH_PLUGIN_STR(_GLIBCXX_USE_CXX11_ABI) " compiler " __VERSION__;

/// The module's two entry points (extern "C", found with dlsym).
inline constexpr const char* kTorchPluginAbiSymbol = "sfrida_torch_plugin_abi";
inline constexpr const char* kTorchPluginLoadSymbol = "sfrida_torch_plugin_load";
using TorchPluginAbiFn = const char* (*)();
/// Loads every model named in `options` (throws InputError naming a bad one).
using TorchPluginLoadFn = PluginModels (*)(const PluginOptions& options, std::uint64_t seed);

}  // namespace sfrida::app
