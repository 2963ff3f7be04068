// Zero-copy IMU prototype for tadds: ping-pong latency with Fast DDS 2.9.1 data sharing + loans
// versus the SHM transport with copies. See ../README.md.
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ImuSamplePubSubTypes.h"
#include "ZcImuPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using tadds::ImuSampleZc;
using Clock = std::chrono::steady_clock;

static constexpr uint32_t kStop = 0xFFFFFFFFu;

struct Opts {
  std::string mode = "inproc";              // inproc | ping | pong | probe
  std::string qos = "tadds.imu.zero_copy";  // profile set NAME.writer / NAME.reader
  bool loan = true;                         // loan_sample + take with loans (else write(&copy) / take_next_sample)
  int n = 20000, warmup = 500;
  double rate_hz = 0;  // 0 = flat out
  std::string xml = "zc_qos.xml";
  std::string csv;  // append a result row
  std::string tag = "1";
  std::string label;  // overrides the "where" column
};

static int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// Which mapping of this process holds address p ("[heap]", "/dev/shm/fast_datasharing_...", "anon").
static std::string mapping_of(const void* p) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  auto a = reinterpret_cast<uintptr_t>(p);
  while (std::getline(maps, line)) {
    uintptr_t lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx", &lo, &hi) != 2) continue;
    if (a >= lo && a < hi) {
      std::istringstream is(line);
      std::string f[6];
      for (auto& x : f) is >> x;
      return f[5].empty() ? std::string("anon") : f[5];
    }
  }
  return "?";
}

struct Counters {
  long loan_ok = 0, loan_fail = 0, copy_writes = 0, write_fail = 0;
  long taken = 0, taken_loaned = 0, invalid = 0;  // taken_loaned: has_ownership()==false after take
  std::string writer_map, reader_map;
};

struct Endpoint {
  fdds::DataWriter* w = nullptr;
  fdds::DataReader* r = nullptr;
  fdds::WaitSet ws;
  Counters c;
  bool loan = true;

  void attach() {
    r->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    ws.attach_condition(r->get_statuscondition());
  }

  void send(const ImuSampleZc& s) {
    if (loan) {
      void* p = nullptr;
      ReturnCode_t rc = w->loan_sample(p);
      if (rc == ReturnCode_t::RETCODE_OK) {
        ++c.loan_ok;
        if (c.writer_map.empty()) c.writer_map = mapping_of(p);
        *static_cast<ImuSampleZc*>(p) = s;  // a real producer fills the fields in place
        if (!w->write(p)) {                 // 2.9: write() returns bool, not ReturnCode_t
          ++c.write_fail;
          w->discard_loan(p);
        }
        return;
      }
      if (c.loan_fail++ == 0) std::fprintf(stderr, "loan_sample failed: rc=%d\n", (int)rc());
    }
    ++c.copy_writes;
    if (!w->write(const_cast<ImuSampleZc*>(&s))) ++c.write_fail;
  }

  // Takes one sample into out; false if none available.
  bool take_one(ImuSampleZc& out) {
    if (loan) {
      fdds::LoanableSequence<ImuSampleZc> data;
      fdds::SampleInfoSeq info;
      if (r->take(data, info, 1) != ReturnCode_t::RETCODE_OK) return false;
      bool got = false;
      if (info[0].valid_data) {
        ++c.taken;
        if (!data.has_ownership()) ++c.taken_loaned;
        if (c.reader_map.empty()) c.reader_map = mapping_of(&data[0]);
        out = data[0];
        // data sharing: the writer may have reused the slot meanwhile; check after copying out
        if (!r->is_sample_valid(&data[0], &info[0])) ++c.invalid;
        got = true;
      }
      r->return_loan(data, info);
      return got || take_one(out);
    }
    fdds::SampleInfo info;
    while (r->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        ++c.taken;
        if (c.reader_map.empty()) c.reader_map = mapping_of(&out) + " (own copy)";
        return true;
      }
    }
    return false;
  }

  // Waits up to timeout for one sample.
  bool wait_take(ImuSampleZc& out, std::chrono::milliseconds timeout) {
    auto deadline = Clock::now() + timeout;
    for (;;) {
      if (take_one(out)) return true;
      auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      fdds::ConditionSeq active;
      auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(left).count() + 1;
      ws.wait(active, eprosima::fastrtps::Duration_t(int32_t(ms / 1000), uint32_t((ms % 1000) * 1000000)));
    }
  }
};

struct Node {
  fdds::DomainParticipant* dp = nullptr;
  fdds::Publisher* pub = nullptr;
  fdds::Subscriber* sub = nullptr;
  fdds::TypeSupport type{new tadds::ImuSampleZcPubSubType()};

  explicit Node(const Opts&) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    dp = f->create_participant_with_profile("zc.participant.shm");
    if (!dp) {
      std::fprintf(stderr, "participant failed\n");
      std::exit(2);
    }
    type.register_type(dp);
    pub = dp->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub = dp->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Node() {
    dp->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(dp);
  }
  fdds::Topic* topic(const std::string& name) {
    auto* d = dp->lookup_topicdescription(name);
    if (d) return static_cast<fdds::Topic*>(d);
    return dp->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  // out_topic written, in_topic read.
  void make(Endpoint& e, const Opts& o, const std::string& out_topic, const std::string& in_topic) {
    e.loan = o.loan;
    e.w = pub->create_datawriter_with_profile(topic(out_topic), o.qos + ".writer");
    e.r = sub->create_datareader_with_profile(topic(in_topic), o.qos + ".reader");
    if (!e.w || !e.r) {
      std::fprintf(stderr, "endpoint creation failed (%s)\n", o.qos.c_str());
      std::exit(2);
    }
    e.attach();
  }
};

static bool wait_matched(Endpoint& e, int secs) {
  auto end = Clock::now() + std::chrono::seconds(secs);
  while (Clock::now() < end) {
    fdds::PublicationMatchedStatus ps;
    fdds::SubscriptionMatchedStatus ss;
    e.w->get_publication_matched_status(ps);
    e.r->get_subscription_matched_status(ss);
    if (ps.current_count > 0 && ss.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

static void pong_loop(Endpoint& e, const std::atomic<bool>* quit) {
  ImuSampleZc s;
  for (;;) {
    if (quit && *quit) return;
    if (!e.wait_take(s, std::chrono::milliseconds(quit ? 100 : 30000))) {
      if (!quit) {
        std::fprintf(stderr, "pong: no ping for 30 s, exiting\n");
        return;
      }
      continue;
    }
    if (s.status() == kStop) return;
    e.send(s);  // echo
  }
}

static double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  size_t k = size_t(std::max(0.0, std::ceil(p / 100.0 * v.size()) - 1));
  return v[std::min(k, v.size() - 1)];
}

static void ping_loop(Endpoint& e, const Opts& o, const char* where_default, const Counters* peer) {
  const char* where = o.label.empty() ? where_default : o.label.c_str();
  std::vector<double> rtt;
  rtt.reserve(o.n);
  long lost = 0;
  ImuSampleZc s, r;
  s.sensor_id(1);
  s.dt(0.005);
  auto period = o.rate_hz > 0 ? std::chrono::nanoseconds(int64_t(1e9 / o.rate_hz)) : std::chrono::nanoseconds(0);
  auto next = Clock::now();
  for (int i = 0; i < o.warmup + o.n; ++i) {
    if (o.rate_hz > 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
    int64_t t0 = now_ns();
    s.seq(uint64_t(i));
    s.stamp_ns(t0);
    s.dtheta_b({1e-5 * i, 2e-5, 3e-5});
    s.dv_b({0.01, 0.02, -0.049});
    e.send(s);
    bool ok = false;
    while (e.wait_take(r, std::chrono::milliseconds(1000))) {
      if (r.seq() == uint64_t(i)) {
        ok = true;
        break;
      }
    }
    int64_t t1 = now_ns();
    if (!ok) {
      ++lost;
      continue;
    }
    if (r.stamp_ns() != t0 || r.dv_b()[2] != -0.049) std::fprintf(stderr, "payload mismatch at %d\n", i);
    if (i >= o.warmup) rtt.push_back((t1 - t0) / 1e3);
  }
  for (int k = 0; k < 5; ++k) {
    s.status(kStop);
    e.send(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::sort(rtt.begin(), rtt.end());
  double p50 = pct(rtt, 50), p90 = pct(rtt, 90), p99 = pct(rtt, 99), mx = rtt.empty() ? 0 : rtt.back();
  std::printf(
      "RESULT where=%s qos=%s loan=%d rate=%g n=%zu lost=%ld  RTT us p50=%.1f p90=%.1f p99=%.1f max=%.1f"
      "  (one-way p50=%.1f)\n",
      where, o.qos.c_str(), int(o.loan), o.rate_hz, rtt.size(), lost, p50, p90, p99, mx, p50 / 2);
  std::printf(
      "  ping side: loan_ok=%ld loan_fail=%ld copy_writes=%ld write_fail=%ld taken=%ld taken_loaned=%ld invalid=%ld\n",
      e.c.loan_ok, e.c.loan_fail, e.c.copy_writes, e.c.write_fail, e.c.taken, e.c.taken_loaned, e.c.invalid);
  std::printf("  ping writer loan in: %s\n  ping reader sample in: %s\n", e.c.writer_map.c_str(),
              e.c.reader_map.c_str());
  if (peer)
    std::printf("  pong side: loan_ok=%ld taken=%ld taken_loaned=%ld reader sample in: %s\n", peer->loan_ok,
                peer->taken, peer->taken_loaned, peer->reader_map.c_str());
  if (!o.csv.empty()) {
    std::ofstream f(o.csv, std::ios::app);
    f << where << ',' << o.qos << ',' << o.loan << ',' << o.rate_hz << ',' << rtt.size() << ',' << lost << ',' << p50
      << ',' << p90 << ',' << p99 << ',' << mx << ',' << e.c.loan_ok << ',' << e.c.taken_loaned << ",\""
      << e.c.reader_map << "\"\n";
  }
}

static void probe() {
  // Each case: create a writer/reader with a profile on a type, try loan_sample; Fast DDS logs the reason.
  auto* f = fdds::DomainParticipantFactory::get_instance();
  auto* dp = f->create_participant_with_profile("zc.participant.shm");
  fdds::TypeSupport keyed(new tadds::ImuSamplePubSubType());
  fdds::TypeSupport plain(new tadds::ImuSampleZcPubSubType());
  keyed.register_type(dp);
  plain.register_type(dp);
  std::printf("type %s: is_bounded=%d is_plain=%d keyed=%d size=%u\n", keyed.get_type_name().c_str(),
              keyed->is_bounded(), keyed->is_plain(), keyed->m_isGetKeyDefined, keyed->m_typeSize);
  std::printf("type %s: is_bounded=%d is_plain=%d keyed=%d size=%u sizeof=%zu\n", plain.get_type_name().c_str(),
              plain->is_bounded(), plain->is_plain(), plain->m_isGetKeyDefined, plain->m_typeSize, sizeof(ImuSampleZc));
  auto* pub = dp->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = dp->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  auto* tk = dp->create_topic("zc/probe/keyed", keyed.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* tp = dp->create_topic("zc/probe/plain", plain.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  struct Case {
    const char* what;
    fdds::Topic* t;
    const char* prof;
  };
  Case cases[] = {
      {"keyed ImuSample + tadds.imu.zero_copy.writer (data_sharing ON)", tk, "tadds.imu.zero_copy.writer"},
      {"keyed ImuSample + tadds.imu.copy.writer (data_sharing OFF)", tk, "tadds.imu.copy.writer"},
      {"plain ImuSampleZc + DYNAMIC_REUSABLE + data_sharing ON", tp, "zc.bad.dynamic.writer"},
      {"plain ImuSampleZc + RELIABLE KEEP_ALL + data_sharing ON", tp, "zc.bad.keepall.writer"},
      {"plain ImuSampleZc + tadds.imu.zero_copy.writer", tp, "tadds.imu.zero_copy.writer"},
  };
  for (auto& c : cases) {
    std::printf("--- %s\n", c.what);
    std::fflush(stdout);
    auto* w = pub->create_datawriter_with_profile(c.t, c.prof);
    fdds::Log::Flush();
    if (!w) {
      std::printf("    create_datawriter -> nullptr\n");
      continue;
    }
    auto& q = w->get_qos();
    std::printf("    writer created; data_sharing kind=%d memory_policy=%d\n", int(q.data_sharing().kind()),
                int(q.endpoint().history_memory_policy));
    void* p = nullptr;
    ReturnCode_t rc = w->loan_sample(p);
    std::printf("    loan_sample rc=%d (%s)\n", int(rc()), rc == ReturnCode_t::RETCODE_OK ? "OK" : "not OK");
    if (rc == ReturnCode_t::RETCODE_OK) w->discard_loan(p);
    pub->delete_datawriter(w);
  }
  {
    std::printf("--- keyed ImuSample + tadds.imu.zero_copy.reader (data_sharing ON)\n");
    std::fflush(stdout);
    auto* r = sub->create_datareader_with_profile(tk, "tadds.imu.zero_copy.reader");
    fdds::Log::Flush();
    std::printf("    create_datareader -> %s\n", r ? "ok" : "nullptr");
    if (r) sub->delete_datareader(r);
  }
  // Loop back a loaned sample in one process on the zero_copy profile: check where it lands.
  dp->delete_contained_entities();
  f->delete_participant(dp);
}

int main(int argc, char** argv) {
  Opts o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&] { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--mode")
      o.mode = next();
    else if (a == "--qos")
      o.qos = next();
    else if (a == "--loan")
      o.loan = next() != "0";
    else if (a == "--samples")
      o.n = std::stoi(next());
    else if (a == "--warmup")
      o.warmup = std::stoi(next());
    else if (a == "--rate-hz")
      o.rate_hz = std::stod(next());
    else if (a == "--xml")
      o.xml = next();
    else if (a == "--csv")
      o.csv = next();
    else if (a == "--tag")
      o.tag = next();
    else if (a == "--label")
      o.label = next();
    else {
      std::fprintf(stderr, "unknown %s\n", a.c_str());
      return 1;
    }
  }
  auto* f = fdds::DomainParticipantFactory::get_instance();
  if (f->load_XML_profiles_file(o.xml) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "cannot load %s\n", o.xml.c_str());
    return 2;
  }
  if (o.mode == "probe") {
    probe();
    fdds::Log::Flush();
    return 0;
  }
  const std::string ping_t = "zc/" + o.tag + "/ping", pong_t = "zc/" + o.tag + "/pong";
  Node node(o);
  if (o.mode == "inproc") {
    Endpoint ping, pong;
    node.make(ping, o, ping_t, pong_t);
    node.make(pong, o, pong_t, ping_t);
    if (!wait_matched(ping, 10) || !wait_matched(pong, 10)) {
      std::fprintf(stderr, "no match\n");
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::atomic<bool> quit{false};
    std::thread th([&] { pong_loop(pong, &quit); });
    ping_loop(ping, o, "inproc", nullptr);
    quit = true;
    th.join();
    std::printf("  pong side: loan_ok=%ld taken=%ld taken_loaned=%ld reader sample in: %s\n", pong.c.loan_ok,
                pong.c.taken, pong.c.taken_loaned, pong.c.reader_map.c_str());
  } else if (o.mode == "pong") {
    Endpoint e;
    node.make(e, o, pong_t, ping_t);
    if (!wait_matched(e, 20)) {
      std::fprintf(stderr, "pong: no match\n");
      return 3;
    }
    pong_loop(e, nullptr);
    std::printf("PONG loan_ok=%ld loan_fail=%ld taken=%ld taken_loaned=%ld writer loan in: %s reader sample in: %s\n",
                e.c.loan_ok, e.c.loan_fail, e.c.taken, e.c.taken_loaned, e.c.writer_map.c_str(),
                e.c.reader_map.c_str());
  } else if (o.mode == "ping") {
    Endpoint e;
    node.make(e, o, ping_t, pong_t);
    if (!wait_matched(e, 20)) {
      std::fprintf(stderr, "ping: no match\n");
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ping_loop(e, o, "interproc", nullptr);
  }
  return 0;
}
