#pragma once
// The latest AlignmentState per sensor as a reader sees them, and waits on them (instead of fixed
// sleeps): `tadds run`'s progress and summary, `tadds latency pipeline`'s last states.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>

#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::cli {

class StateWatch {
 public:
  using States = std::map<std::uint32_t, pipeline::AlignmentEstimate>;

  /// From a reader callback (any thread).
  void update(const pipeline::AlignmentEstimate& e) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      latest_[e.sensor_id] = e;
      ++received_;
    }
    cv_.notify_all();
  }
  /// Waits until `done(latest states)` holds; false on timeout.
  bool wait(const std::function<bool(const States&)>& done, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(mu_);
    return cv_.wait_for(lk, timeout, [&] { return done(latest_); });
  }
  States latest() const {
    std::lock_guard<std::mutex> lk(mu_);
    return latest_;
  }
  std::uint64_t received() const {
    std::lock_guard<std::mutex> lk(mu_);
    return received_;
  }

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  States latest_;
  std::uint64_t received_ = 0;
};

}  // namespace tadds::cli
