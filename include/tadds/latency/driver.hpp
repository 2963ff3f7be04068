#pragma once
// The ping side of a latency experiment, independent of the middleware: a PingChannel sends
// numbered pings and reports replies to a SampleStore; run_round() drives one round of one case.
//
// A round: (1) handshake: a ping every handshake_period until one is answered, so discovery
// has completed in both directions; (2) `warmup` samples, sent like the measured ones and
// dropped; (3) the measured samples; (4) a wait of up to reply_timeout for outstanding replies.
// Every ping's phase is kept in the store, so nothing but the measured samples enters the
// statistics.
//
// Modes:
// - fixed rate: open loop. Sample k of the round (warm-up included) is due at t0 + k/rate and
//   sent then whether or not earlier replies came back; its latency is measured from that
//   intended time, so a stall of the sender or the middleware shows as latency of every sample
//   it delayed (no coordinated omission). The sender's own lateness (sent - intended) is kept.
// - flat out: closed loop. Each ping is sent as soon as the previous one was answered (or its
//   reply_timeout passed); intended time = the time the send started.

#include <atomic>
#include <cstdint>
#include <string>

#include "tadds/latency/store.hpp"

namespace tadds::latency {

class PingChannel {
 public:
  virtual ~PingChannel() = default;
  /// Sends ping `seq`; false if the middleware refused it. The channel reports replies to the
  /// SampleStore it was built with (mark_received, on whatever thread it receives on).
  virtual bool send(std::uint64_t seq) = 0;
  /// Empty when the channel can measure (e.g. its writer and reader have matched); else what
  /// is missing, for the error message of a failed handshake.
  virtual std::string not_ready() const { return {}; }
  /// After a round: empty if the channel saw nothing wrong; else what (e.g. two echoes answered).
  virtual std::string check() const { return {}; }
};

enum class Mode { fixed_rate, flat_out };
const char* to_string(Mode m);

struct RunPlan {
  Mode mode = Mode::fixed_rate;
  double rate_hz = 200.0;        ///< fixed rate only
  std::uint64_t samples = 1000;  ///< measured samples per round; 0: use duration_ns
  std::int64_t duration_ns = 0;  ///< measuring time per round when samples == 0
  std::uint64_t warmup = 50;     ///< samples sent and dropped before measuring
  std::int64_t handshake_timeout_ns = 10'000'000'000LL;
  std::int64_t handshake_period_ns = 20'000'000LL;
  std::int64_t reply_timeout_ns = 1'000'000'000LL;  ///< flat out: per ping; both: the final wait
  std::int64_t spin_ns = 100'000;                   ///< fixed rate: spin this long before each send
  const std::atomic<bool>* cancel = nullptr;        ///< set from a signal handler to stop early

  /// Measured samples a round sends in fixed-rate mode (samples, or ceil(duration * rate)).
  std::uint64_t fixed_rate_samples() const;
  /// Upper bound of the samples (all phases) one round can register, for SampleStore sizing;
  /// flat out by duration has no bound: `flat_out_cap` is used.
  std::uint64_t max_samples_per_round(std::uint64_t flat_out_cap) const;
  /// Throws tadds::Error naming the setting at fault.
  void validate() const;
};

struct RoundOutcome {
  bool ok = false;
  std::string error;                 ///< why not ok (handshake timeout, cancelled, ...)
  bool unanswered = false;           ///< no echo came back at all within the handshake timeout
  std::uint64_t first_measured = 0;  ///< measured samples are [first_measured, end)
  std::uint64_t end = 0;
  std::int64_t start_ns = 0;
  std::int64_t end_ns = 0;
};

/// Runs one round of `ch` into `store` (see above). Never throws for a peer that does not
/// answer: the outcome says so.
RoundOutcome run_round(PingChannel& ch, SampleStore& store, const RunPlan& plan, std::uint16_t round);

}  // namespace tadds::latency
