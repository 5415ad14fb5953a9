# FRIDA's action space and the differentiable stroke model: strokes, the brush
# model, the renderer (footprints, forward and backward), plans and palettes.
sfrida_add_library(stroke
  SOURCES src/stroke.cpp src/brush_model.cpp src/render.cpp src/render_footprint.cpp
          src/plan.cpp src/palette.cpp
  PUBLIC sfrida::core)
