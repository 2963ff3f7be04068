# pipeline/: MINS buffer and time alignment, the Aligner (one engine translation unit per state
# layout, so they compile in parallel).
tadds_module(pipeline
  SOURCES aligner.cpp vibration_meter.cpp engine_v15.cpp engine_vatt18.cpp engine_vatt21.cpp engine_vatt24.cpp engine_vatt30.cpp
          nav_buffer.cpp
  DEPS base denoise filter
  PRIVATE_LIBS fmt::fmt)
