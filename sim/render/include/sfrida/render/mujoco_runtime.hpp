#pragma once
/// Process-wide MuJoCo set-up: error and warning handlers that never wait for a
/// key press, and the version check.
#include <string>

namespace sfrida::sim {

/// MuJoCo's version as an integer (222 for 2.2.2).
int mujoco_version();

/// Installs mju_user_error / mju_user_warning handlers (idempotent). MuJoCo's
/// default error handler waits for a key press and exits; ours throws
/// RuntimeFailure carrying MuJoCo's message.
void install_mujoco_handlers();

}  // namespace sfrida::sim
