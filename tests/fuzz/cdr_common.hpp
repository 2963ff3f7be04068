#pragma once
// The alignment participant without DDS, for the CDR fuzz targets. A sample arrives as Fast DDS
// hands it to the type support: a serialized payload (encapsulation header, then CDR) in a buffer
// of exactly its size, deserialized by the type support the node registers (dds::TypeSupportOf),
// converted by dds::from_msg and handled as src/dds/alignment_node.cpp handles a taken sample:
// MINS solutions of the first source followed and kept as history, one Aligner per station of
// the installation created at the station's first SIMU sample (resumed from the newest
// AlignmentState seen for it, within resume_max_age_s), each estimate converted by dds::to_msg and
// serialized as it is published. The node's input checks are the Aligner's (push_nav, push_imu).
//
// Checks beyond crashes: the conversions are exact both ways (to_msg(from_msg(m)) serializes to
// the bytes of m), and every estimate serializes.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "fuzz_common.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/types.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::fuzz {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

template <class T>
typename dds::TypeSupportOf<T>::type& type_support() {
  static typename dds::TypeSupportOf<T>::type ts;
  return ts;
}

/// Deserializes `n` payload bytes as the DataReader would; false for a payload it refuses.
template <class T>
bool deserialize(const std::uint8_t* p, std::size_t n, T& out) {
  Payload payload(static_cast<std::uint32_t>(n));
  if (n > 0) std::memcpy(payload.data, p, n);
  payload.length = static_cast<std::uint32_t>(n);
  return type_support<T>().deserialize(&payload, &out);
}

template <class T>
std::vector<std::uint8_t> serialize(const T& m) {
  auto& ts = type_support<T>();
  T copy = m;
  Payload payload(ts.getSerializedSizeProvider(&copy)());
  check(ts.serialize(&copy, &payload), "a sample that does not serialize");
  return {payload.data, payload.data + payload.length};
}

/// The conversions lose nothing: back to the message, the sample serializes to the same bytes.
inline void check_round_trip(const tadds::ImuSample& m) {
  check(serialize(dds::to_msg(dds::from_msg(m), m.sensor_id())) == serialize(m), "ImuSample conversion not exact");
}
inline void check_round_trip(const tadds::NavSolution& m) {
  check(serialize(dds::to_msg(dds::from_msg(m), m.source_id())) == serialize(m), "NavSolution conversion not exact");
}
/// (The producer is the publishing node's name, not part of the estimate: the node sets it.)
inline void check_round_trip(const tadds::AlignmentState& m) {
  tadds::AlignmentState back = dds::to_msg(dds::from_msg(m));
  back.producer(m.producer());
  check(serialize(back) == serialize(m), "AlignmentState conversion not exact");
}

/// An input as samples: each is one length byte, then that many payload bytes (the last one may
/// be short: a truncated payload).
class Frames {
 public:
  Frames(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool next(const std::uint8_t*& payload, std::size_t& n) {
    if (p_ >= end_) return false;
    const std::size_t want = *p_++;
    n = std::min(want, static_cast<std::size_t>(end_ - p_));
    payload = p_;
    p_ += n;
    return true;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// 0.5 s of the built-in scenario, simulated once: the paper's installation (sensor_id 1 at
/// 200 Hz, the MINS at 100 Hz) and its MINS and SIMU streams, the valid half of a fuzzed run.
struct Flight {
  config::Installation installation;
  std::vector<core::NavSample> nav;
  std::vector<core::ImuIncrement> imu;
  // As messages of their sources: MINS source_id 0, SIMU sensor_id 1.
  std::vector<tadds::NavSolution> nav_msgs;
  std::vector<tadds::ImuSample> imu_msgs;
  /// config::aligner_config of each station without a prior: the same for every input, and most
  /// of an input's time if made anew (the tuning's Markov models).
  std::map<std::uint32_t, pipeline::AlignerConfig> cold;
};

inline const Flight& flight() {
  static const Flight f = [] {
    sim::Scenario s = sim::default_scenario();
    s.flight.segments.resize(1);
    s.flight.segments[0] = sim::Segment{};
    s.flight.segments[0].duration_s = 0.5;
    sim::SimOptions opt;
    opt.simu_truth = false;
    opt.imu_ideal = false;
    const sim::SimResult r = sim::simulate(s, 1, opt);
    Flight out{s.installation, r.mins, r.simu.front().imu, {}, {}, {}};
    for (const auto& n : out.nav) out.nav_msgs.push_back(dds::to_msg(n, 0));
    for (const auto& i : out.imu) out.imu_msgs.push_back(dds::to_msg(i, 1));
    for (const std::uint32_t id : out.installation.sensor_ids())
      out.cold.emplace(id, config::aligner_config(out.installation, id));
    return out;
  }();
  return f;
}

/// What the alignment node does with taken samples (the header comment).
class Node {
 public:
  explicit Node(const Flight& f) : inst_(f.installation), cold_(f.cold) {}

  void nav(const tadds::NavSolution& m) {
    const core::NavSample s = dds::from_msg(m);
    if (!mins_source_) mins_source_ = inst_.mins.source_id ? *inst_.mins.source_id : m.source_id();
    if (m.source_id() != *mins_source_) return;
    const bool in_order = history_.empty() || s.stamp_ns > history_.back().stamp_ns;
    const bool finite = std::isfinite(s.lat_rad) && std::isfinite(s.lon_rad) && std::isfinite(s.h_m) &&
                        s.vel_n_mps.allFinite() && s.q_an.coeffs().allFinite() && s.omega_ia_a_radps.allFinite() &&
                        s.f_a_mps2.allFinite();
    if (in_order && finite) {
      history_.push_back(s);
      while (core::ns_to_s(history_.back().stamp_ns) - core::ns_to_s(history_.front().stamp_ns) > kHistoryS)
        history_.pop_front();
    }
    for (auto& [id, a] : aligners_) a->push_nav(s);
  }

  void imu(const tadds::ImuSample& m) {
    const core::ImuIncrement s = dds::from_msg(m);
    pipeline::Aligner* a = aligner(m.sensor_id(), s.stamp_ns);
    if (a != nullptr) a->push_imu(s);
  }

  void state(const tadds::AlignmentState& m) {
    const pipeline::AlignmentEstimate e = dds::from_msg(m);
    const auto it = states_.find(e.sensor_id);
    if (it == states_.end())
      states_.emplace(e.sensor_id, e);
    else if (it->second.stamp_ns <= e.stamp_ns)
      it->second = e;
  }

  void finish() {
    for (auto& [id, a] : aligners_) a->finish();
  }

  std::size_t estimates() const { return estimates_; }
  bool aligned(std::uint32_t id) const { return aligners_.count(id) > 0; }

 private:
  static constexpr double kHistoryS = 30.0;       // AlignmentNodeConfig::nav_history_s
  static constexpr double kResumeMaxAgeS = 60.0;  // AlignmentNodeConfig::resume_max_age_s

  pipeline::Aligner* aligner(std::uint32_t id, core::TimeNs first_ns) {
    const auto it = aligners_.find(id);
    if (it != aligners_.end()) return it->second.get();
    if (unknown_.count(id) || !inst_.find(id)) {
      unknown_.insert(id);
      return nullptr;
    }
    std::optional<config::StationPrior> prior;
    const auto st = states_.find(id);
    if (st != states_.end()) {
      const double age_s = std::fabs(core::ns_to_s(first_ns) - core::ns_to_s(st->second.stamp_ns));
      if (age_s <= kResumeMaxAgeS) prior = config::resume_prior(st->second, inst_.station(id));
    }
    std::unique_ptr<pipeline::Aligner> a;
    try {
      a = std::make_unique<pipeline::Aligner>(prior ? config::aligner_config(inst_, id, &*prior) : cold_.at(id));
    } catch (const Error&) {
      unknown_.insert(id);  // the node logs the bad configuration and skips the sensor from then on
      return nullptr;
    }
    a->set_estimate_callback([this](const pipeline::AlignmentEstimate& e) {
      ++estimates_;
      (void)serialize(dds::to_msg(e));
    });
    for (const core::NavSample& n : history_) a->push_nav(n);
    return aligners_.emplace(id, std::move(a)).first->second.get();
  }

  const config::Installation& inst_;
  const std::map<std::uint32_t, pipeline::AlignerConfig>& cold_;
  std::optional<std::uint32_t> mins_source_;
  std::deque<core::NavSample> history_;
  std::map<std::uint32_t, pipeline::AlignmentEstimate> states_;
  std::map<std::uint32_t, std::unique_ptr<pipeline::Aligner>> aligners_;
  std::set<std::uint32_t> unknown_;
  std::size_t estimates_ = 0;
};

}  // namespace tadds::fuzz
