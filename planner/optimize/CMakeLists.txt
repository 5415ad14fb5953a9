# The stroke optimizer: initialisation, RMSprop, color snapping to the palette.
sfrida_add_library(optimize
  SOURCES src/optimize.cpp src/rmsprop.cpp src/stroke_init.cpp
  PUBLIC sfrida::objective)
