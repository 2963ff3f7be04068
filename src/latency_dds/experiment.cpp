#include "tadds/latency_dds/experiment.hpp"

#ifndef TADDS_SOURCE_LATENCY_QOS_FILE
#error "TADDS_SOURCE_LATENCY_QOS_FILE must be defined by the build"
#endif

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <random>
#include <set>
#include <thread>

#include "tadds/core/error.hpp"
#include "tadds/latency/environment.hpp"
#include "tadds/latency/process.hpp"
#include "tadds/latency/udp.hpp"

namespace tadds::dds::latency {

std::string latency_qos_file() {
  return QosProfiles::installed_file("tadds_latency_qos.xml", TADDS_SOURCE_LATENCY_QOS_FILE);
}

namespace lat = tadds::latency;

namespace {

/// The project's profiles, the latency sets, then the matrix's own files; its discovery.
QosProfiles matrix_profiles(const Matrix& m) {
  auto q = QosProfiles::load().with(latency_qos_file());
  for (const auto& f : m.qos_files) q = q.with(f);
  q.set_discovery(m.discovery);
  return q;
}
/// Security events of the secure cases' participants go to the tool's log (one line each).
SecurityEventCallback security_log(std::ostream& log, const char* side) {
  auto mu = std::make_shared<std::mutex>();
  return [&log, side, mu](const SecurityEvent& e) {
    // The plain baselines share the domain: their refusal by the secure participants is expected.
    if (e.kind == SecurityEvent::Kind::authenticated || e.subject.empty()) return;
    std::lock_guard<std::mutex> lk(*mu);
    fmt::print(log, "tadds latency {}: {}\n", side, e.message);
    log.flush();
  };
}
}  // namespace

TransportSpec parse_transport_spec(const std::string& text) {
  if (text == "udp") return {"udp", false, "tadds.participant.loopback_udp"};
  if (text == "shm") return {"shm", false, "tadds.participant.shm"};
  if (text == "loopback") return {"loopback", false, "tadds.participant.loopback"};
  if (text == "intraprocess") return {"intraprocess", true, "tadds.participant.loopback"};
  if (text == "lab") return {"lab", false, "tadds.latency.participant.lab"};
  for (const char* level : {"auth", "sign", "encrypt"})
    if (text == std::string("secure-") + level)
      return {text, false, std::string("tadds.latency.participant.secure_") + level};
  for (const auto& [prefix, inproc] : {std::pair<std::string, bool>{"ipc:", false}, {"inproc:", true}}) {
    if (text.rfind(prefix, 0) == 0 && text.size() > prefix.size()) return {text, inproc, text.substr(prefix.size())};
  }
  throw Error(
      fmt::format("unknown transport '{}': use udp, shm, loopback, intraprocess, lab, secure-auth, secure-sign, "
                  "secure-encrypt, ipc:PROFILE or inproc:PROFILE",
                  text));
}

void Matrix::validate() const {
  if (transports.empty()) throw Error("no transport given (--transports)");
  if (types.empty()) throw Error("no type given (--types)");
  if (qos_sets.empty()) throw Error("no QoS set given (--qos)");
  std::set<std::string> keys;
  for (const auto& t : transports)
    if (!keys.insert(t.placement_tag() + ":" + t.participant_profile).second)
      throw Error(fmt::format("transport '{}' given twice ({} with participant profile '{}')", t.label,
                              t.placement_tag(), t.participant_profile));
  if (topic_prefix.empty() || topic_prefix.find_first_of(" ,\"") != std::string::npos)
    throw Error(fmt::format("topic prefix '{}': must be non-empty, without spaces, commas or quotes", topic_prefix));
}

namespace {

struct QosLookup {
  Participant& p;
  fdds::DataWriterQos writer(const std::string& name) const {
    p.profiles().require(ProfileKind::data_writer, name);
    fdds::DataWriterQos q;
    if (p.publisher()->get_datawriter_qos_from_profile(name, q) != ReturnCode_t::RETCODE_OK)
      throw Error(fmt::format("{}: Fast DDS has no data_writer profile '{}' loaded", p.profiles().path(), name));
    return q;
  }
  fdds::DataReaderQos reader(const std::string& name) const {
    p.profiles().require(ProfileKind::data_reader, name);
    fdds::DataReaderQos q;
    if (p.subscriber()->get_datareader_qos_from_profile(name, q) != ReturnCode_t::RETCODE_OK)
      throw Error(fmt::format("{}: Fast DDS has no data_reader profile '{}' loaded", p.profiles().path(), name));
    return q;
  }
};

class CaseBuilder {
 public:
  CaseBuilder(const Matrix& m, Participant& lookup, bool same_host) : m_(m), q_{lookup}, same_host_(same_host) {}

  std::vector<CaseSpec> build() {
    for (const auto& tr : m_.transports) {
      std::vector<CaseSpec> cases, baselines;
      for (const auto& ty : m_.types)
        for (const auto& set : sets_for(ty)) add_dds(tr, ty, set, cases, baselines);
      for (auto& c : cases) out_.push_back(std::move(c));
      for (auto& c : baselines) out_.push_back(std::move(c));
    }
    for (auto& c : udp_) out_.push_back(std::move(c));
    return std::move(out_);
  }

 private:
  std::vector<std::string> sets_for(const TypeSpec& ty) const {
    std::vector<std::string> sets;
    for (const auto& s : m_.qos_sets) {
      std::string set = s;
      if (s == "auto") set = ty.is_tadds_type() ? ty.project_qos_set() : kPlainReliable;
      if (std::find(sets.begin(), sets.end(), set) == sets.end()) sets.push_back(set);
    }
    return sets;
  }

  CaseSpec* find(std::vector<CaseSpec>& v, const std::string& name) {
    for (auto& c : v)
      if (c.info.name == name) return &c;
    return nullptr;
  }
  CaseSpec* find_any(const std::string& name, std::vector<CaseSpec>& a, std::vector<CaseSpec>& b) {
    if (auto* c = find(a, name)) return c;
    if (auto* c = find(b, name)) return c;
    return find(out_, name);
  }

  std::string transport_label(const TransportSpec& tr, const TypeSpec& ty, const fdds::DataWriterQos& w,
                              const fdds::DomainParticipantQos& pq) const {
    if (tr.in_process) return intraprocess_delivery() != "OFF" ? "intraprocess" : transports_of(pq);
    if (w.data_sharing().kind() == fdds::ON) return "data-sharing";
    if (w.data_sharing().kind() == fdds::AUTO && !ty.keyed() && same_host_) return "data-sharing(auto)";
    if (same_host_ && has_shm(pq)) return "SHM";
    return "UDPv4";
  }

  std::string udp_baseline(bool in_process, std::size_t bytes) {
    const std::string name = fmt::format("udp-socket/{}/{}B", in_process ? "inproc" : "ipc", bytes);
    if (find(udp_, name) != nullptr) return name;
    CaseSpec c;
    c.kind = CaseKind::udp;
    c.transport = {"udp-socket", in_process, ""};
    c.info.name = name;
    c.info.role = lat::Role::baseline_udp;
    c.info.type = "UDP datagram";
    c.info.payload_bytes = bytes;
    c.info.placement = in_process ? "in-process" : "inter-process";
    c.info.transport = in_process || same_host_ ? "UDP socket (loopback)" : "UDP socket";
    c.info.details = {{"echo", in_process ? "UDP echo thread in this process" : "UDP echo of the pong process"}};
    udp_.push_back(std::move(c));
    return name;
  }

  void add_dds(const TransportSpec& tr, const TypeSpec& ty, const std::string& set, std::vector<CaseSpec>& cases,
               std::vector<CaseSpec>& baselines, bool is_baseline = false) {
    const std::string name = fmt::format("{}/{}/{}", tr.label, ty.short_name(), set);
    if (CaseSpec* existing = find_any(name, cases, baselines)) {
      if (is_baseline) {  // a matrix case that is also a baseline
        existing->info.role = lat::Role::baseline_dds;
        existing->info.baseline_dds.clear();
      }
      return;
    }
    CaseSpec c;
    c.kind = CaseKind::dds;
    c.type = ty;
    c.transport = tr;
    const std::string base = fmt::format("{}/{}/{}/{}/{}", m_.topic_prefix, tr.placement_tag(), tr.participant_profile,
                                         ty.short_name(), set);
    c.endpoints = {base + "/ping", base + "/pong", set + ".writer", set + ".reader"};
    const auto w = q_.writer(c.endpoints.writer_profile);
    const auto r = q_.reader(c.endpoints.reader_profile);
    const auto pq = q_.p.profiles().participant_qos(tr.participant_profile);
    c.skip_reason = incompatibility(ty, w, r);
    if (c.skip_reason.empty() && w.data_sharing().kind() == fdds::ON && security_enabled(pq))
      c.skip_reason =
          "data-sharing ON on a DDS-Security participant: tadds refuses it (samples would pass in shared memory, "
          "outside the security plugins)";
    if (c.skip_reason.empty() && tr.in_process && w.data_sharing().kind() == fdds::ON)
      c.skip_reason =
          "data-sharing is measured between processes only: in one process Fast DDS may deliver intra-process "
          "instead, and the tool could not tell which path it measured";

    auto& i = c.info;
    i.name = name;
    i.role = is_baseline ? lat::Role::baseline_dds : ty.is_project_qos_set(set) ? lat::Role::tadds : lat::Role::matrix;
    i.type = ty.idl_name();
    i.payload_bytes = serialized_size(ty);
    i.placement = tr.in_process ? "in-process" : "inter-process";
    i.transport = transport_label(tr, ty, w, pq);
    i.qos_set = set;
    i.details = {{"type_spec", ty.spec()},
                 {"keyed", ty.keyed()},
                 {"ping_topic", c.endpoints.ping_topic},
                 {"pong_topic", c.endpoints.pong_topic},
                 {"participant_profile", tr.participant_profile},
                 {"writer_profile", c.endpoints.writer_profile},
                 {"reader_profile", c.endpoints.reader_profile},
                 {"participant_qos", describe(pq)},
                 {"writer_qos", describe(w)},
                 {"reader_qos", describe(r)}};
    if (m_.baseline_udp) i.baseline_udp = udp_baseline(tr.in_process, i.payload_bytes);
    const bool reliable = w.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
    std::string dds_baseline;
    if (m_.baseline_dds && !is_baseline) {
      const TypeSpec ping = same_size_ping(ty);
      const std::string plain = reliable ? kPlainReliable : kPlainBestEffort;
      dds_baseline = fmt::format("{}/{}/{}", tr.label, ping.short_name(), plain);
      if (dds_baseline == name) dds_baseline.clear();  // this case is its own baseline
      i.baseline_dds = dds_baseline;
    }
    if (m_.baseline_dds && !is_baseline && dds_baseline.empty()) i.role = lat::Role::baseline_dds;  // its own
    (is_baseline ? baselines : cases).push_back(std::move(c));
    if (!dds_baseline.empty())
      add_dds(tr, same_size_ping(ty), reliable ? kPlainReliable : kPlainBestEffort, cases, baselines, true);
  }

  const Matrix& m_;
  QosLookup q_;
  bool same_host_;
  std::vector<CaseSpec> out_;
  std::vector<CaseSpec> udp_;
};

std::string participant_key(const TransportSpec& t) {
  return t.placement_tag() + ":" + t.participant_profile;
}

nlohmann::json plan_json(const PingSettings& s) {
  const auto& p = s.plan;
  nlohmann::json j = {
      {"mode", lat::to_string(p.mode)},
      {"rate", p.mode == lat::Mode::fixed_rate ? fmt::format("{} Hz", p.rate_hz) : std::string("flat out")},
      {"rate_hz", p.mode == lat::Mode::fixed_rate ? nlohmann::json(p.rate_hz) : nlohmann::json(nullptr)},
      {"rounds", s.rounds},
      {"case_order", s.shuffle_rounds ? fmt::format("shuffled anew each round (seed {})", s.order_seed)
                                      : std::string("matrix order every round")},
      {"samples_per_round", p.samples},
      {"duration_per_round_s", p.duration_ns * 1e-9},
      {"warmup_per_round", p.warmup},
      {"handshake_timeout_s", p.handshake_timeout_ns * 1e-9},
      {"handshake_period_s", p.handshake_period_ns * 1e-9},
      {"reply_timeout_s", p.reply_timeout_ns * 1e-9},
      {"spin_before_send_s", p.spin_ns * 1e-9},
      {"inter_process_echo_handoff", to_string(s.ipc_echo_handoff)},
      {"in_process_echo_handoff", to_string(Handoff::thread)},
      {"latency_definition",
       p.mode == lat::Mode::fixed_rate
           ? "one-way = (reply received - intended send time) / 2; intended send time from the fixed schedule, so "
             "sender and middleware stalls count (no coordinated omission)"
           : "one-way = (reply received - send start) / 2; closed loop: next ping after the reply (or reply "
             "timeout)"},
      {"percentile_definition", "nearest rank: p-th percentile = x_k, k = ceil(p*n/100), of the n answered samples"},
      {"stdev_definition", "sample standard deviation (n - 1)"},
      {"lost_definition", "measured pings without a reply by the end of the round's final wait"},
      {"timestamp_points",
       "intended: the schedule (fixed) or the send start (flat); start: before write()/send(); sent: after it "
       "returned; receive: in the reply reader's callback after take (DDS) or after recv() (UDP)"},
      {"send_lag_definition", "start - intended: how late the sender called write()/send()"},
      {"send_call_definition", "sent - start: how long write()/send() took"}};
  return j;
}

}  // namespace

std::vector<CaseSpec> build_cases(const Matrix& m, Participant& lookup, bool same_host) {
  m.validate();
  return CaseBuilder(m, lookup, same_host).build();
}

// ---------------------------------------------------------------------------------------------
// ping side

PingRun run_ping(const Matrix& m, const PingSettings& s, const std::atomic<bool>* cancel, std::ostream& log) {
  m.validate();
  if (s.rounds == 0) throw Error("rounds must be >= 1");
  lat::RunPlan plan = s.plan;
  plan.cancel = cancel;
  plan.validate();

  PingRun run;
  run.environment = lat::host_environment();
  run.environment.update(middleware_environment());
  run.environment["qos_files"] = fmt::format("{}", fmt::join(m.qos_files, ","));
  run.environment["domain"] = m.domain;
  if (m.security) run.environment["security"] = {{"dir", m.security->dir}, {"identity", m.security->name}};
  run.settings = plan_json(s);
  run.settings["topic_prefix"] = m.topic_prefix;

  auto qos = matrix_profiles(m);
  if (m.security) qos.set_security(*m.security);
  // Participants: one per transport for the ping side, one more for in-process echoes.
  std::map<std::string, std::unique_ptr<Participant>> ping_p, echo_p;
  auto join = [&](const TransportSpec& t) {
    const std::string key = participant_key(t);
    ping_p[key] = std::make_unique<Participant>(qos, t.participant_profile, m.domain, security_log(log, "ping"));
    if (t.in_process)
      echo_p[key] = std::make_unique<Participant>(qos, t.participant_profile, m.domain, security_log(log, "echo"));
  };
  for (const auto& t : m.transports) join(t);
  const auto specs = build_cases(m, *ping_p.begin()->second, s.same_host);

  std::unique_ptr<lat::UdpEcho> local_udp_echo;
  struct Live {
    std::shared_ptr<lat::SampleStore> store;
    std::unique_ptr<lat::PingChannel> channel;
    std::unique_ptr<Echo> echo;
  };
  std::vector<Live> live(specs.size());
  run.results.resize(specs.size());
  const std::uint64_t capacity = s.rounds * plan.max_samples_per_round(s.flat_out_cap);
  auto open_case = [&](std::size_t k) {
    const CaseSpec& c = specs[k];
    auto& res = run.results[k];
    try {
      live[k].store = std::make_shared<lat::SampleStore>(capacity);
      if (c.kind == CaseKind::udp) {
        std::string host;
        std::uint16_t port = 0;
        if (c.transport.in_process) {
          if (!local_udp_echo) local_udp_echo = std::make_unique<lat::UdpEcho>("127.0.0.1", 0);
          host = "127.0.0.1";
          port = local_udp_echo->port();
        } else {
          if (s.udp_peer.empty()) throw Error("no UDP echo address for the inter-process UDP baseline (--udp-peer)");
          std::tie(host, port) = lat::parse_host_port(s.udp_peer);
        }
        res.info.details["udp_peer"] = fmt::format("{}:{}", host, port);
        live[k].channel = std::make_unique<lat::UdpPingChannel>(host, port, c.info.payload_bytes, *live[k].store);
      } else {
        const std::string key = participant_key(c.transport);
        if (c.transport.in_process) {
          live[k].echo = make_echo(c.type, *echo_p.at(key), c.endpoints, Handoff::thread);
          res.info.details["echo_handoff"] = to_string(Handoff::thread);
        } else {
          res.info.details["echo_handoff"] = to_string(s.ipc_echo_handoff);
        }
        live[k].channel = make_ping_channel(c.type, *ping_p.at(key), c.endpoints, *live[k].store);
      }
      res.store = live[k].store;
    } catch (const Error& e) {
      res.status = "failed";
      res.reason = e.what();
      live[k] = Live{};
    }
  };
  for (std::size_t k = 0; k < specs.size(); ++k) {
    run.results[k].info = specs[k].info;
    if (!specs[k].skip_reason.empty()) {
      run.results[k].status = "skipped";
      run.results[k].reason = specs[k].skip_reason;
      continue;
    }
    open_case(k);
  }

  // Fast DDS 2.9.1 can leave the authentication handshake of a pair of participants stalled for
  // good: neither side authenticates the other and neither starts it again (measured here: about
  // one pair in 400 under load, seen on every protection level). A secure transport whose first
  // echo never came back, while none of its cases has been answered yet, joins again with a new
  // participant (a new GUID, so a new handshake), at most `max_rejoins` times; the log says so.
  constexpr int max_rejoins = 2;
  std::map<std::string, int> rejoins;
  std::set<std::string> answered_once;
  auto rejoin = [&](std::size_t k, const lat::RoundOutcome& out) {
    const TransportSpec& t = specs[k].transport;
    const std::string key = participant_key(t);
    if (!out.unanswered || specs[k].kind == CaseKind::udp || answered_once.count(key) != 0) return false;
    if (!ping_p.at(key)->secure() || rejoins[key] >= max_rejoins) return false;
    const int n = ++rejoins[key];
    const auto counters = ping_p.at(key)->security_counters();
    fmt::print(log,
               "tadds latency ping: {}: no echo within {:.1f} s on a secure participant ({} remote(s) authenticated, "
               "{} not); joining again with a new participant ({} of {}): a stalled DDS-Security handshake is not "
               "restarted by Fast DDS 2.9\n",
               run.results[k].info.name, plan.handshake_timeout_ns * 1e-9, counters.authenticated,
               counters.authentication_failures, n, max_rejoins);
    log.flush();
    std::vector<std::size_t> on_key;
    for (std::size_t j = 0; j < specs.size(); ++j)
      if (live[j].channel && specs[j].kind != CaseKind::udp && participant_key(specs[j].transport) == key) {
        on_key.push_back(j);
        live[j] = Live{};  // endpoints before their participant
      }
    ping_p.erase(key);
    echo_p.erase(key);
    join(t);
    for (const std::size_t j : on_key) {
      open_case(j);
      run.results[j].info.details["rejoins"] = n;
    }
    return live[k].channel != nullptr;
  };

  // Rounds: every case in turn, so slow drifts of the machine hit all cases alike; in a new order
  // each round, so that no case sits in the same place (first, or after the same neighbour).
  std::vector<std::size_t> order(specs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  for (std::uint32_t r = 0; r < s.rounds; ++r) {
    if (s.shuffle_rounds) {
      std::mt19937_64 rng(s.order_seed * 1000003u + r);
      std::shuffle(order.begin(), order.end(), rng);
    }
    for (const std::size_t k : order) {
      auto& res = run.results[k];
      if (!live[k].channel || res.status != "ok") continue;
      if (cancel != nullptr && cancel->load()) break;
      lat::RoundOutcome out;
      for (;;) {
        try {
          out = lat::run_round(*live[k].channel, *live[k].store, plan, static_cast<std::uint16_t>(r));
        } catch (const Error& e) {  // e.g. the sample store is full: this case fails, the others go on
          out = lat::RoundOutcome{};
          out.error = e.what();
        }
        if (out.ok || (cancel != nullptr && cancel->load()) || !rejoin(k, out)) break;
      }
      if (out.ok && specs[k].kind != CaseKind::udp) answered_once.insert(participant_key(specs[k].transport));
      res.rounds.push_back(out);
      if (!out.ok) {
        res.status = "failed";
        res.reason = fmt::format("round {}: {}", r + 1, out.error);
      }
      if (s.verbose) {
        std::uint64_t answered = 0;
        for (std::uint64_t q = out.first_measured; q < out.end; ++q) answered += live[k].store->received(q) ? 1 : 0;
        fmt::print(log, "  round {}/{}  {:<60} {:>6}/{:<6} answered{}\n", r + 1, s.rounds, res.info.name, answered,
                   out.end - out.first_measured, out.ok ? "" : "  FAILED: " + out.error);
        log.flush();
      }
    }
  }
  if (cancel != nullptr && cancel->load()) {
    for (auto& res : run.results)
      if (res.status == "ok" && res.rounds.size() < s.rounds) {
        res.status = "failed";
        res.reason = "cancelled";
      }
  }

  for (std::size_t k = 0; k < specs.size(); ++k) {
    auto& res = run.results[k];
    if (live[k].store) res.stats = lat::analyze(*live[k].store, res.info);
    if (live[k].echo) {
      res.info.details["echo_echoed"] = live[k].echo->echoed();
      res.info.details["echo_dropped"] = live[k].echo->dropped();
    }
    if (res.status != "skipped" && res.status != "ok") run.all_ok = false;
  }
  lat::compute_ratios(run.results);
  run.environment["load_average_at_end"] = lat::load_average();

  // Teardown: channels and echoes before their participants.
  for (auto& l : live) {
    l.channel.reset();
    l.echo.reset();
  }
  local_udp_echo.reset();
  ping_p.clear();
  echo_p.clear();
  return run;
}

// ---------------------------------------------------------------------------------------------
// pong side

void serve_pong(const Matrix& m, const PongSettings& s, const std::atomic<bool>& stop, std::ostream& log) {
  m.validate();
  auto qos = matrix_profiles(m);
  if (m.security) qos.set_security(*m.security);
  std::map<std::string, std::unique_ptr<Participant>> parts;
  for (const auto& t : m.transports)
    if (!t.in_process)
      parts[participant_key(t)] =
          std::make_unique<Participant>(qos, t.participant_profile, m.domain, security_log(log, "pong"));
  if (parts.empty()) throw Error("pong: no inter-process transport to serve (in-process cases bring their own echo)");
  const auto specs = build_cases(m, *parts.begin()->second, true);

  std::vector<std::unique_ptr<Echo>> echoes;
  std::unique_ptr<lat::UdpEcho> udp;
  std::size_t served = 0;
  for (const auto& c : specs) {
    if (c.transport.in_process || !c.skip_reason.empty()) continue;
    if (c.kind == CaseKind::udp) {
      if (!udp) udp = std::make_unique<lat::UdpEcho>(s.udp_bind, s.udp_port);
      continue;
    }
    echoes.push_back(make_echo(c.type, *parts.at(participant_key(c.transport)), c.endpoints, s.handoff));
    ++served;
  }
  fmt::print(log, "tadds latency pong: serving {} DDS case(s) on domain {} ({} hand-off){}\n", served, m.domain,
             to_string(s.handoff), udp ? fmt::format(", UDP echo on {}:{}", s.udp_bind, udp->port()) : std::string());
  log.flush();
  if (s.ready_fd >= 0)
    lat::signal_ready(s.ready_fd, fmt::format("udp_port={} cases={}", udp ? udp->port() : 0, served));
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  echoes.clear();
  udp.reset();
  parts.clear();
}

}  // namespace tadds::dds::latency
