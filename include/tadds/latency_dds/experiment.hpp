#pragma once
// A `tadds latency` experiment: the matrix (transports x types x QoS sets), the baselines each
// case is compared with, the ping side that measures and the pong side that echoes.
//
// Both sides build the same case list from the same Matrix (build_cases), so a pong started on
// another host with the same options serves exactly the topics the ping side uses. Topic names:
//   <prefix>/<ipc|inproc>/<participant profile>/<type>/<qos set>/{ping,pong}
//
// Baselines, measured in the same run (so ratios are honest on a noisy machine):
// - UDP: a raw UDP socket ping-pong of the same payload size as the case's serialized sample,
//   one per (placement, size);
// - DDS: LatencyPing of the same serialized size over the same transport (same participant
//   profile and placement), with the plain profile set of the same reliability kind:
//   tadds.latency.reliable or tadds.latency.best_effort (keep last 1, volatile, data-sharing off).

#include <atomic>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tadds/latency/report.hpp"
#include "tadds/latency_dds/pingpong.hpp"

namespace tadds::dds::latency {

/// The latency tool's own QoS profiles file (qos/tadds_latency_qos.xml: its ping-pong endpoint
/// and baseline profiles), loaded after the component's: source tree, else installed.
std::string latency_qos_file();

/// Where the echo runs and over which participant profile.
struct TransportSpec {
  std::string label;  ///< short name used in case names: "udp", "shm", "intraprocess", or as given
  bool in_process = false;
  std::string participant_profile;
  std::string placement_tag() const { return in_process ? "inproc" : "ipc"; }
};

/// "udp" (= ipc:tadds.participant.loopback_udp), "shm" (= ipc:tadds.participant.shm),
/// "loopback" (= ipc:tadds.participant.loopback), "intraprocess" (= inproc:tadds.participant.loopback),
/// "lab" (= ipc:tadds.latency.participant.lab), "secure-auth" / "secure-sign" / "secure-encrypt"
/// (= ipc:tadds.latency.participant.secure_auth|sign|encrypt: DDS-Security over loopback UDPv4 with
/// the protection the governance of `security-init.sh --latency` gives them; they need
/// Matrix::security), or "ipc:PROFILE" / "inproc:PROFILE".
TransportSpec parse_transport_spec(const std::string& text);

/// Profile sets of the plain DDS baselines.
inline constexpr const char* kPlainReliable = "tadds.latency.reliable";
inline constexpr const char* kPlainBestEffort = "tadds.latency.best_effort";

struct Matrix {
  std::vector<std::string> qos_files;  ///< added to the project's profiles (both sides load the same)
  Discovery discovery;                 ///< initial peers or discovery servers (both sides)
  int domain = 0;
  std::vector<TransportSpec> transports;
  std::vector<TypeSpec> types;
  /// Profile set names (".writer"/".reader" appended); "auto": the type's own project set
  /// (tadds.imu.low_latency, tadds.nav, tadds.alignment; ping: tadds.latency.reliable).
  std::vector<std::string> qos_sets{"auto"};
  bool baseline_udp = true;
  bool baseline_dds = true;
  std::string topic_prefix = "tadds/latency";
  /// DDS-Security identity of the secure participant profiles (both sides: `latency` of
  /// scripts/security-init.sh --latency); the plain profiles stay plain.
  std::optional<SecurityIdentity> security;

  /// Throws tadds::Error for an empty list, a duplicate transport or a bad prefix.
  void validate() const;
};

enum class CaseKind { dds, udp };

struct CaseSpec {
  tadds::latency::CaseInfo info;
  CaseKind kind = CaseKind::dds;
  TypeSpec type;
  TransportSpec transport;
  Endpoints endpoints;      ///< dds only
  std::string skip_reason;  ///< not empty: this case cannot run (the reason goes into the report)
};

/// The cases of `m` in report order: per transport the tadds and matrix cases, then that
/// transport's DDS baselines; the UDP baselines last. `lookup` is any participant of this process
/// (for reading profile QoS); `same_host`: the echo runs on this host (labels SHM/data-sharing).
/// Throws tadds::Error naming a missing profile.
std::vector<CaseSpec> build_cases(const Matrix& m, Participant& lookup, bool same_host);

struct PingSettings {
  tadds::latency::RunPlan plan;
  std::uint32_t rounds = 1;                      ///< each case's samples split over this many interleaved rounds
  std::uint64_t flat_out_cap = 5'000'000;        ///< flat out by duration: most samples one round may send
  std::string udp_peer;                          ///< "host:port" of the inter-process UDP echo
  bool same_host = true;                         ///< the pong runs on this host
  Handoff ipc_echo_handoff = Handoff::listener;  ///< what the pong side uses (for the report)
  bool verbose = true;                           ///< progress lines on `log`
  /// Order of the cases within a round: shuffled anew each round (seeded by order_seed and the
  /// round), so that no case always runs right after another one (e.g. the one whose deadline
  /// timers keep firing once it is idle) or always first; false: matrix order every round.
  bool shuffle_rounds = true;
  std::uint64_t order_seed = 1;
};

struct PingRun {
  std::vector<tadds::latency::CaseResult> results;
  nlohmann::json environment;
  nlohmann::json settings;
  bool all_ok = true;  ///< every case that could run completed its rounds
};

/// Measures every case of `m` (see RunPlan for the procedure). Inter-process cases need a pong
/// serving `m` (serve_pong); in-process cases bring their own echo (thread hand-off).
PingRun run_ping(const Matrix& m, const PingSettings& s, const std::atomic<bool>* cancel, std::ostream& log);

struct PongSettings {
  std::string udp_bind = "127.0.0.1";
  std::uint16_t udp_port = 17400;  ///< 0: any free port (reported on the ready line)
  Handoff handoff = Handoff::listener;
  int ready_fd = -1;  ///< >= 0: write "READY udp_port=N cases=M" there once serving
};

/// Serves (echoes) every inter-process case of `m` until `stop` is set.
void serve_pong(const Matrix& m, const PongSettings& s, const std::atomic<bool>& stop, std::ostream& log);

}  // namespace tadds::dds::latency
