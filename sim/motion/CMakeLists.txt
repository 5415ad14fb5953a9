# How the brush moves: brush paths from strokes, path timing through the OTG,
# the painting routine (dips, strokes, drag lead), joint trajectories and their file.
sfrida_add_library(motion
  SOURCES src/brush_path.cpp src/path_timing.cpp src/trajectory_file.cpp
          src/joint_trajectory.cpp src/painting_routine.cpp src/trajectory_export.cpp
  PUBLIC sfrida::robot sfrida::otg)
