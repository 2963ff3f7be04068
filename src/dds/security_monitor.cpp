#include "security_monitor.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <regex>
#include <sstream>
#include <vector>

namespace tadds::dds {

const char* to_string(SecurityEvent::Kind kind) {
  switch (kind) {
    case SecurityEvent::Kind::authenticated:
      return "authenticated";
    case SecurityEvent::Kind::authentication_failed:
      return "authentication_failed";
    case SecurityEvent::Kind::access_denied:
      return "access_denied";
  }
  return "?";
}

namespace detail {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <class T>
std::string text(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// GUIDs as Fast DDS prints them ("d7.0a.1d.ce.bf.0c.09.d4.04.1e.d8.e0|0.0.1.c1") in a log message.
std::vector<rtps::GUID_t> guids_in(const std::string& message) {
  static const std::regex re(
      R"(((?:[0-9a-fA-F]{1,2}\.){11}[0-9a-fA-F]{1,2})\|((?:[0-9a-fA-F]{1,2}\.){3}[0-9a-fA-F]{1,2}))");
  std::vector<rtps::GUID_t> out;
  for (auto it = std::sregex_iterator(message.begin(), message.end(), re); it != std::sregex_iterator(); ++it) {
    rtps::GUID_t g;
    std::istringstream p((*it)[1].str());
    std::istringstream e((*it)[2].str());
    std::string byte;
    for (int i = 0; i < 12 && std::getline(p, byte, '.'); ++i)
      g.guidPrefix.value[i] = static_cast<rtps::octet>(std::stoul(byte, nullptr, 16));
    for (int i = 0; i < 4 && std::getline(e, byte, '.'); ++i)
      g.entityId.value[i] = static_cast<rtps::octet>(std::stoul(byte, nullptr, 16));
    out.push_back(g);
  }
  return out;
}

/// Routes Fast DDS's error log to the live monitors (one consumer per process: Fast DDS owns it).
class LogDispatch : public fdds::LogConsumer {
 public:
  static void add(SecurityMonitor* m) {
    std::lock_guard<std::mutex> lk(mutex());
    if (!registered()) {
      fdds::Log::RegisterConsumer(std::unique_ptr<fdds::LogConsumer>(new LogDispatch));
      registered() = true;
    }
    monitors().insert(m);
  }
  static void remove(SecurityMonitor* m) {
    std::lock_guard<std::mutex> lk(mutex());
    monitors().erase(m);
  }
  void Consume(const fdds::Log::Entry& e) override {
    if (e.kind != fdds::Log::Error) return;
    std::lock_guard<std::mutex> lk(mutex());
    for (auto* m : monitors()) m->on_log(e);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static bool& registered() {
    static bool r = false;
    return r;
  }
  static std::set<SecurityMonitor*>& monitors() {
    static std::set<SecurityMonitor*> s;
    return s;
  }
};

std::string property(const rtps::Token& token, const char* name) {
  for (const auto& p : token.properties())
    if (p.name() == name) return p.value();
  return {};
}

/// OpenSSL's one-line subject of an identity token ("/C=ZZ/O=tadds/CN=mins") in the RFC 2253
/// order the permissions and the logs use ("CN=mins,O=tadds,C=ZZ").
std::string rfc2253_of_oneline(const std::string& oneline) {
  if (oneline.empty() || oneline[0] != '/') return oneline;
  std::vector<std::string> parts;
  std::size_t pos = 1;
  while (pos <= oneline.size()) {
    const std::size_t end = oneline.find('/', pos);
    parts.push_back(oneline.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  std::string out;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) out += (out.empty() ? "" : ",") + *it;
  return out;
}

}  // namespace

SecurityMonitor::SecurityMonitor(SecurityEventCallback cb, std::chrono::milliseconds auth_timeout)
    : cb_(std::move(cb)), auth_timeout_(auth_timeout) {
  LogDispatch::add(this);
  watcher_ = std::thread([this] { watch(); });
}

SecurityMonitor::~SecurityMonitor() {
  LogDispatch::remove(this);
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (watcher_.joinable()) watcher_.join();
}

void SecurityMonitor::set_local(const GuidPrefix& prefix) {
  std::lock_guard<std::mutex> lk(mu_);
  local_ = prefix;
}

void SecurityMonitor::add_local_endpoint(const Guid& guid, const std::string& topic) {
  std::lock_guard<std::mutex> lk(mu_);
  local_endpoints_[guid] = topic;
}

std::optional<std::string> SecurityMonitor::authenticated_subject(const GuidPrefix& prefix) const {
  std::lock_guard<std::mutex> lk(mu_);
  auto it = remotes_.find(prefix);
  if (it == remotes_.end() || !it->second.authorized || it->second.subject.empty()) return std::nullopt;
  return it->second.subject;
}

SecurityCounters SecurityMonitor::counters() const {
  std::lock_guard<std::mutex> lk(mu_);
  return counters_;
}

void SecurityMonitor::emit(SecurityEvent e) {
  if (cb_) cb_(e);
}

std::string SecurityMonitor::who(const GuidPrefix& p) const {
  auto it = remotes_.find(p);
  if (it == remotes_.end()) return fmt::format("participant {}", text(p));
  if (!it->second.secure) return fmt::format("participant {} (unsecured: no identity token)", text(p));
  return fmt::format("participant {} ({})", text(p), it->second.subject);
}

void SecurityMonitor::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  using S = rtps::ParticipantDiscoveryInfo;
  const GuidPrefix p = info.info.m_guid.guidPrefix;
  std::optional<SecurityEvent> ev;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      if (remotes_.count(p) == 0) {
        Remote r;
        r.subject = rfc2253_of_oneline(property(info.info.identity_token_, "dds.cert.sn"));
        r.ca = rfc2253_of_oneline(property(info.info.identity_token_, "dds.ca.sn"));
        r.secure = !info.info.identity_token_.class_id().empty();
        r.discovered = std::chrono::steady_clock::now();
        remotes_.emplace(p, std::move(r));
      }
    } else if (info.status == S::CHANGED_QOS_PARTICIPANT) {
      auto it = remotes_.find(p);
      const std::string claimed = rfc2253_of_oneline(property(info.info.identity_token_, "dds.cert.sn"));
      if (it != remotes_.end() && !claimed.empty() && claimed != it->second.subject && !it->second.failed) {
        // The first claim is the one the handshake checked; a new one is not taken.
        it->second.failed = true;
        ++counters_.authentication_failures;
        ev = SecurityEvent{SecurityEvent::Kind::authentication_failed,
                           text(p),
                           claimed,
                           {},
                           fmt::format("security: {} announced another identity, {}, after its first one; "
                                       "the first (checked by the handshake) is kept",
                                       who(p), claimed)};
      }
    } else {
      remotes_.erase(p);
    }
  }
  if (ev) emit(*ev);
}

void SecurityMonitor::onParticipantAuthentication(fdds::DomainParticipant*,
                                                  rtps::ParticipantAuthenticationInfo&& info) {
  const GuidPrefix p = info.guid.guidPrefix;
  std::optional<SecurityEvent> ev;
  {
    std::lock_guard<std::mutex> lk(mu_);
    Remote& r = remotes_[p];
    if (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      if (!r.authorized) {
        r.authorized = true;
        ++counters_.authenticated;
        ev = SecurityEvent{SecurityEvent::Kind::authenticated,
                           text(p),
                           r.subject,
                           {},
                           fmt::format("security: {} authenticated and authorized", who(p))};
      }
    } else if (!r.failed) {
      r.failed = true;
      ++counters_.authentication_failures;
      ev = SecurityEvent{
          SecurityEvent::Kind::authentication_failed,
          text(p),
          r.subject,
          {},
          r.secure ? fmt::format("security: {} refused by authentication (its certificate is not from our identity "
                                 "CA, or it does not accept ours; claimed CA: {})",
                                 who(p), r.ca.empty() ? std::string("none") : r.ca)
                   : fmt::format("security: {} refused: unauthenticated participants may not join", who(p))};
    }
  }
  if (ev) emit(*ev);
}

namespace {
template <class List, class G>
void forget(List& list, const G& g) {
  list.erase(std::remove(list.begin(), list.end(), g), list.end());
}
}  // namespace

void SecurityMonitor::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lk(mu_);
  const Guid g = info.info.guid();
  const std::string topic = info.info.topicName().to_string();
  auto& list = remote_on_topic_[1][topic];
  forget(list, g);
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    remote_endpoints_.erase(g);
    matched_.erase(g);
    return;
  }
  remote_endpoints_[g] = Endpoint{topic, true};
  list.push_back(g);
}

void SecurityMonitor::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lk(mu_);
  const Guid g = info.info.guid();
  const std::string topic = info.info.topicName().to_string();
  auto& list = remote_on_topic_[0][topic];
  forget(list, g);
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    remote_endpoints_.erase(g);
    matched_.erase(g);
    return;
  }
  remote_endpoints_[g] = Endpoint{topic, false};
  list.push_back(g);
}

void SecurityMonitor::on_match(const std::string&, const rtps::InstanceHandle_t& remote, bool matched) {
  Guid g;
  rtps::iHandle2GUID(g, remote);
  std::lock_guard<std::mutex> lk(mu_);
  if (matched)
    matched_.insert(g);
  else
    matched_.erase(g);
}

void SecurityMonitor::on_log(const fdds::Log::Entry& e) {
  const std::string category = e.context.category != nullptr ? e.context.category : "";
  if (category.rfind("SECURITY", 0) != 0 && category != "RTPS_EDP") return;
  const auto guids = guids_in(e.message);
  if (guids.empty()) return;
  std::optional<SecurityEvent> ev;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (const Guid& g : guids) {
      // An error about one of our endpoints: a remote endpoint on its topic was refused.
      auto local = local_endpoints_.find(g);
      if (g.guidPrefix == local_ && local != local_endpoints_.end()) {
        const bool ours_reads = e.message.find("for reader") != std::string::npos;
        const std::string& topic = local->second;
        const auto& candidates = remote_on_topic_[ours_reads ? 1 : 0][topic];
        auto it = std::find_if(candidates.rbegin(), candidates.rend(), [&](const Guid& c) {
          return c.guidPrefix != local_ && matched_.count(c) == 0 && denied_.count(c) == 0;
        });
        if (it == candidates.rend()) continue;
        const Guid remote = *it;
        denied_.insert(remote);
        ++counters_.access_denied;
        auto r = remotes_.find(remote.guidPrefix);
        ev = SecurityEvent{
            SecurityEvent::Kind::access_denied, text(remote), r == remotes_.end() ? std::string() : r->second.subject,
            topic,
            fmt::format("security: remote {} {} of {} refused by access control on topic '{}' (its "
                        "permissions do not allow it): {}",
                        ours_reads ? "writer" : "reader", text(remote), who(remote.guidPrefix), topic, e.message)};
        break;
      }
      // An error naming a remote endpoint we discovered.
      auto ep = remote_endpoints_.find(g);
      if (ep != remote_endpoints_.end() && g.guidPrefix != local_) {
        if (!denied_.insert(g).second) return;
        ++counters_.access_denied;
        auto r = remotes_.find(g.guidPrefix);
        ev = SecurityEvent{SecurityEvent::Kind::access_denied, text(g),
                           r == remotes_.end() ? std::string() : r->second.subject, ep->second.topic,
                           fmt::format("security: remote {} {} of {} refused on topic '{}': {}",
                                       ep->second.writer ? "writer" : "reader", text(g), who(g.guidPrefix),
                                       ep->second.topic, e.message)};
        break;
      }
      // An error naming a remote participant we discovered (e.g. its permissions do not verify).
      auto rp = remotes_.find(g.guidPrefix);
      if (rp != remotes_.end() && g.guidPrefix != local_) {
        if (rp->second.failed) return;
        rp->second.failed = true;
        ++counters_.authentication_failures;
        ev = SecurityEvent{SecurityEvent::Kind::authentication_failed,
                           text(g.guidPrefix),
                           rp->second.subject,
                           {},
                           fmt::format("security: {} refused: {}", who(g.guidPrefix), e.message)};
        break;
      }
    }
  }
  if (ev) emit(*ev);
}

void SecurityMonitor::watch() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stop_) {
    cv_.wait_for(lk, std::chrono::milliseconds(250));
    if (stop_) break;
    const auto now = std::chrono::steady_clock::now();
    std::vector<SecurityEvent> evs;
    for (auto& [p, r] : remotes_) {
      if (r.authorized || r.failed || !r.secure || now - r.discovered < auth_timeout_) continue;
      r.failed = true;
      ++counters_.authentication_failures;
      evs.push_back(SecurityEvent{
          SecurityEvent::Kind::authentication_failed,
          text(p),
          r.subject,
          {},
          fmt::format("security: {} (claimed CA {}) not authenticated {:.0f} s after its discovery: its certificate "
                      "or permissions are refused, here or by it (Fast DDS 2.9 reports the reason only on the side "
                      "whose check failed)",
                      who(p), r.ca.empty() ? std::string("none") : r.ca,
                      std::chrono::duration<double>(now - r.discovered).count())});
    }
    if (evs.empty()) continue;
    lk.unlock();
    for (auto& e : evs) emit(std::move(e));
    lk.lock();
  }
}

}  // namespace detail
}  // namespace tadds::dds
