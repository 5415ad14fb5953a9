# sfrida_planner: strokes, the differentiable stroke model, objectives, guidance,
# the optimiser, trajectories and file formats. Never MuJoCo, never GL.
add_library(sfrida_planner
  # core
  src/error.cpp
  src/json_io.cpp
  src/atomic_file.cpp
  src/color.cpp
  src/canvas.cpp
  src/stroke.cpp
  src/brush_model.cpp
  src/plan.cpp
  src/image.cpp
  src/objective.cpp
  # render
  src/render.cpp
  src/render_footprint.cpp
  src/image_losses.cpp
  # objective
  # optimize
  src/color_difference.cpp
  src/palette.cpp
  src/optimize.cpp
  src/rmsprop.cpp
  src/stroke_init.cpp
  # guidance
  src/guidance_frame.cpp
  src/audio_clip.cpp
  src/audio_features.cpp
  src/embedding.cpp
  src/lab_image.cpp
  src/image_descriptors.cpp
  src/sound_encoder.cpp
  src/emotion_model.cpp
  src/speech_prosody.cpp
  src/text_lexicon.cpp
  src/transcriber.cpp
  src/sketch_term.cpp
  src/style_term.cpp
  src/guidance_terms.cpp
  # trajectory
  src/otg_profile.cpp
  src/otg_sync.cpp
  src/brush_path.cpp
  src/path_timing.cpp
  src/trajectory_file.cpp
)
add_library(sfrida::planner ALIAS sfrida_planner)
target_include_directories(sfrida_planner PUBLIC include PRIVATE src)
target_compile_definitions(sfrida_planner PUBLIC SFRIDA_VERSION="${PROJECT_VERSION}")
target_link_libraries(sfrida_planner
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads
  PRIVATE sfrida_warnings PkgConfig::SNDFILE PkgConfig::FFTW3 PkgConfig::SAMPLERATE sfrida_pocketsphinx)
target_include_directories(sfrida_planner SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
