# sfrida_sim: the robot (URDF, kinematics), the MuJoCo twin, paint, OSMesa
# rendering, capture and calibration. Depends on sfrida_planner.
add_library(sfrida_sim
  # robot
  src/robot_model.cpp
  src/kinematics.cpp
  src/ik.cpp
  src/brush_spec.cpp
  src/scene_layout.cpp
  src/reachability.cpp
  src/mujoco_runtime.cpp
  # scene
  src/brush_tuft.cpp
  src/scene_builder.cpp
  src/twin_routine.cpp
  src/twin.cpp
  # paint
  src/paint_mixing.cpp
  src/paint_buffer.cpp
  src/paint_load.cpp
  # control
  src/joint_trajectory.cpp
  src/painting_routine.cpp
  # render
  src/offscreen_renderer.cpp
  src/video_writer.cpp
  # capture
  src/markers.cpp
  src/registration.cpp
  src/cutout.cpp
  src/capture_camera.cpp
  # calibrate
  src/calibrate_strokes.cpp
  src/brush_fit.cpp
  src/calibrate_painter.cpp
  src/calibrate.cpp
  src/calibrate_plot.cpp
  src/sweep.cpp
  src/calibrate_twin.cpp
  src/batch_painting.cpp
)
add_library(sfrida::sim ALIAS sfrida_sim)
target_include_directories(sfrida_sim PUBLIC include PRIVATE src)
target_include_directories(sfrida_sim SYSTEM PUBLIC ${urdfdom_INCLUDE_DIRS})
target_link_libraries(sfrida_sim
  PUBLIC sfrida::planner mujoco::mujoco ${urdfdom_LIBRARIES}
  PRIVATE sfrida_warnings PkgConfig::OSMESA)
