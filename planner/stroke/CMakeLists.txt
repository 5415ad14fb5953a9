# FRIDA's action space and the differentiable stroke model: strokes, the brush
# model, the renderer (footprints, forward and backward), plans and palettes.
sfrida_add_library(stroke
  SOURCES src/stroke.cpp src/brush_model.cpp src/render.cpp src/render_footprint.cpp
          src/plan.cpp src/palette.cpp
  PUBLIC sfrida::core)
# The renderer's per-pixel loops call sqrt; with errno kept, the compiler must
# treat each call as a store to memory and cannot vectorise the loop. The
# renderer never reads errno, and the results do not change.
set_source_files_properties(src/render.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
