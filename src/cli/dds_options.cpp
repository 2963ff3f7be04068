#include "dds_options.hpp"

namespace tadds::cli {

void add_qos_file_and_domain(CLI::App& sub, DdsOptions& opts) {
  sub.add_option("--qos-file", opts.qos_files,
                 "Fast DDS XML profiles file added to the project's (qos/tadds_qos.xml, or "
                 "$FASTRTPS_DEFAULT_PROFILES_FILE); repeatable; its profiles need names of their own");
  sub.add_option("--peers", opts.peers,
                 "initial peers ADDR[:PORT],...: discovery sent to these hosts instead of multicast (docs/lab.md)")
      ->delimiter(',');
  sub.add_option("--discovery-server", opts.discovery_servers,
                 "ADDR:PORT,...: discover through Fast DDS discovery servers (fast-discovery-server -i 0 -l ADDR -p "
                 "PORT), server id = position")
      ->delimiter(',');
  sub.add_option("--domain", opts.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  sub.add_option("--security", opts.security_dir,
                 "DDS-Security: directory made by scripts/security-init.sh (CAs, governance, one directory per "
                 "identity); the secure participant profiles get their files from it (docs/security.md)")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--identity", opts.identity,
                 "DDS-Security: this process's identity in --security DIR (mins, simu-<id>, align, monitor, ...)");
}

void add_dds_options(CLI::App& sub, DdsOptions& opts) {
  add_qos_file_and_domain(sub, opts);
  sub.add_option("--qos-participant", opts.profiles.participant,
                 "participant profile name (with --security the default is tadds.participant.secure)")
      ->capture_default_str()
      ->each([&opts](const std::string&) { opts.participant_given = true; });
  sub.add_option("--imu-topic", opts.topics.imu, "ImuSample topic name")->capture_default_str();
  sub.add_option("--nav-topic", opts.topics.nav, "NavSolution topic name")->capture_default_str();
  sub.add_option("--alignment-topic", opts.topics.alignment, "AlignmentState topic name")->capture_default_str();
}

void add_profile_option(CLI::App& sub, const std::string& flag, std::string& profile, const std::string& what) {
  sub.add_option(flag, profile, what + " QoS profile name")->capture_default_str();
}

std::vector<std::string> dds_args(const DdsOptions& opts) {
  std::vector<std::string> a = {"--domain",          std::to_string(opts.domain),
                                "--qos-participant", opts.profiles.participant,
                                "--imu-topic",       opts.topics.imu,
                                "--nav-topic",       opts.topics.nav,
                                "--alignment-topic", opts.topics.alignment};
  for (const auto& f : opts.qos_files) a.insert(a.end(), {"--qos-file", f});
  for (const auto& p : opts.peers) a.insert(a.end(), {"--peers", p});
  for (const auto& sv : opts.discovery_servers) a.insert(a.end(), {"--discovery-server", sv});
  if (!opts.security_dir.empty()) a.insert(a.end(), {"--security", opts.security_dir});
  return a;
}

}  // namespace tadds::cli
