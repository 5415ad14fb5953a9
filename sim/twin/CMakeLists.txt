# The digital twin: the MuJoCo scene, the compliant brush tuft, the simulation
# loop, and paint (the canvas buffer, the brush's load, pigment mixing).
sfrida_add_library(twin
  SOURCES src/brush_tuft.cpp src/scene_builder.cpp src/twin.cpp
          src/paint_buffer.cpp src/paint_load.cpp src/paint_mixing.cpp
          src/contact_patch.cpp src/paint_transfer.cpp src/checkpoint.cpp src/video_pipeline.cpp src/paint_deposition.cpp src/paint_thread.cpp
  PUBLIC sfrida::motion sfrida::render sfrida::capture
  PRIVATE sfrida_urdfdom ZLIB::ZLIB)
