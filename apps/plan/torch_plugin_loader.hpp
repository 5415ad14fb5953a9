#pragma once
/// Finds and opens the TorchScript plug-in module (apps/plan/torch_plugin.hpp,
/// docs/plugins.md#the-plug-in-module).
#include <string>

#include "plan/torch_plugin.hpp"

namespace sfrida::app {

/// The module's load function. The module is looked for next to the code
/// that calls this (the sfrida program, or the Python module), then in the
/// install layout's lib/sfrida/ beside it, then where this build put it; it
/// is opened once and stays loaded (the models it makes run its code).
/// Throws InputError on `option` (the option that needs it) saying where it
/// looked, or why the module found would not open or does not match.
TorchPluginLoadFn torch_plugin(const std::string& option);

}  // namespace sfrida::app
