#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>

#include "sfrida/render/mujoco_runtime.hpp"

namespace sfrida::sim {

TEST(MujocoRuntime, IsDebians222) { EXPECT_EQ(mujoco_version(), 222); }

TEST(MujocoRuntime, LoadsAndStepsAnInlineModel) {
  install_mujoco_handlers();
  constexpr const char* kXml = R"(<mujoco><worldbody><body pos="0 0 1"><freejoint/>
    <geom type="sphere" size="0.1"/></body></worldbody></mujoco>)";
  char error[512] = "";
  std::unique_ptr<mjVFS, void (*)(mjVFS*)> vfs(new mjVFS, [](mjVFS* v) { mj_deleteVFS(v); delete v; });
  mj_defaultVFS(vfs.get());
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "m.xml", static_cast<int>(std::strlen(kXml))), 0);
  std::memcpy(vfs->filedata[vfs->nfile - 1], kXml, std::strlen(kXml));
  mjModel* m = mj_loadXML("m.xml", vfs.get(), error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 100; ++i) mj_step(m, d);
  EXPECT_LT(d->qpos[2], 1.0);  // it fell under gravity
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace sfrida::sim
