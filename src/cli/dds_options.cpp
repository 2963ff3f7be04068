#include "dds_options.hpp"

namespace tadds::cli {

void add_qos_file_and_domain(CLI::App& sub, DdsOptions& opts) {
  sub.add_option("--qos-file", opts.qos_file,
                 "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else qos/tadds_qos.xml)");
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
  if (!opts.qos_file.empty()) a.insert(a.end(), {"--qos-file", opts.qos_file});
  if (!opts.security_dir.empty()) a.insert(a.end(), {"--security", opts.security_dir});
  return a;
}

}  // namespace tadds::cli
