#include "tadds/latency/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"

namespace tadds::latency {

const char* to_string(Role r) {
  switch (r) {
    case Role::tadds:
      return "tadds";
    case Role::matrix:
      return "matrix";
    case Role::baseline_udp:
      return "baseline-udp";
    case Role::baseline_dds:
      return "baseline-dds";
  }
  return "?";
}

Histogram default_histogram() {
  return Histogram::log_spaced(100.0, 1e10, 10);
}

CaseStats analyze(const SampleStore& store, const CaseInfo& info, Histogram histogram) {
  CaseStats st;
  st.histogram = std::move(histogram);
  std::vector<double> lat, lag, call;
  for (std::uint64_t i = 0; i < store.size(); ++i) {
    const SampleRecord r = store.record(i);
    if (r.phase == Phase::handshake) {
      ++st.handshakes;
      continue;
    }
    if (r.phase == Phase::warmup) {
      ++st.warmup;
      continue;
    }
    ++st.sent;
    if (r.send_failed) ++st.send_failures;
    lag.push_back(static_cast<double>(r.start_ns - r.intended_ns));
    call.push_back(static_cast<double>(r.sent_ns - r.start_ns));
    if (r.recv_ns == 0) continue;
    ++st.received;
    const double l = latency_of(r, info);
    lat.push_back(l);
    st.histogram.add(l);
  }
  st.lost = st.sent - st.received;
  st.duplicates = store.duplicates();
  st.unknown = store.unknown();
  if (!lat.empty()) st.latency_ns = summarize(std::move(lat), info.name + ": latency");
  if (!lag.empty()) st.send_lag_ns = summarize(std::move(lag), info.name + ": send lag");
  if (!call.empty()) st.send_call_ns = summarize(std::move(call), info.name + ": send call");
  return st;
}

namespace {

/// Two-sided 95 % Student-t quantile for `dof` degrees of freedom.
double t975(std::size_t dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                 2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                 2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof >= 1 && dof <= 30) return table[dof - 1];
  const double z = 1.959964, d = static_cast<double>(dof);
  return z + (z * z * z + z) / (4.0 * d);  // Cornish-Fisher, < 0.1 % off beyond 30
}

/// p50 of the answered measured samples per round (rounds without any: absent).
std::map<std::uint16_t, double> p50_by_round(const CaseResult& c) {
  std::map<std::uint16_t, std::vector<double>> lat;
  for (std::uint64_t i = 0; i < c.store->size(); ++i) {
    const SampleRecord r = c.store->record(i);
    if (r.phase != Phase::measured || r.recv_ns == 0) continue;
    lat[r.round].push_back(latency_of(r, c.info));
  }
  std::map<std::uint16_t, double> out;
  for (auto& [k, v] : lat) out[k] = summarize(std::move(v), c.info.name + ": round p50").p50;
  return out;
}

}  // namespace

std::optional<RoundRatio> round_ratio(const CaseResult& c, const CaseResult& baseline) {
  if (!c.store || !baseline.store) return std::nullopt;
  const auto a = p50_by_round(c), b = p50_by_round(baseline);
  RoundRatio rr;
  std::vector<double> logs;
  for (const auto& [k, pa] : a) {
    const auto it = b.find(k);
    if (it == b.end() || !(it->second > 0.0) || !(pa > 0.0)) continue;
    rr.per_round.push_back(pa / it->second);
    logs.push_back(std::log(pa / it->second));
  }
  if (logs.empty()) return std::nullopt;
  const double n = static_cast<double>(logs.size());
  double mean = 0.0;
  for (double x : logs) mean += x / n;
  rr.geo_mean = rr.lo = rr.hi = std::exp(mean);
  if (logs.size() >= 2) {
    double ss = 0.0;
    for (double x : logs) ss += (x - mean) * (x - mean);
    const double half = t975(logs.size() - 1) * std::sqrt(ss / (n - 1.0) / n);
    rr.lo = std::exp(mean - half);
    rr.hi = std::exp(mean + half);
  }
  return rr;
}

std::string target_verdict(const CaseResult& c) {
  if (c.info.role != Role::tadds || !c.ratio_p50_dds) return "";
  if (c.p50_dds_by_round && c.p50_dds_by_round->per_round.size() >= 2) {
    const RoundRatio& r = *c.p50_dds_by_round;
    if (r.hi <= kTargetRatioP50) return "met";
    if (r.lo > kTargetRatioP50) return "NOT met";
    return "undecided";
  }
  return *c.ratio_p50_dds <= kTargetRatioP50 ? "met" : "NOT met";
}

void compute_ratios(std::vector<CaseResult>& cases) {
  std::map<std::string, const CaseResult*> by_name;
  for (const auto& c : cases) by_name[c.info.name] = &c;
  auto find = [&](const CaseResult& c, const std::string& name) -> const CaseResult* {
    if (name.empty()) return nullptr;
    auto it = by_name.find(name);
    if (it == by_name.end())
      throw Error(fmt::format("case '{}': its baseline '{}' is not part of the experiment", c.info.name, name));
    const CaseResult* b = it->second;
    return b->stats.latency_ns ? b : nullptr;
  };
  for (auto& c : cases) {
    if (!c.stats.latency_ns) continue;
    const auto& s = *c.stats.latency_ns;
    if (const CaseResult* b = find(c, c.info.baseline_udp)) {
      c.ratio_p50_udp = s.p50 / b->stats.latency_ns->p50;
      c.ratio_p99_udp = s.p99 / b->stats.latency_ns->p99;
    }
    if (const CaseResult* b = find(c, c.info.baseline_dds)) {
      c.ratio_p50_dds = s.p50 / b->stats.latency_ns->p50;
      c.ratio_p99_dds = s.p99 / b->stats.latency_ns->p99;
      c.p50_dds_by_round = round_ratio(c, *b);
    }
  }
}

nlohmann::json to_json(const Summary& s) {
  return {{"count", s.count}, {"min", s.min}, {"p50", s.p50},   {"p90", s.p90},    {"p99", s.p99},
          {"p99_9", s.p999},  {"max", s.max}, {"mean", s.mean}, {"stdev", s.stdev}};
}

namespace {
nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json to_json(const CaseResult& c) {
  const auto& i = c.info;
  const auto& st = c.stats;
  nlohmann::json j = {
      {"name", i.name},
      {"role", to_string(i.role)},
      {"status", c.status},
      {"reason", c.reason},
      {"type", i.type},
      {"payload_bytes", i.payload_bytes},
      {"placement", i.placement},
      {"transport", i.transport},
      {"qos_set", i.qos_set},
      {"baseline_udp", i.baseline_udp},
      {"baseline_dds", i.baseline_dds},
      {"latency_definition", fmt::format("{} * (recv - intended send) - {} ns", i.latency_scale, i.latency_offset_ns)},
      {"details", i.details}};
  j["samples"] = {{"sent", st.sent},
                  {"received", st.received},
                  {"lost", st.lost},
                  {"send_failures", st.send_failures},
                  {"warmup_dropped", st.warmup},
                  {"handshakes", st.handshakes},
                  {"duplicate_replies", st.duplicates},
                  {"unknown_replies", st.unknown}};
  j["latency_ns"] = st.latency_ns ? to_json(*st.latency_ns) : nlohmann::json(nullptr);
  j["send_lag_ns"] = st.send_lag_ns ? to_json(*st.send_lag_ns) : nlohmann::json(nullptr);
  j["send_call_ns"] = st.send_call_ns ? to_json(*st.send_call_ns) : nlohmann::json(nullptr);
  j["histogram"] = {{"edges_ns", st.histogram.edges()},
                    {"counts", st.histogram.counts()},
                    {"underflow", st.histogram.underflow()},
                    {"overflow", st.histogram.overflow()}};
  j["ratios"] = {{"p50_to_udp", opt(c.ratio_p50_udp)},
                 {"p99_to_udp", opt(c.ratio_p99_udp)},
                 {"p50_to_dds", opt(c.ratio_p50_dds)},
                 {"p99_to_dds", opt(c.ratio_p99_dds)}};
  if (c.p50_dds_by_round) {
    const RoundRatio& r = *c.p50_dds_by_round;
    j["ratios"]["p50_to_dds_by_round"] = {
        {"per_round", r.per_round}, {"geo_mean", r.geo_mean}, {"ci95_lo", r.lo}, {"ci95_hi", r.hi}};
  }
  if (i.role == Role::tadds && c.ratio_p50_dds) {
    j["within_target"] = *c.ratio_p50_dds <= kTargetRatioP50;  // the pooled ratio
    j["target_verdict"] = target_verdict(c);                   // with the rounds' interval
  }
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& r : c.rounds)
    rounds.push_back({{"ok", r.ok},
                      {"error", r.error},
                      {"measured", r.end - r.first_measured},
                      {"duration_s", (r.end_ns - r.start_ns) * 1e-9}});
  j["rounds"] = rounds;
  return j;
}

namespace {
void write_file(const std::string& path, const std::string& text) {
  core::write_file_atomic(path, text, "latency report");
}
}  // namespace

void write_summary_json(const std::string& path, const nlohmann::json& environment, const nlohmann::json& settings,
                        const std::vector<CaseResult>& cases) {
  nlohmann::json j = {{"tool", "tadds latency"}, {"environment", environment}, {"settings", settings}};
  j["cases"] = nlohmann::json::array();
  for (const auto& c : cases) j["cases"].push_back(to_json(c));
  write_file(path, j.dump(2) + "\n");
}

void write_raw_csv(const std::string& path, const std::vector<CaseResult>& cases) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw Error(fmt::format("{}: cannot open for writing", path));
  std::string buf = "case,round,phase,seq,intended_ns,start_ns,sent_ns,recv_ns,rtt_ns,latency_ns,status\n";
  for (const auto& c : cases) {
    if (!c.store) continue;
    if (c.info.name.find_first_of(",\"\n") != std::string::npos)
      throw Error(fmt::format("case name '{}' cannot go into a CSV field", c.info.name));
    for (std::uint64_t i = 0; i < c.store->size(); ++i) {
      const SampleRecord r = c.store->record(i);
      const char* status = r.send_failed ? "send_failed" : (r.recv_ns == 0 ? "lost" : "ok");
      if (r.recv_ns == 0)
        buf += fmt::format("{},{},{},{},{},{},{},,,,{}\n", c.info.name, r.round, to_string(r.phase), r.seq,
                           r.intended_ns, r.start_ns, r.sent_ns, status);
      else
        buf += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", c.info.name, r.round, to_string(r.phase), r.seq,
                           r.intended_ns, r.start_ns, r.sent_ns, r.recv_ns, r.recv_ns - r.intended_ns,
                           latency_of(r, c.info), status);
      if (buf.size() > (1U << 20)) {
        std::fwrite(buf.data(), 1, buf.size(), f);
        buf.clear();
      }
    }
  }
  std::fwrite(buf.data(), 1, buf.size(), f);
  const bool bad = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || bad) throw Error(fmt::format("{}: write failed", path));
}

void write_histogram_csv(const std::string& path, const std::vector<CaseResult>& cases) {
  std::string out = "case,bin_lo_ns,bin_hi_ns,count\n";
  for (const auto& c : cases) {
    if (!c.store) continue;
    const auto& h = c.stats.histogram;
    out += fmt::format("{},-inf,{},{}\n", c.info.name, h.edges().front(), h.underflow());
    for (std::size_t b = 0; b < h.counts().size(); ++b)
      out += fmt::format("{},{},{},{}\n", c.info.name, h.edges()[b], h.edges()[b + 1], h.counts()[b]);
    out += fmt::format("{},{},inf,{}\n", c.info.name, h.edges().back(), h.overflow());
  }
  write_file(path, out);
}

std::string format_table(const std::vector<CaseResult>& cases) {
  std::size_t w = 4, tw = 9;
  for (const auto& c : cases) {
    w = std::max(w, c.info.name.size());
    tw = std::max(tw, c.info.transport.size());
  }
  std::string out =
      fmt::format("{:<{}} {:<{}} {:>5} {:>7} {:>5} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "case", w,
                  "transport", tw, "bytes", "n", "lost", "min", "p50", "p90", "p99", "p99.9", "max", "mean", "stdev");
  for (const auto& c : cases) {
    const auto& st = c.stats;
    if (!st.latency_ns) {
      out += fmt::format("{:<{}} {:<{}} {:>5} {}: {}\n", c.info.name, w, c.info.transport, tw, c.info.payload_bytes,
                         c.status == "ok" ? "no reply" : c.status, c.reason);
      continue;
    }
    const auto& s = *st.latency_ns;
    const double us = 1e-3;
    out += fmt::format(
        "{:<{}} {:<{}} {:>5} {:>7} {:>5} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f}\n",
        c.info.name, w, c.info.transport, tw, c.info.payload_bytes, st.received, st.lost, s.min * us, s.p50 * us,
        s.p90 * us, s.p99 * us, s.p999 * us, s.max * us, s.mean * us, s.stdev * us);
  }
  out += "(one-way latency in microseconds; n = answered measured samples)\n\n";
  auto r = [](const std::optional<double>& v) { return v ? fmt::format("{:.2f}", *v) : std::string("-"); };
  out += fmt::format("{:<{}} {:>10} {:>10} {:>10} {:>10} {:>20}  {}\n", "case", w, "p50/udp", "p99/udp", "p50/dds",
                     "p99/dds", "p50/dds by round", "target (p50 <= 1.10 x dds)");
  for (const auto& c : cases) {
    if (c.info.role == Role::baseline_udp) continue;
    std::string by_round = "-";
    if (c.p50_dds_by_round && c.p50_dds_by_round->per_round.size() >= 2) {
      const RoundRatio& rr = *c.p50_dds_by_round;
      by_round = fmt::format("{:.2f} [{:.2f}, {:.2f}]", rr.geo_mean, rr.lo, rr.hi);
    }
    out += fmt::format("{:<{}} {:>10} {:>10} {:>10} {:>10} {:>20}  {}\n", c.info.name, w, r(c.ratio_p50_udp),
                       r(c.ratio_p99_udp), r(c.ratio_p50_dds), r(c.ratio_p99_dds), by_round, target_verdict(c));
  }
  out +=
      "(p50/dds by round: geometric mean of the per-round p50 ratios [95 % interval]; the verdict uses the "
      "interval when there are >= 2 rounds: met = all of it <= 1.10, NOT met = all of it above, else undecided)\n";
  return out;
}

}  // namespace tadds::latency
