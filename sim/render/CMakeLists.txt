# MuJoCo's process-wide set-up, off-screen rendering through OSMesa, and video.
sfrida_add_library(render
  SOURCES src/mujoco_runtime.cpp src/offscreen_renderer.cpp src/video_writer.cpp src/video_overlay.cpp
  PUBLIC sfrida::core mujoco::mujoco
  PRIVATE PkgConfig::OSMESA)
