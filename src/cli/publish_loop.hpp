#pragma once
// The publishing loop shared by `tadds mins` and `tadds simu`: wait for readers, pace samples by
// their stamps, publish, optionally drop a deterministic fraction (lossy-link tests), report.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>

#include "pacer.hpp"
#include "signals.hpp"
#include "tadds/core/error.hpp"

namespace tadds::cli {

struct PublishOptions {
  std::string speed = "1";
  int wait_readers = 0;
  double wait_timeout_s = 30.0;
  double drop_percent = 0.0;
  std::uint64_t drop_seed = 1;
  double linger_s = 5.0;         ///< max wait for reliable acknowledgments at the end
  double start_at_unix_s = 0.0;  ///< > 0: stamp S is due at this UNIX time + S / speed (see pacer.hpp)
  bool skip_past = false;        ///< with start_at: samples already due at start are not sent (a restart)
  std::string no_match_hint;     ///< appended to the error when no reader matched (no_match_hint())
};

/// Samples written flat out (--speed max) between waits for the readers' acknowledgments.
inline constexpr std::uint64_t kFlatOutBatch = 256;

struct PublishReport {
  std::uint64_t published = 0;
  std::uint64_t dropped = 0;
  std::uint64_t skipped = 0;  ///< already due when this publisher started (skip_past)
  std::uint64_t failed = 0;
  double max_late_s = 0.0;
};

/// A secure participant whose readers have not matched this long after it joined is replaced by
/// a new one (a new GUID, so new handshakes), at most kMaxRejoins times: Fast DDS 2.9.1 can leave
/// the authentication handshake of a pair of participants stalled for good, with no error on
/// either side (docs/security.md). Secure handshakes take 1–3 s on a loaded 2-core machine.
inline constexpr std::chrono::milliseconds kRejoinAfter{4000};
inline constexpr int kMaxRejoins = 2;

/// Waits up to o.wait_timeout_s for o.wait_readers matched readers; `rejoin` (secure participants
/// only, may be empty) replaces the participant and its writers when they have not matched within
/// kRejoinAfter. False when the whole timeout passed.
template <class Publisher>
bool wait_for_readers(Publisher& pub, const PublishOptions& o, const std::string& what,
                      const std::function<void()>& rejoin) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_timeout_s * 1000));
  for (int joins = 0;; ++joins) {
    const bool may_rejoin = rejoin && joins < kMaxRejoins;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now());
    if (left.count() <= 0) return false;
    if (pub.writer().wait_for_readers(o.wait_readers, may_rejoin ? std::min(left, kRejoinAfter) : left)) return true;
    if (!may_rejoin || clock::now() >= deadline) return false;
    spdlog::warn(
        "{}: {} reader(s) not matched {:.0f} s after this secure participant joined (Fast DDS 2.9.1 can leave a "
        "DDS-Security handshake stalled for good): joining again with a new participant ({} of {})",
        what, o.wait_readers, std::chrono::duration<double>(kRejoinAfter).count(), joins + 1, kMaxRejoins);
    rejoin();
  }
}

/// `next()` yields std::optional<Sample>; `publisher.publish(sample)` returns false on failure;
/// `stamp(sample)` gives its TimeNs. `rejoin`: see wait_for_readers.
template <class Publisher, class Next, class Stamp>
PublishReport publish_stream(Publisher& pub, const PublishOptions& o, const std::string& what, Next next, Stamp stamp,
                             const std::function<void()>& rejoin = {}) {
  PublishReport r;
  install_stop_signals();
  if (o.wait_readers > 0) {
    spdlog::info("{}: waiting for {} reader(s)", what, o.wait_readers);
    if (!wait_for_readers(pub, o, what, rejoin))
      throw Error(fmt::format("{}: {} reader(s) did not match within {} s{}{}", what, o.wait_readers, o.wait_timeout_s,
                              o.no_match_hint.empty() ? "" : "; ", o.no_match_hint));
  }
  Pacer pacer(parse_speed(o.speed), o.start_at_unix_s);
  std::mt19937_64 rng(o.drop_seed);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  while (!stop_requested()) {
    auto s = next();
    if (!s) break;
    // A publisher restarted on the common time line joins it where it is now, as a restarted
    // sensor would, instead of sending the past in a burst.
    if (o.skip_past && pacer.overdue_s(stamp(*s)) > 0.05) {
      ++r.skipped;
      continue;
    }
    r.max_late_s = std::max(r.max_late_s, pacer.wait_for(stamp(*s)));
    if (o.drop_percent > 0.0 && u(rng) < o.drop_percent) {
      ++r.dropped;
      continue;
    }
    if (pub.publish(*s))
      ++r.published;
    else
      ++r.failed;
    // Flat out: let the readers acknowledge every kBatch samples, so a burst never overruns the
    // transport's buffers (lost samples would then crawl through heartbeat/NACK repair).
    if (pacer.speed() <= 0.0 && r.published % kFlatOutBatch == 0 &&
        !pub.writer().wait_for_acknowledgments(std::chrono::seconds(10)))
      spdlog::warn("{}: readers did not acknowledge within 10 s", what);
  }
  if (!pub.writer().wait_for_acknowledgments(std::chrono::milliseconds(static_cast<long>(o.linger_s * 1000))))
    spdlog::warn("{}: not every reader acknowledged within {} s", what, o.linger_s);
  spdlog::info(
      "{}: published {}, dropped {} (on purpose), skipped {} (past at start), failed {}, max lateness {:.1f} "
      "ms{}",
      what, r.published, r.dropped, r.skipped, r.failed, r.max_late_s * 1e3,
      stop_requested() ? " (stopped by signal)" : "");
  return r;
}

inline void add_publish_options(CLI::App& sub, PublishOptions& o) {
  sub.add_option("--speed", o.speed, "pace: factor of real time (1 = real time), or 'max' (as fast as readers take it)")
      ->capture_default_str();
  sub.add_option("--wait-readers", o.wait_readers, "wait for N matched readers before publishing")
      ->capture_default_str();
  sub.add_option("--wait-timeout", o.wait_timeout_s, "seconds to wait for those readers")->capture_default_str();
  sub.add_option("--drop-percent", o.drop_percent, "skip this % of samples (deterministic; lossy-link tests)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  sub.add_option("--drop-seed", o.drop_seed, "seed of the drop pattern")->capture_default_str();
  sub.add_option("--start-at", o.start_at_unix_s,
                 "common start: the sample stamped S [s] is due at this UNIX time [s] + S / speed (several "
                 "publishers in step)")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--skip-past", o.skip_past,
               "with --start-at: do not send the samples already due when this process starts (a restarted "
               "publisher joins the common time line where it is now)");
  sub.add_option("--linger", o.linger_s, "seconds to wait at the end for reliable readers to acknowledge")
      ->capture_default_str();
}

}  // namespace tadds::cli
