# The robot without a simulator: URDF model, forward kinematics and Jacobian,
# IK, the brush spec, the scene layout and reachability of strokes.
sfrida_add_library(robot
  SOURCES src/robot_model.cpp src/kinematics.cpp src/ik.cpp src/brush_spec.cpp
          src/scene_layout.cpp src/reachability.cpp
  PUBLIC sfrida::stroke
  PRIVATE sfrida_urdfdom)
# The installed models, relative to the installed program's folder (bin/ ->
# share/sfrida/models), so that an installed tree can be moved as a whole.
file(RELATIVE_PATH sfrida_installed_models_from_bin "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${SFRIDA_INSTALL_DATADIR}/models")
target_compile_definitions(sfrida_robot PRIVATE SFRIDA_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           SFRIDA_INSTALLED_MODELS_FROM_BIN="${sfrida_installed_models_from_bin}")
