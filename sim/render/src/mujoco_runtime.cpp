#include "sfrida/render/mujoco_runtime.hpp"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <mutex>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

void on_mujoco_error(const char* msg) { throw RuntimeFailure(std::string("MuJoCo error: ") + msg); }

void on_mujoco_warning(const char* msg) { std::fprintf(stderr, "sfrida: MuJoCo warning: %s\n", msg); }

}  // namespace

int mujoco_version() { return mj_version(); }

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

}  // namespace sfrida::sim
