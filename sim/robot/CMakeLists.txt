# The robot without a simulator: URDF model, forward kinematics and Jacobian,
# IK, the brush spec, the scene layout and reachability of strokes.
sfrida_add_library(robot
  SOURCES src/robot_model.cpp src/kinematics.cpp src/ik.cpp src/brush_spec.cpp
          src/scene_layout.cpp src/reachability.cpp
  PUBLIC sfrida::stroke
  PRIVATE sfrida_urdfdom)
target_compile_definitions(sfrida_robot PRIVATE SFRIDA_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
