# dds/: participants and QoS profiles, DDS-Security, IDL <-> core conversions, MINS/SIMU
# publishers, the alignment node. On the math's pipeline and config modules, not on sim or study.
tadds_module(dds
  SOURCES qos.cpp security.cpp security_monitor.cpp participant.cpp convert.cpp format.cpp publishers.cpp
          alignment_node.cpp sensor_filter.cpp shm.cpp
  DEPS base pipeline config
  PUBLIC_LIBS tadds_msgs fastrtps fastcdr nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt tinyxml2::tinyxml2 OpenSSL::Crypto)
target_compile_definitions(tadds_dds PRIVATE
  TADDS_SOURCE_QOS_FILE="${TADDS_SOURCE_QOS_DIR}/tadds_qos.xml"
  TADDS_INSTALL_QOS_RELATIVE="${TADDS_INSTALL_QOS_DIR}/tadds_qos.xml"
  TADDS_INSTALL_QOS_FILE="${CMAKE_INSTALL_PREFIX}/${TADDS_INSTALL_QOS_DIR}/tadds_qos.xml")
