target_sources(tadds_dds PRIVATE
  qos.cpp
  security.cpp
  security_monitor.cpp
  participant.cpp
  convert.cpp
  format.cpp
  publishers.cpp
  alignment_node.cpp)
