# How a camera sees the canvas: the printed ArUco markers, photo registration
# onto the planner's raster, and the capture camera model.
if(SFRIDA_WITH_PYTHON)
  # --init registers a photographed canvas in the planner's option handling,
  # which the Python module (python/) links.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
sfrida_add_library(capture
  SOURCES src/markers.cpp src/registration.cpp src/capture_camera.cpp src/photo_folder.cpp src/white_balance.cpp
  PUBLIC sfrida::core)
