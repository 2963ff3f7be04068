#pragma once
// Paces time-stamped samples against the wall clock: sample k is released at
// start + (stamp_k - stamp_0) / speed, where start is the moment the first sample comes — or, with
// a common start time (start_at_unix_s > 0, system clock), sample k is due at
// start_at + stamp_k / speed, so several publishers started separately (`tadds run` starts the MINS
// and the SIMUs as processes) stay in step on the stamps' time base. speed <= 0 means "as fast as
// the readers take it" (from start_at, when given: publishers flat out still begin together).
// Stamps drive everything downstream, so pacing changes timing, never results.
#include <chrono>
#include <thread>

#include "tadds/core/types.hpp"

namespace tadds::cli {

class Pacer {
 public:
  explicit Pacer(double speed, double start_at_unix_s = 0.0) : speed_(speed) {
    if (start_at_unix_s > 0.0) {
      // Map the system-clock start onto the steady clock once; from then on only the steady clock.
      const double now_unix =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      started_ = true;
      start_pending_ = true;
      common_start_ = true;
      t0_ = 0;
      wall0_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                      std::chrono::duration<double>(start_at_unix_s - now_unix));
    }
  }
  /// Sleeps until the sample stamped `stamp_ns` is due. Returns how late it was released [s].
  double wait_for(core::TimeNs stamp_ns) {
    if (speed_ <= 0.0) {
      if (start_pending_) std::this_thread::sleep_until(wall0_);
      start_pending_ = false;
      return 0.0;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      t0_ = stamp_ns;
      wall0_ = now;
      return 0.0;
    }
    const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(core::ns_to_s(stamp_ns - t0_) / speed_));
    if (due > now) {
      std::this_thread::sleep_until(due);
      return 0.0;
    }
    return std::chrono::duration<double>(now - due).count();
  }
  /// How long ago the sample stamped `stamp_ns` was due [s] (<= 0: not yet), without waiting.
  /// Only with a common start time and a speed (else 0: nothing is ever overdue).
  double overdue_s(core::TimeNs stamp_ns) const {
    if (speed_ <= 0.0 || !common_start_) return 0.0;
    const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(core::ns_to_s(stamp_ns - t0_) / speed_));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - due).count();
  }
  double speed() const { return speed_; }

 private:
  double speed_;
  bool started_ = false;
  bool start_pending_ = false;  ///< flat out with a start time: wait for it once
  bool common_start_ = false;   ///< a common start time was given
  core::TimeNs t0_ = 0;
  std::chrono::steady_clock::time_point wall0_;
};

/// Parses "--speed": a positive factor, or "max".
double parse_speed(const std::string& s);

}  // namespace tadds::cli
