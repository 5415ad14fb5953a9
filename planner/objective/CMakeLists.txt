# The objective interface the optimizer minimises, and the image losses.
sfrida_add_library(objective
  SOURCES src/objective.cpp src/image_losses.cpp
  PUBLIC sfrida::stroke)
