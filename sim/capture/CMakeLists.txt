# How a camera sees the canvas: the printed ArUco markers, photo registration
# onto the planner's raster, and the capture camera model.
sfrida_add_library(capture
  SOURCES src/markers.cpp src/registration.cpp src/capture_camera.cpp src/photo_folder.cpp src/white_balance.cpp
  PUBLIC sfrida::core)
