# The simulated painter: motion planning for the robot, the MuJoCo twin, its
# renderer, the camera's view of the canvas, and calibration. One folder (and
# target) per stage; docs/architecture.md#targets gives the graph.
if(SFRIDA_WITH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # linked into the Python module (python/: Twin, calibrate)
endif()
add_subdirectory(otg)          # sfrida_otg: the jerk-limited online trajectory generator (a leaf)
add_subdirectory(robot)        # sfrida_robot: URDF model, FK, Jacobian, IK, scene layout, reach (no MuJoCo)
add_subdirectory(motion)       # sfrida_motion: brush paths, timing, the painting routine, trajectories (no MuJoCo)
add_subdirectory(render)       # sfrida_render: MuJoCo runtime, OSMesa renderer, video writer
add_subdirectory(capture)      # sfrida_capture: canvas markers, photo registration, the capture camera (no MuJoCo)
add_subdirectory(twin)         # sfrida_twin: the MuJoCo scene, brush tuft, the twin, paint
add_subdirectory(calibration)  # sfrida_calibration: stroke sets, cut-outs, fits, painters, batches

add_library(sfrida_sim INTERFACE)
add_library(sfrida::sim ALIAS sfrida_sim)
target_link_libraries(sfrida_sim INTERFACE
  sfrida::otg sfrida::robot sfrida::motion sfrida::render sfrida::capture sfrida::twin sfrida::calibration)
