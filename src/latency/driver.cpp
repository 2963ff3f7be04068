#include "tadds/latency/driver.hpp"

#include <fmt/format.h>

#include <cmath>

#include "tadds/core/error.hpp"

namespace tadds::latency {

const char* to_string(Mode m) {
  return m == Mode::fixed_rate ? "fixed-rate" : "flat-out";
}

std::uint64_t RunPlan::fixed_rate_samples() const {
  if (samples > 0) return samples;
  return static_cast<std::uint64_t>(std::ceil(static_cast<double>(duration_ns) * 1e-9 * rate_hz - 1e-9));
}

std::uint64_t RunPlan::max_samples_per_round(std::uint64_t flat_out_cap) const {
  const std::uint64_t handshakes = static_cast<std::uint64_t>(handshake_timeout_ns / handshake_period_ns) + 2;
  std::uint64_t measured = samples;
  if (samples == 0) measured = mode == Mode::fixed_rate ? fixed_rate_samples() : flat_out_cap;
  return handshakes + warmup + measured;
}

void RunPlan::validate() const {
  if (mode == Mode::fixed_rate && !(rate_hz > 0.0 && rate_hz <= 1e6))
    throw Error(fmt::format("rate_hz = {}: must be in (0, 1e6]", rate_hz));
  if (samples == 0 && duration_ns <= 0) throw Error("neither a sample count nor a duration given (samples = 0)");
  if (handshake_period_ns <= 0 || handshake_timeout_ns <= 0) throw Error("handshake period and timeout must be > 0");
  if (reply_timeout_ns <= 0) throw Error(fmt::format("reply_timeout = {} ns: must be > 0", reply_timeout_ns));
  if (spin_ns < 0) throw Error("spin time must be >= 0");
}

namespace {

bool cancelled(const RunPlan& p) {
  return p.cancel != nullptr && p.cancel->load();
}

void send_one(PingChannel& ch, SampleStore& store, Phase phase, std::uint16_t round, std::int64_t intended) {
  const std::uint64_t seq = store.begin_send(phase, round, intended);
  const std::int64_t start = now_ns();
  const bool ok = ch.send(seq);
  store.set_sent(seq, start, now_ns(), ok);
}

}  // namespace

RoundOutcome run_round(PingChannel& ch, SampleStore& store, const RunPlan& plan, std::uint16_t round) {
  plan.validate();
  RoundOutcome out;
  out.start_ns = now_ns();

  // (1) Handshake: until one ping comes back, discovery is not complete in both directions.
  const std::int64_t hs_deadline = out.start_ns + plan.handshake_timeout_ns;
  const std::uint64_t hs_first = store.size();
  bool answered = false;
  while (!answered) {
    if (cancelled(plan)) {
      out.error = "cancelled";
      return out;
    }
    const std::int64_t t = now_ns();
    if (t >= hs_deadline) {
      const std::string why = ch.not_ready();
      out.error = fmt::format("no echo answered within {:.1f} s{}", plan.handshake_timeout_ns * 1e-9,
                              why.empty() ? std::string() : " (" + why + ")");
      out.unanswered = true;
      return out;
    }
    const std::uint64_t seq = store.size();
    send_one(ch, store, Phase::handshake, round, t);
    answered = store.wait_received(seq, std::min(t + plan.handshake_period_ns, hs_deadline));
    for (std::uint64_t s = hs_first; s < seq && !answered; ++s) answered = store.received(s);  // a late reply counts
  }

  // (2) warm-up and (3) measured samples.
  const std::uint64_t warmup = plan.warmup;
  if (plan.mode == Mode::fixed_rate) {
    const std::uint64_t n = warmup + plan.fixed_rate_samples();
    const double period_ns = 1e9 / plan.rate_hz;
    const std::int64_t t0 = now_ns() + static_cast<std::int64_t>(period_ns);
    for (std::uint64_t k = 0; k < n; ++k) {
      if (cancelled(plan)) {
        out.error = "cancelled";
        return out;
      }
      const std::int64_t due = t0 + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * period_ns));
      sleep_until_ns(due, plan.spin_ns);
      if (k == warmup) out.first_measured = store.size();
      send_one(ch, store, k < warmup ? Phase::warmup : Phase::measured, round, due);
    }
    if (warmup == n) out.first_measured = store.size();
  } else {
    std::int64_t measure_end = 0;
    for (std::uint64_t k = 0;; ++k) {
      if (cancelled(plan)) {
        out.error = "cancelled";
        return out;
      }
      const bool measuring = k >= warmup;
      if (k == warmup) {
        out.first_measured = store.size();
        measure_end = now_ns() + plan.duration_ns;
      }
      if (measuring) {
        if (plan.samples > 0 && k - warmup >= plan.samples) break;
        if (plan.samples == 0 && now_ns() >= measure_end) break;
      }
      const std::int64_t t = now_ns();
      const std::uint64_t seq = store.size();
      send_one(ch, store, measuring ? Phase::measured : Phase::warmup, round, t);
      store.wait_received(seq, t + plan.reply_timeout_ns);
    }
  }
  out.end = store.size();

  // (4) Outstanding replies.
  store.wait_all_received(out.first_measured, out.end, now_ns() + plan.reply_timeout_ns);
  out.end_ns = now_ns();
  out.error = ch.check();
  out.ok = out.error.empty();
  return out;
}

}  // namespace tadds::latency
