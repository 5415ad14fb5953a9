# What every stage shares: the error types, JSON and atomic file writing,
# images, color spaces and color difference, the canvas frame.
sfrida_add_library(core
  SOURCES src/error.cpp src/json_io.cpp src/atomic_file.cpp src/content_hash.cpp src/csv.cpp src/range.cpp src/report.cpp src/image.cpp src/image_header.cpp
          src/color.cpp src/color_difference.cpp src/canvas.cpp src/thread_pool.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json sfrida_opencv Threads::Threads)
target_compile_definitions(sfrida_core PUBLIC SFRIDA_VERSION="${PROJECT_VERSION}")
