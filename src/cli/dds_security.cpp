#include "dds_security.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "tadds/core/error.hpp"

namespace tadds::cli {
namespace fs = std::filesystem;

std::string identities_in(const std::string& dir) {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "cert.pem")) ids.push_back(e.path().filename().string());
  std::sort(ids.begin(), ids.end());
  return ids.empty() ? std::string("none") : fmt::format("{}", fmt::join(ids, ", "));
}

namespace {

dds::SecurityIdentity identity_of(const DdsOptions& opts, const std::string& who) {
  if (opts.identity.empty())
    throw Error(
        fmt::format("{}: --security {} needs --identity NAME, the identity of this process (the directory "
                    "holds: {})",
                    who, opts.security_dir, identities_in(opts.security_dir)));
  const dds::SecurityIdentity id{fs::absolute(opts.security_dir).lexically_normal().string(), opts.identity};
  std::error_code ec;
  if (!fs::is_directory(fs::path(id.dir) / id.name, ec))
    throw Error(fmt::format("{}: --identity {}: no such identity in {} (it holds: {})", who, opts.identity, id.dir,
                            identities_in(id.dir)));
  return id;
}

}  // namespace

dds::QosProfiles load_qos(const DdsOptions& opts) {
  const dds::Discovery d{opts.peers, opts.discovery_servers};
  validate(d, "--peers / --discovery-server");
  auto q = dds::QosProfiles::load();
  for (const auto& f : opts.qos_files) q = q.with(f);
  q.set_discovery(d);
  return q;
}

std::string no_match_hint(const dds::QosProfiles& q, const DdsOptions& opts, const std::string& profile) {
  std::string how = q.discovery_text(profile);
  std::string check;
  if (!opts.peers.empty())
    check = "that each peer address is a host running a role, reachable by UDP";
  else if (!opts.discovery_servers.empty())
    check = "that fast-discovery-server runs at that address and port, reachable by UDP, with the same server id";
  else
    check =
        "that multicast passes between the hosts (lab switches often block it: then --peers ADDR,... or "
        "--discovery-server ADDR:PORT, docs/lab.md), that the participant profile leaves the host (the default "
        "tadds.participant.loopback does not; tadds.participant.udp does)";
  return fmt::format(
      "discovery: {}, domain {}; check {}, and that every role uses the same domain, topic names "
      "and a participant profile that discovers the same way",
      how, opts.domain, check);
}

dds::QosProfiles load_profiles(const DdsOptions& opts, const std::string& tool) {
  if (opts.security_dir.empty() && !opts.identity.empty())
    throw Error(fmt::format("{}: --identity {} needs --security DIR (the directory of scripts/security-init.sh)", tool,
                            opts.identity));
  auto q = load_qos(opts);
  if (!opts.security_dir.empty()) q.set_security(identity_of(opts, tool));
  return q;
}

dds::QosProfiles load_role_profiles(DdsOptions& opts, const std::string& role) {
  auto q = load_profiles(opts, role);
  if (opts.security_dir.empty()) return q;
  if (!opts.participant_given) opts.profiles.participant = kSecureParticipantProfile;
  const std::string& profile = opts.profiles.participant;
  const auto pq = q.participant_qos(profile);
  if (!dds::security_enabled(pq))
    throw Error(fmt::format(
        "{}: --security given, but participant profile '{}' of {} does not enable DDS-Security (no {} property): "
        "use a secure profile (tadds.participant.secure, tadds.participant.secure_udp, tadds.participant.secure_lab) "
        "or drop --security",
        role, profile, q.path(), dds::security_property::kAuthPlugin));
  const dds::SecurityFilesInfo f = dds::check_security_files(pq, profile);
  const auto list = [](const std::vector<std::string>& v) {
    return v.empty() ? std::string("nothing") : fmt::format("{}", fmt::join(v, ", "));
  };
  spdlog::info(
      "{}: DDS-Security identity '{}' ({}, certificate valid until {}), permissions {} (valid until {}: publish {}; "
      "subscribe {}); these files of --security {} are added to participant profile '{}' by that option",
      role, q.security()->name, f.subject, f.not_after, f.permissions, f.grant_until, list(f.publish),
      list(f.subscribe), q.security()->dir, profile);
  return q;
}

dds::SecurityEventCallback log_security_events(const std::string& role) {
  return [role](const dds::SecurityEvent& e) {
    if (e.kind == dds::SecurityEvent::Kind::authenticated)
      spdlog::info("{}: {}", role, e.message);
    else
      spdlog::warn("{}: {}", role, e.message);
  };
}

}  // namespace tadds::cli

#ifndef TADDS_SECURITY_INIT_SOURCE
#error "TADDS_SECURITY_INIT_SOURCE must be defined by the build"
#endif
#ifndef TADDS_SECURITY_INIT_INSTALL
#error "TADDS_SECURITY_INIT_INSTALL must be defined by the build"
#endif

namespace tadds::cli {

std::string security_init_script() {
  for (const char* candidate : {TADDS_SECURITY_INIT_SOURCE, TADDS_SECURITY_INIT_INSTALL}) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  throw Error(fmt::format("security-init.sh not found: neither {} nor {} exists", TADDS_SECURITY_INIT_SOURCE,
                          TADDS_SECURITY_INIT_INSTALL));
}

int run_security_init(const std::vector<std::string>& args, const std::string& log_path) {
  const std::string script = security_init_script();
  std::vector<std::string> argv{"/bin/bash", script};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(fmt::format("cannot start {}: {}", script, std::strerror(errno)));
  if (pid == 0) {
    if (!log_path.empty()) {
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
    }
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

}  // namespace tadds::cli
