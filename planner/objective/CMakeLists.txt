# The objective interface the optimizer minimises, and the image losses.
sfrida_add_library(objective
  SOURCES src/objective.cpp src/image_losses.cpp src/gaussian_window.cpp
  PUBLIC sfrida::stroke)
