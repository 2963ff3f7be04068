# denoise/: Daubechies banks, DWT, the cascade, the streaming denoiser.
tadds_module(denoise
  SOURCES daubechies.cpp dwt.cpp cascade.cpp imu_checks.cpp shrink_stream.cpp streaming.cpp auto_rule.cpp
  DEPS base
  PRIVATE_LIBS fmt::fmt)
