#pragma once
// Options every DDS role takes: the QoS file, the domain, a profile name per entity, topic names,
// and the DDS-Security identity (--security DIR --identity NAME; dds_security.hpp uses them).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "tadds/dds/topics.hpp"

namespace tadds::cli {

struct DdsOptions {
  /// --qos-file (repeatable): profile files added to the project's (or FASTRTPS_DEFAULT_PROFILES_FILE)
  std::vector<std::string> qos_files;
  std::vector<std::string> peers;              ///< --peers ADDR[:PORT],...
  std::vector<std::string> discovery_servers;  ///< --discovery-server ADDR:PORT,...
  int domain = 0;
  dds::ProfileNames profiles;
  dds::TopicNames topics;
  std::string security_dir;        ///< --security: a directory of scripts/security-init.sh ("": no security)
  std::string identity;            ///< --identity: the identity in it (mins, simu-<id>, align, monitor, ...)
  bool participant_given = false;  ///< --qos-participant was given (else: the default, secure with --security)
};

/// Adds --qos-file, --domain, --qos-participant and the topic options to `sub`. Endpoint profile
/// options are added by the roles that have that endpoint (add_profile_option).
void add_dds_options(CLI::App& sub, DdsOptions& opts);
/// Only --qos-file, --peers, --discovery-server, --domain, --security and --identity (for tools
/// that choose profiles and topics their own way).
void add_qos_file_and_domain(CLI::App& sub, DdsOptions& opts);
void add_profile_option(CLI::App& sub, const std::string& flag, std::string& profile, const std::string& what);
/// The options of add_dds_options() as arguments for a child `tadds` process (--domain,
/// --qos-participant, the topics, --qos-file, --peers, --discovery-server and --security when given); endpoint profiles
/// and
/// --identity (each child has its own) not included.
std::vector<std::string> dds_args(const DdsOptions& opts);

}  // namespace tadds::cli
