#pragma once
// QoS profiles: loading a Fast DDS XML profiles file and looking profiles up by name.
//
// Which file: an explicit path (--qos-file) if given; else FASTRTPS_DEFAULT_PROFILES_FILE if set
// (as Fast DDS users expect); else tadds_qos.xml of this build's source tree, else of the
// installation: <dir of the executable>/../share/tadds/qos (a relocated installation works),
// else <prefix>/share/tadds/qos as configured. More files can add profiles (with()), e.g. the
// latency tool's own or a lab's peer list; a profile name defined twice is an error. A missing
// file, malformed XML (with its line) or an unknown profile name throws tadds::Error naming the
// file(s) and the profile.
//
// Discovery for networks without multicast (set_discovery, from --peers / --discovery-server):
// the participant profile keeps its transports and gets either initial peers (SPDP sent to those
// addresses instead of the multicast group) or the role of a client of Fast DDS discovery servers.
// Like the security files, this is the user's explicit option, and the log says so.
// Fast DDS keeps loaded profiles process-wide, so loading the same file twice is a no-op here.

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tadds/core/error.hpp"
#include "tadds/dds/security.hpp"

namespace tadds::dds {

enum class ProfileKind { participant, data_writer, data_reader, topic };
const char* to_string(ProfileKind kind);

/// How participants find each other (docs/lab.md).
struct Discovery {
  /// Initial peers: "ADDR" (IPv4; the well-known SPDP ports of participant ids 0..3 of the
  /// domain) or "ADDR:PORT" (exactly that port).
  std::vector<std::string> peers;
  /// Discovery servers "ADDR:PORT", server id = position (as `fast-discovery-server -i ID`).
  std::vector<std::string> servers;
  bool empty() const { return peers.empty() && servers.empty(); }
};

/// Throws tadds::Error naming `what` (an option) when an address of `d` is not IPv4[:port].
void validate(const Discovery& d, const std::string& what);

class QosProfiles {
 public:
  /// The file that load(explicit_path) would use, per the order above.
  static std::string resolve_path(const std::string& explicit_path = {});
  /// The tadds default file (source tree, else installed); throws if neither exists.
  static std::string default_file();
  /// A profiles file installed beside tadds_qos.xml (`name`: e.g. "tadds_latency_qos.xml"), by the
  /// same search (`source_path` first); throws naming the places looked at.
  static std::string installed_file(const std::string& name, const std::string& source_path);

  /// Loads (once per process) and indexes the profiles of the resolved file.
  static QosProfiles load(const std::string& explicit_path = {});
  /// The same profiles plus those of another file (loaded once per process, after this one's:
  /// it may use this one's transport descriptors).
  QosProfiles with(const std::string& extra_path) const;

  /// The first file (the one the others add to).
  const std::string& path() const { return paths_.front(); }
  const std::vector<std::string>& paths() const { return paths_; }
  bool has(ProfileKind kind, const std::string& name) const;
  /// Throws tadds::Error if `name` is not a profile of `kind` in the file, listing those that are.
  void require(ProfileKind kind, const std::string& name) const;
  std::vector<std::string> names(ProfileKind kind) const;

  /// Participant QoS of profile `name` as Fast DDS fills it. The one addition: a profile that
  /// enables DDS-Security gets the files of the identity set with set_security (when one is set),
  /// which is the user's explicit choice (--security DIR --identity NAME); a profile that already
  /// names such a file is an error then, and profiles without security stay as they are.
  eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& name) const;

  /// Initial peers or discovery servers for every participant profile (the explicit option).
  void set_discovery(Discovery d) { discovery_ = std::move(d); }
  const Discovery& discovery() const { return discovery_; }
  /// One line: how participant profile `name` discovers ("multicast SPDP (...)", "initial peers
  /// ...", "discovery server ..."), for logs and for the hint of a failed match.
  std::string discovery_text(const std::string& name) const;

  /// The DDS-Security identity whose files the secure participant profiles get.
  void set_security(SecurityIdentity id) { security_ = std::move(id); }
  const std::optional<SecurityIdentity>& security() const { return security_; }

 private:
  static void load_into_fast_dds(const std::string& path);
  void apply_discovery(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name) const;
  std::string files_text() const;
  std::vector<std::string> paths_;
  std::optional<SecurityIdentity> security_;
  Discovery discovery_;
  std::map<ProfileKind, std::vector<std::string>> names_;
};

/// Readable name of a QoS policy id, e.g. "RELIABILITY" (for incompatible-QoS reports).
const char* policy_name(eprosima::fastdds::dds::QosPolicyId_t id);

}  // namespace tadds::dds
