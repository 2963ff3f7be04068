#pragma once
// Results of a latency experiment: per-case analysis of a SampleStore, the ratios to the
// baselines, and the outputs (text table, JSON summary, raw CSV, histogram CSV). No DDS here:
// what a case is (type, QoS, transport) arrives as CaseInfo plus free-form JSON details.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tadds/latency/driver.hpp"
#include "tadds/latency/stats.hpp"
#include "tadds/latency/store.hpp"

namespace tadds::latency {

/// What a case measures.
enum class Role {
  tadds,         ///< a tadds type with its own project profile: the figure the latency target is about
  matrix,        ///< any other type x QoS combination of the experiment matrix
  baseline_udp,  ///< raw UDP socket ping-pong of the same payload size
  baseline_dds,  ///< plain Fast DDS ping-pong, minimal type (LatencyPing) of the same size
};
const char* to_string(Role r);

struct CaseInfo {
  std::string name;  ///< unique in the experiment, e.g. "shm/ImuSample/tadds.imu" (no commas)
  Role role = Role::matrix;
  std::string type;               ///< e.g. "tadds::ImuSample", "UDP datagram"
  std::size_t payload_bytes = 0;  ///< serialized sample size (CDR incl. encapsulation) or datagram size
  std::string placement;          ///< "inter-process" or "in-process"
  std::string transport;          ///< what carries the data: "UDPv4", "SHM", "intraprocess", ...
  std::string qos_set;            ///< endpoint profile set ("" for UDP)
  std::string baseline_udp;       ///< name of the UDP baseline case to compare with ("" none)
  std::string baseline_dds;       ///< name of the plain DDS baseline case to compare with ("" none)
  /// latency = latency_scale * (recv - intended) - latency_offset_ns. Ping-pong: 0.5 (round trip
  /// / 2), offset 0. One-way measurements on one clock (pipeline latency): 1.0 and the known delay.
  double latency_scale = 0.5;
  double latency_offset_ns = 0.0;
  nlohmann::json details = nlohmann::json::object();  ///< every QoS value, topics, ...
};

/// The default latency histogram: 100 ns to 10 s, 10 log-spaced bins per decade.
Histogram default_histogram();

struct CaseStats {
  std::uint64_t sent = 0;                     ///< measured pings sent (send attempted)
  std::uint64_t received = 0;                 ///< measured pings answered
  std::uint64_t lost = 0;                     ///< sent - received (send failures included)
  std::uint64_t send_failures = 0;            ///< sends the middleware refused
  std::uint64_t warmup = 0;                   ///< warm-up samples sent and dropped
  std::uint64_t handshakes = 0;               ///< handshake pings sent
  std::uint64_t duplicates = 0;               ///< duplicate replies (all phases)
  std::uint64_t unknown = 0;                  ///< replies for pings never sent (all phases)
  std::optional<Summary> latency_ns;          ///< over the answered measured samples
  std::optional<Summary> send_lag_ns;         ///< start - intended: how late the sender called send (measured samples)
  std::optional<Summary> send_call_ns;        ///< sent - start: how long write()/send() took (measured samples)
  Histogram histogram = default_histogram();  ///< of latency_ns
};

/// Latency of one record per `info`'s scale and offset (ns).
inline double latency_of(const SampleRecord& r, const CaseInfo& info) {
  return info.latency_scale * static_cast<double>(r.recv_ns - r.intended_ns) - info.latency_offset_ns;
}

/// Statistics of the measured samples in `store`.
CaseStats analyze(const SampleStore& store, const CaseInfo& info, Histogram histogram = default_histogram());

/// The p50 ratio of a case to its DDS baseline, round by round: the rounds interleave the cases
/// (`--rounds`), so a case and its baseline share each round's machine state, and the spread of
/// their ratio over the rounds is what the noise of the machine does to the figure. Geometric
/// mean and 95 % Student-t interval of the per-round ratios (on their logarithms).
struct RoundRatio {
  std::vector<double> per_round;  ///< p50(case, round k) / p50(baseline, round k), rounds with data in both
  double geo_mean = 0.0;
  double lo = 0.0, hi = 0.0;  ///< 95 % interval (needs >= 2 rounds; else lo = hi = geo_mean)
};

struct CaseResult {
  CaseInfo info;
  std::string status = "ok";  ///< "ok", "skipped" (cannot run in this mode), "failed"
  std::string reason;         ///< why skipped or failed
  CaseStats stats;
  std::vector<RoundOutcome> rounds;
  std::shared_ptr<const SampleStore> store;  ///< null if the case did not run
  std::optional<double> ratio_p50_udp, ratio_p99_udp, ratio_p50_dds, ratio_p99_dds;
  std::optional<RoundRatio> p50_dds_by_round;  ///< with both stores present (not with stats alone)
};

/// Per-round p50 ratio of `c` to `baseline` from their stores (nullopt: a store missing or no
/// round with answered samples in both).
std::optional<RoundRatio> round_ratio(const CaseResult& c, const CaseResult& baseline);

/// The verdict on the latency target for a tadds case: "met" / "NOT met" when the 95 % interval of
/// the per-round ratio lies below / above kTargetRatioP50, "undecided" when it straddles it; with
/// one round (no interval) the pooled ratio decides. "" for a case without a DDS ratio.
std::string target_verdict(const CaseResult& c);

/// Fills the ratios of every case whose baselines ran; throws tadds::Error if a case names a
/// baseline that is not in `cases`.
void compute_ratios(std::vector<CaseResult>& cases);

/// The latency target: p50 within 10 % of the plain DDS baseline on the same transport.
inline constexpr double kTargetRatioP50 = 1.10;

nlohmann::json to_json(const Summary& s);
nlohmann::json to_json(const CaseResult& c);
/// {"tool", "environment", "settings", "cases": [...]} written to `path` (tadds::Error on failure).
void write_summary_json(const std::string& path, const nlohmann::json& environment, const nlohmann::json& settings,
                        const std::vector<CaseResult>& cases);
/// One row per sample of every case that ran: case,round,phase,seq,intended_ns,start_ns,sent_ns,
/// recv_ns,rtt_ns,latency_ns,status (status ok|lost|send_failed; recv/rtt/latency empty when
/// lost; rtt = recv - intended).
void write_raw_csv(const std::string& path, const std::vector<CaseResult>& cases);
/// case,bin_lo_ns,bin_hi_ns,count for every bin of every case (underflow/overflow as -inf/inf).
void write_histogram_csv(const std::string& path, const std::vector<CaseResult>& cases);
/// The human-readable summary table (latency in microseconds) and, below, the ratio table.
std::string format_table(const std::vector<CaseResult>& cases);

}  // namespace tadds::latency
