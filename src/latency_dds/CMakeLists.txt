# latency_dds/: the DDS half of `tadds latency` (ping and echo endpoints, the experiment matrix
# and its baselines) and its own QoS profiles (qos/tadds_latency_qos.xml). Internal (not
# installed): the CLI and the tests link it.
tadds_generate_idl(TARGET tadds_latency_msgs INCLUDE_PREFIX tadds/latency_msg NO_INSTALL
  FILES ${PROJECT_SOURCE_DIR}/idl/latency/LatencyPing.idl)
tadds_module(latency_dds NO_INSTALL
  SOURCES pingpong.cpp experiment.cpp
  DEPS base dds latency
  PUBLIC_LIBS tadds_latency_msgs
  PRIVATE_LIBS fmt::fmt)
target_compile_definitions(tadds_latency_dds PRIVATE
  TADDS_SOURCE_LATENCY_QOS_FILE="${TADDS_SOURCE_QOS_DIR}/tadds_latency_qos.xml")
