// On the wire: a raw capture of the loopback interface while a MINS publishes and a monitor reads
// over UDPv4 only (no SHM: same-host data would not be on lo). Unsecured, the MINS latitudes the
// reader printed are in the captured datagrams as 8-byte doubles; secured (tadds.participant.
// secure_udp), none is, though the reader got them. Needs root (a packet socket); skipped
// otherwise, saying so (CI runs as root).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../cli/cli_test_util.hpp"
#include "background.hpp"
#include "security_test_util.hpp"

namespace fs = std::filesystem;

namespace {

/// A domain of its own range (the other tests use 1..100), so its RTPS ports are ours alone; 215..232
/// keeps them above the ephemeral port range (up to 60999), where no other socket lands by chance.
int wire_domain() {
  static const int d = tadds::test::claim_domain_id(215, 18);
  return d;
}

/// UDP payloads seen on lo to or from the RTPS ports of `domain` (7400 + 250 * domain, 250 ports).
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain) : lo_(7400 + 250 * domain), hi_(lo_ + 250) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) {
      error_ = std::string("packet socket: ") + std::strerror(errno);
      return;
    }
    sockaddr_ll a{};
    a.sll_family = AF_PACKET;
    a.sll_protocol = htons(ETH_P_ALL);
    a.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    int buf = 16 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      error_ = std::string("bind to lo: ") + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() { stop(); }
  const std::string& error() const { return error_; }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  std::size_t datagrams() const { return datagrams_; }
  bool contains(const void* bytes, std::size_t n) const {
    std::lock_guard<std::mutex> lk(mu_);
    for (const auto& d : payloads_)
      if (d.size() >= n && std::search(d.begin(), d.end(), static_cast<const char*>(bytes),
                                       static_cast<const char*>(bytes) + n) != d.end())
        return true;
    return false;
  }

 private:
  void loop() {
    std::vector<char> buf(70000);
    while (!stop_) {
      sockaddr_ll from{};
      socklen_t fl = sizeof from;
      const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (n <= 0) continue;
      if (from.sll_pkttype == PACKET_OUTGOING) continue;  // lo shows each packet twice
      const std::size_t eth = 14;
      if (static_cast<std::size_t>(n) < eth + sizeof(iphdr)) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data() + eth);
      if (ip->version != 4 || ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ihl = ip->ihl * 4u;
      if (static_cast<std::size_t>(n) < eth + ihl + sizeof(udphdr)) continue;
      const auto* udp = reinterpret_cast<const udphdr*>(buf.data() + eth + ihl);
      const int sp = ntohs(udp->source), dp = ntohs(udp->dest);
      if (!((sp >= lo_ && sp < hi_) || (dp >= lo_ && dp < hi_))) continue;
      const char* p = buf.data() + eth + ihl + sizeof(udphdr);
      std::lock_guard<std::mutex> lk(mu_);
      payloads_.emplace_back(p, static_cast<const char*>(buf.data() + n));
      ++datagrams_;
    }
  }

  int lo_, hi_;
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex mu_;
  std::vector<std::string> payloads_;
  std::atomic<std::size_t> datagrams_{0};
};

/// The MINS latitudes a monitor printed (echo --json), each as the 8 bytes of its double.
std::vector<double> latitudes(const std::string& echo_output) {
  std::vector<double> lat;
  std::istringstream s(echo_output);
  std::string line;
  while (std::getline(s, line)) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.contains("lat_rad")) lat.push_back(j["lat_rad"].get<double>());
  }
  return lat;
}

struct WireRun {
  std::vector<double> lat;
  std::size_t found = 0;  ///< latitudes found in the capture
  std::size_t datagrams = 0;
  std::string out;
};

WireRun publish_and_capture(const std::string& role_args_mins, const std::string& role_args_echo,
                            const tadds::test::SecTopics& t, const fs::path& dir) {
  WireRun w;
  LoopbackCapture cap(wire_domain());
  EXPECT_TRUE(cap.error().empty()) << cap.error();
  const std::string dom = " --domain " + std::to_string(wire_domain()) + t.args();
  tadds::test::Background mins("mins --speed 4" + role_args_mins + dom, (dir / "mins.log").string());
  const auto echo =
      tadds::test::run_tadds("echo " + t.nav + " --format json --count 40 --timeout 40" + role_args_echo + dom);
  mins.stop();
  cap.stop();
  w.out = echo.out + mins.output();
  EXPECT_EQ(echo.rc, 0) << w.out;
  w.lat = latitudes(echo.out);
  for (double v : w.lat) w.found += cap.contains(&v, sizeof v) ? 1 : 0;
  w.datagrams = cap.datagrams();
  return w;
}

}  // namespace

TEST(SecureWire, NoPlaintextLatitudeOnLoopbackWhileTheUnsecuredRunShowsIt) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for a packet socket on lo (CI runs as root)";
  const fs::path d = tadds::test::tmp_dir("sec_wire");
  const auto t = tadds::test::sec_topics();
  tadds::test::make_pki(d / "pki", t);

  const WireRun plain = publish_and_capture(" --qos-participant tadds.participant.loopback_udp",
                                            " --qos-participant tadds.participant.loopback_udp", t, d);
  ASSERT_GE(plain.lat.size(), 40u) << plain.out;
  EXPECT_GT(plain.datagrams, 0u);
  EXPECT_GT(plain.found, 0u) << "the unsecured latitudes should be on the wire (" << plain.datagrams
                             << " datagrams captured)";

  const std::string sec = " --qos-participant tadds.participant.secure_udp --security " + (d / "pki").string();
  const WireRun secure = publish_and_capture(sec + " --identity mins", sec + " --identity monitor", t, d);
  ASSERT_GE(secure.lat.size(), 40u) << secure.out;  // the monitor did get them
  EXPECT_GT(secure.datagrams, 0u);
  std::printf("unsecured: %zu of %zu latitudes found in %zu datagrams; secured: %zu of %zu in %zu datagrams\n",
              plain.found, plain.lat.size(), plain.datagrams, secure.found, secure.lat.size(), secure.datagrams);
  EXPECT_EQ(secure.found, 0u) << secure.found << " of " << secure.lat.size() << " latitudes in plaintext on the wire ("
                              << secure.datagrams << " datagrams)";
}
