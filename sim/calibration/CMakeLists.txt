# Real2Sim2Real: calibration stroke sets, cut-outs, the stroke-model fit, the
# painters that paint a set (model or twin), and batched re-planning.
sfrida_add_library(calibration
  SOURCES src/calibrate_strokes.cpp src/cutout.cpp src/brush_fit.cpp src/calibrate_painter.cpp
          src/calibrate.cpp src/calibrate_plot.cpp src/calibrate_twin.cpp src/batch_painting.cpp
          src/stroke_probe.cpp src/drag_trail_fit.cpp
  PUBLIC sfrida::twin sfrida::optimize)
