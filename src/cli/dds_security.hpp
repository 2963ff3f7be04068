#pragma once
// DDS-Security for the tadds commands: the QoS profiles with the identity of --security DIR
// --identity NAME attached, the participant profile a role uses with it, the log line that says
// which files a participant uses, and the security events in the log (docs/security.md).
#include <string>
#include <vector>

#include "dds_options.hpp"
#include "tadds/dds/qos.hpp"
#include "tadds/dds/security.hpp"

namespace tadds::cli {

/// With --security, a role's default participant profile (loopback only: SHM + UDPv4 127.0.0.1).
inline constexpr const char* kSecureParticipantProfile = "tadds.participant.secure";

/// The profiles a command uses: the project's file (FASTRTPS_DEFAULT_PROFILES_FILE if set), every
/// --qos-file added in order, and the discovery of --peers / --discovery-server.
dds::QosProfiles load_qos(const DdsOptions& opts);

/// What to check when `who` matched nothing: the discovery mode of participant `profile`, the
/// domain, and the options that change them.
std::string no_match_hint(const dds::QosProfiles& q, const DdsOptions& opts, const std::string& profile);

/// The QoS profiles of --qos-file for a role with one participant. With --security DIR --identity
/// NAME: the identity is attached (QosProfiles::set_security), the participant profile defaults to
/// tadds.participant.secure (opts.profiles.participant is set), must enable DDS-Security, and every
/// file is checked now (tadds::Error naming the file and the reason); one log line says which
/// identity and files `role` uses and that --security added them. Without --security a secure
/// profile fails when its participant is created (no files named).
dds::QosProfiles load_role_profiles(DdsOptions& opts, const std::string& role);

/// The QoS profiles for a tool with several participant profiles (tadds latency): the identity is
/// attached when --security is given, only the secure profiles take it.
dds::QosProfiles load_profiles(const DdsOptions& opts, const std::string& tool);

/// The identities a directory of scripts/security-init.sh holds ("mins, simu-1, ..."), for messages.
std::string identities_in(const std::string& dir);

/// Logs security events: failures and denials as warnings, authentications at info.
dds::SecurityEventCallback log_security_events(const std::string& role);

}  // namespace tadds::cli

namespace tadds::cli {

/// The path of scripts/security-init.sh (this build's source tree, else the installed copy);
/// throws tadds::Error naming both places if neither exists.
std::string security_init_script();

/// Runs security-init.sh with `args` (its output to this process's stdout / stderr, or to
/// `log_path` if given); returns its exit code.
int run_security_init(const std::vector<std::string>& args, const std::string& log_path = {});

}  // namespace tadds::cli
