# What a person looks at after a run: a self-contained HTML page (report.html)
# and the pictures beside it (plots, audio pictures, montages) drawn with
# OpenCV (docs/report.md).
if(SFRIDA_WITH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # linked into the Python module (python/)
endif()
sfrida_add_library(report
  SOURCES src/html_page.cpp src/line_plot.cpp src/audio_picture.cpp src/montage.cpp
  PUBLIC sfrida::core)
