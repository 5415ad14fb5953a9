# TorchScript plug-ins (docs/plugins.md): learned image, emotion and audio
# encoders behind the guidance interfaces. Only built with libtorch
# (-DSFRIDA_WITH_TORCH); src/torch_models.cpp is the one source that includes it.
# Installed in its own export set: find_package(sfrida COMPONENTS torch).
sfrida_add_library(torch
  SOURCES src/model_sidecar.cpp src/log_mel.cpp src/image_augmentation.cpp src/torch_models.cpp
  PUBLIC sfrida::guidance
  PRIVATE sfrida_libtorch PkgConfig::FFTW3 ${CMAKE_DL_LIBS}
  EXPORT sfridaTorchTargets)
