// The ping driver on fake channels (schedule, warm-up, handshake, losses, both modes), the
// sample store, the raw UDP baseline and the echo peer process handling. No DDS, and no
// assertion on how fast anything is: only on what was sent, when it was due, and what came back.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "tadds/core/error.hpp"
#include "tadds/latency/driver.hpp"
#include "tadds/latency/process.hpp"
#include "tadds/latency/report.hpp"
#include "tadds/latency/udp.hpp"
#include "test_util.hpp"

namespace tadds {
namespace {

using namespace latency;

using tadds::test::error_of;

/// Answers synchronously from send(), except the pings `drop` selects; `ignore_first` pings
/// are never answered (discovery not complete yet).
class FakeChannel : public PingChannel {
 public:
  explicit FakeChannel(SampleStore& s) : store_(s) {}
  bool send(std::uint64_t seq) override {
    ++sent_;
    if (sent_ <= ignore_first) return true;
    if (drop && drop(seq)) return true;
    store_.mark_received(seq, now_ns());
    if (duplicate) store_.mark_received(seq, now_ns());
    return true;
  }
  std::string not_ready() const override { return "fake is not ready"; }
  int ignore_first = 0;
  std::function<bool(std::uint64_t)> drop;
  bool duplicate = false;
  int sent_ = 0;

 private:
  SampleStore& store_;
};

/// Answers from another thread `delay_ns` after each send (several pings in flight).
class DelayedChannel : public PingChannel {
 public:
  DelayedChannel(SampleStore& s, std::int64_t delay_ns) : store_(s), delay_(delay_ns) {}
  ~DelayedChannel() override {
    for (auto& t : threads_) t.join();
  }
  bool send(std::uint64_t seq) override {
    const std::int64_t due = now_ns() + delay_;
    threads_.emplace_back([this, seq, due] {
      sleep_until_ns(due, 0);
      store_.mark_received(seq, now_ns());
    });
    return true;
  }

 private:
  SampleStore& store_;
  std::int64_t delay_;
  std::vector<std::thread> threads_;
};

RunPlan plan(Mode m, std::uint64_t samples, std::uint64_t warmup) {
  RunPlan p;
  p.mode = m;
  p.rate_hz = 2000.0;
  p.samples = samples;
  p.warmup = warmup;
  p.handshake_timeout_ns = 2'000'000'000;
  p.handshake_period_ns = 2'000'000;
  p.reply_timeout_ns = 20'000'000;
  p.spin_ns = 20'000;
  return p;
}

std::vector<SampleRecord> records(const SampleStore& s, Phase phase) {
  std::vector<SampleRecord> v;
  for (std::uint64_t i = 0; i < s.size(); ++i)
    if (s.record(i).phase == phase) v.push_back(s.record(i));
  return v;
}

TEST(Driver, FixedRateFollowsTheScheduleAndDropsWarmup) {
  SampleStore store(1000);
  FakeChannel ch(store);
  const auto out = run_round(ch, store, plan(Mode::fixed_rate, 40, 5), 0);
  ASSERT_TRUE(out.ok) << out.error;
  const auto hs = records(store, Phase::handshake);
  const auto wu = records(store, Phase::warmup);
  const auto me = records(store, Phase::measured);
  EXPECT_EQ(hs.size(), 1U);
  ASSERT_EQ(wu.size(), 5U);
  ASSERT_EQ(me.size(), 40U);
  EXPECT_EQ(out.first_measured, me.front().seq);
  EXPECT_EQ(out.end, me.back().seq + 1);
  // One schedule through warm-up and measurement: due times exactly 0.5 ms apart.
  const std::int64_t t0 = wu.front().intended_ns;
  for (std::size_t k = 0; k < 45; ++k) {
    const auto& r = k < 5 ? wu[k] : me[k - 5];
    EXPECT_EQ(r.intended_ns, t0 + static_cast<std::int64_t>(k) * 500'000) << k;
    EXPECT_GE(r.start_ns, r.intended_ns) << k;  // never sent early
    EXPECT_GE(r.sent_ns, r.start_ns);
    EXPECT_GE(r.recv_ns, r.start_ns);
  }
  CaseInfo info;
  info.name = "fake";
  const auto st = analyze(store, info);
  EXPECT_EQ(st.sent, 40U);
  EXPECT_EQ(st.received, 40U);
  EXPECT_EQ(st.lost, 0U);
  EXPECT_EQ(st.warmup, 5U);
}

TEST(Driver, DurationModeSendsRateTimesDuration) {
  SampleStore store(1000);
  FakeChannel ch(store);
  auto p = plan(Mode::fixed_rate, 0, 0);
  p.duration_ns = 25'000'000;  // 25 ms at 2 kHz
  EXPECT_EQ(p.fixed_rate_samples(), 50U);
  const auto out = run_round(ch, store, p, 0);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_EQ(records(store, Phase::measured).size(), 50U);
  EXPECT_EQ(records(store, Phase::warmup).size(), 0U);
}

TEST(Driver, LostRepliesAreCountedExactly) {
  SampleStore store(1000);
  FakeChannel ch(store);
  std::uint64_t first = 0;
  ch.drop = [&](std::uint64_t seq) { return first > 0 && seq >= first && (seq - first) % 4 == 3; };
  // The handshake and the warm-up are answered; drop starts with the measured samples.
  ch.ignore_first = 0;
  first = 1 + 3;  // 1 handshake + 3 warm-up
  const auto out = run_round(ch, store, plan(Mode::fixed_rate, 40, 3), 0);
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_EQ(out.first_measured, first);
  CaseInfo info;
  info.name = "lossy";
  const auto st = analyze(store, info);
  EXPECT_EQ(st.sent, 40U);
  EXPECT_EQ(st.lost, 10U);
  EXPECT_EQ(st.received, 30U);
  EXPECT_EQ(st.latency_ns->count, 30U);
}

TEST(Driver, HandshakeRepeatsUntilAnswered) {
  SampleStore store(1000);
  FakeChannel ch(store);
  ch.ignore_first = 3;  // discovery "completes" at the 4th ping
  const auto out = run_round(ch, store, plan(Mode::fixed_rate, 10, 0), 0);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_EQ(records(store, Phase::handshake).size(), 4U);
  EXPECT_EQ(records(store, Phase::measured).size(), 10U);
}

TEST(Driver, NoEchoFailsTheRoundWithTheReason) {
  SampleStore store(1000);
  FakeChannel ch(store);
  ch.ignore_first = 1'000'000;
  auto p = plan(Mode::fixed_rate, 10, 0);
  p.handshake_timeout_ns = 50'000'000;
  const auto out = run_round(ch, store, p, 0);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("no echo answered"), std::string::npos) << out.error;
  EXPECT_NE(out.error.find("fake is not ready"), std::string::npos) << out.error;
  EXPECT_TRUE(records(store, Phase::measured).empty());
}

TEST(Driver, FlatOutIsClosedLoop) {
  SampleStore store(1000);
  FakeChannel ch(store);
  const auto out = run_round(ch, store, plan(Mode::flat_out, 30, 4), 0);
  ASSERT_TRUE(out.ok) << out.error;
  const auto me = records(store, Phase::measured);
  ASSERT_EQ(me.size(), 30U);
  for (std::size_t k = 0; k + 1 < me.size(); ++k) {
    EXPECT_NE(me[k].recv_ns, 0);
    EXPECT_LE(me[k].recv_ns, me[k + 1].start_ns) << k;  // next ping only after the reply
    EXPECT_LE(me[k].intended_ns, me[k].start_ns);
  }
}

TEST(Driver, FlatOutMovesOnAfterALostReply) {
  SampleStore store(1000);
  FakeChannel ch(store);
  ch.drop = [](std::uint64_t seq) { return seq == 10 || seq == 20; };
  const auto out = run_round(ch, store, plan(Mode::flat_out, 30, 0), 0);
  ASSERT_TRUE(out.ok) << out.error;
  CaseInfo info;
  info.name = "flat-lossy";
  const auto st = analyze(store, info);
  EXPECT_EQ(st.sent, 30U);
  EXPECT_EQ(st.lost, 2U);
}

TEST(Driver, FixedRateIsOpenLoop) {
  SampleStore store(1000);
  DelayedChannel ch(store, 3'000'000);  // replies 3 ms late, pings every 0.5 ms
  const auto out = run_round(ch, store, plan(Mode::fixed_rate, 20, 0), 0);
  ASSERT_TRUE(out.ok) << out.error;
  const auto me = records(store, Phase::measured);
  ASSERT_EQ(me.size(), 20U);
  int overlapping = 0;
  for (std::size_t k = 0; k + 1 < me.size(); ++k) {
    EXPECT_NE(me[k].recv_ns, 0) << k;
    if (me[k + 1].start_ns < me[k].recv_ns) ++overlapping;  // sent while the previous was in flight
  }
  EXPECT_GT(overlapping, 0);
}

TEST(Driver, CancelStopsTheRound) {
  SampleStore store(1000);
  FakeChannel ch(store);
  std::atomic<bool> cancel{true};
  auto p = plan(Mode::fixed_rate, 10, 0);
  p.cancel = &cancel;
  const auto out = run_round(ch, store, p, 0);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.error, "cancelled");
}

TEST(Driver, BadPlansAreErrors) {
  auto p = plan(Mode::fixed_rate, 0, 0);
  EXPECT_NE(error_of([&] { p.validate(); }).find("neither a sample count nor a duration"), std::string::npos);
  p = plan(Mode::fixed_rate, 10, 0);
  p.rate_hz = 0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("rate_hz"), std::string::npos);
  p = plan(Mode::flat_out, 10, 0);
  p.reply_timeout_ns = 0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("reply_timeout"), std::string::npos);
}

TEST(Store, DuplicatesUnknownAndCapacity) {
  SampleStore store(5000);  // more than one chunk
  for (int i = 0; i < 4100; ++i) store.set_sent(store.begin_send(Phase::measured, 0, i), i, i, true);
  EXPECT_TRUE(store.mark_received(4099, 123));
  EXPECT_FALSE(store.mark_received(4099, 456));  // duplicate: first time stays
  EXPECT_EQ(store.record(4099).recv_ns, 123);
  EXPECT_FALSE(store.mark_received(4100, 1));  // never sent
  EXPECT_FALSE(store.mark_received(999999, 1));
  EXPECT_EQ(store.duplicates(), 1U);
  EXPECT_EQ(store.unknown(), 2U);
  SampleStore small(2);
  small.begin_send(Phase::measured, 0, 0);
  small.begin_send(Phase::measured, 0, 0);
  EXPECT_NE(error_of([&] { small.begin_send(Phase::measured, 0, 0); }).find("full"), std::string::npos);
}

TEST(Store, ReceivedThroughAnswersEverythingUpToASample) {
  SampleStore store(100);
  for (int i = 0; i < 10; ++i) store.begin_send(Phase::measured, 0, i);
  store.mark_received(2, 50);
  EXPECT_EQ(store.mark_received_through(4, 100), 4U);  // 0, 1, 3, 4 (2 had its reply)
  EXPECT_EQ(store.record(2).recv_ns, 50);
  EXPECT_EQ(store.record(4).recv_ns, 100);
  EXPECT_FALSE(store.received(5));
  EXPECT_EQ(store.mark_received_through(100, 200), 5U);  // 5..9, clipped to what was sent
  EXPECT_EQ(store.record(9).recv_ns, 200);
}

// ---- the raw UDP baseline ----

TEST(UdpBaseline, LoopbackPingPongCompletes) {
  UdpEcho echo("127.0.0.1", 0);
  ASSERT_GT(echo.port(), 0);
  SampleStore store(1000);
  UdpPingChannel ch("127.0.0.1", echo.port(), 88, store);
  auto p = plan(Mode::fixed_rate, 100, 10);
  p.rate_hz = 1000;
  p.reply_timeout_ns = 1'000'000'000;
  const auto out = run_round(ch, store, p, 0);
  ASSERT_TRUE(out.ok) << out.error;
  CaseInfo info;
  info.name = "udp";
  const auto st = analyze(store, info);
  EXPECT_EQ(st.sent, 100U);
  EXPECT_EQ(st.lost, 0U);  // loopback, 1 kHz: nothing is dropped
  ASSERT_TRUE(st.latency_ns.has_value());
  EXPECT_GT(st.latency_ns->min, 0.0);
  EXPECT_LE(st.latency_ns->min, st.latency_ns->p50);
  EXPECT_LE(st.latency_ns->p50, st.latency_ns->p99);
  EXPECT_LE(st.latency_ns->p99, st.latency_ns->max);
  EXPECT_GE(echo.echoed(), 111U);  // handshake + warm-up + measured
}

TEST(UdpBaseline, BadArgumentsAreErrors) {
  SampleStore store(10);
  EXPECT_NE(error_of([&] { UdpPingChannel("127.0.0.1", 9, 4, store); }).find("outside"), std::string::npos);
  EXPECT_NE(error_of([&] { UdpPingChannel("no-such-host.invalid", 9, 88, store); }).find("no-such-host.invalid"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_host_port("localhost"); }).find("HOST:PORT"), std::string::npos);
  EXPECT_NE(error_of([] { parse_host_port("h:70000"); }).find("1..65535"), std::string::npos);
  EXPECT_EQ(parse_host_port("10.77.0.2:17400"), (std::pair<std::string, std::uint16_t>{"10.77.0.2", 17400}));
  UdpEcho a("127.0.0.1", 0);
  EXPECT_NE(error_of([&] { UdpEcho("127.0.0.1", a.port()); }).find("bind"), std::string::npos);
}

// ---- the echo peer as a child process ----

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

TEST(ChildProcess, ReadyLineAndCleanStop) {
  ChildProcess c({"/bin/sh", "-c", "echo 'READY udp_port=4242 cases=3' >&3; exec sleep 30"},
                 std::chrono::milliseconds(5000));
  EXPECT_EQ(c.ready_value("udp_port"), "4242");
  EXPECT_EQ(c.ready_value("cases"), "3");
  EXPECT_EQ(c.ready_value("nope"), "");
  const pid_t pid = c.pid();
  const std::string how = c.stop();
  EXPECT_NE(how.find("signal 15"), std::string::npos) << how;
  EXPECT_FALSE(c.was_killed());
  EXPECT_FALSE(alive(pid));
}

TEST(ChildProcess, KilledWhenItIgnoresSigterm) {
  ChildProcess c({"/bin/sh", "-c", "trap '' TERM; echo READY >&3; while :; do sleep 1; done"},
                 std::chrono::milliseconds(5000));
  const pid_t pid = c.pid();
  const std::string how = c.stop(std::chrono::milliseconds(200));
  EXPECT_TRUE(c.was_killed());
  EXPECT_NE(how.find("SIGKILL"), std::string::npos) << how;
  EXPECT_NE(how.find("fastdds shm clean"), std::string::npos) << how;
  EXPECT_FALSE(alive(pid));
}

TEST(ChildProcess, StartFailuresAreErrors) {
  const auto died = error_of([] { ChildProcess({"/bin/sh", "-c", "exit 3"}, std::chrono::milliseconds(5000)); });
  EXPECT_NE(died.find("status 3"), std::string::npos) << died;
  const auto silent = error_of([] {
    ChildProcess({"/bin/sh", "-c", "exec sleep 30"}, std::chrono::milliseconds(200));
  });
  EXPECT_NE(silent.find("no READY"), std::string::npos) << silent;
  const auto missing = error_of([] { ChildProcess({"/nonexistent/program"}, std::chrono::milliseconds(5000)); });
  EXPECT_NE(missing.find("status 127"), std::string::npos) << missing;
}

TEST(ShmCleanup, RemovesOnlyNewUnusedFastDdsFiles) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("tadds_test_shm_" + std::to_string(::getpid()));
  fs::create_directories(d);
  auto touch = [&](const std::string& n) { std::ofstream(d / n) << "x"; };
  touch("fastrtps_old");  // there before: not ours
  const auto before = fastdds_shm_files(d.string());
  EXPECT_EQ(before.size(), 1U);
  touch("fastrtps_port7411");
  touch("sem.fastrtps_port7411_mutex");
  touch("fastrtps_inuse");
  touch("unrelated");
  std::ifstream held(d / "fastrtps_inuse");  // held open by a live process: kept
  ASSERT_TRUE(held.is_open());
  const std::string how = clean_fastdds_shm(before, d.string());
  EXPECT_TRUE(fs::exists(d / "fastrtps_old"));
  EXPECT_FALSE(fs::exists(d / "fastrtps_port7411"));
  EXPECT_FALSE(fs::exists(d / "sem.fastrtps_port7411_mutex"));
  EXPECT_TRUE(fs::exists(d / "fastrtps_inuse"));
  EXPECT_TRUE(fs::exists(d / "unrelated"));
  EXPECT_NE(how.find("removed 2 file(s)"), std::string::npos) << how;
  EXPECT_NE(how.find("1 new file(s) still in use kept"), std::string::npos) << how;
  fs::remove_all(d);
}

}  // namespace
}  // namespace tadds
