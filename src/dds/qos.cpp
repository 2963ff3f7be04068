#include "tadds/dds/qos.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <tinyxml2.h>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <mutex>
#include <set>

#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"

#ifndef TADDS_SOURCE_QOS_FILE
#error "TADDS_SOURCE_QOS_FILE must be defined by the build"
#endif
#ifndef TADDS_INSTALL_QOS_FILE
#error "TADDS_INSTALL_QOS_FILE must be defined by the build"
#endif
#ifndef TADDS_INSTALL_QOS_RELATIVE
#error "TADDS_INSTALL_QOS_RELATIVE must be defined by the build"
#endif

namespace tadds::dds {
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;

const char* to_string(ProfileKind kind) {
  switch (kind) {
    case ProfileKind::participant:
      return "participant";
    case ProfileKind::data_writer:
      return "data_writer";
    case ProfileKind::data_reader:
      return "data_reader";
    case ProfileKind::topic:
      return "topic";
  }
  return "?";
}

std::string QosProfiles::installed_file(const std::string& name, const std::string& source_path) {
  // The source tree's, else <exe>/../share/tadds/qos (relocatable), else the configured prefix.
  const std::string installed_dir = fs::path(TADDS_INSTALL_QOS_RELATIVE).parent_path().string();
  return core::find_data_file({source_path, (fs::path(TADDS_INSTALL_QOS_FILE).parent_path() / name).string()},
                              installed_dir + "/" + name, "QoS profiles file " + name + " (give one with --qos-file)");
}

std::string QosProfiles::default_file() {
  return installed_file("tadds_qos.xml", TADDS_SOURCE_QOS_FILE);
}

std::string QosProfiles::resolve_path(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env != nullptr && *env != '\0') return env;
  return default_file();
}

namespace {

std::mutex g_mutex;
std::set<std::string> g_loaded;  // canonical paths already handed to Fast DDS
bool g_factory_profiles_loaded = false;

std::map<ProfileKind, std::vector<std::string>> index_profiles(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const auto err = doc.LoadFile(path.c_str());
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
    throw Error(fmt::format("{}: QoS profiles file not found or not readable", path));
  if (err != tinyxml2::XML_SUCCESS)
    throw Error(fmt::format("{}:{}: malformed XML in QoS profiles file: {}", path, doc.ErrorLineNum(), doc.ErrorStr()));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || (std::string(root->Name()) != "dds" && std::string(root->Name()) != "profiles"))
    throw Error(fmt::format("{}: not a Fast DDS profiles file (root element must be <dds> or <profiles>)", path));
  const tinyxml2::XMLElement* profiles =
      std::string(root->Name()) == "profiles" ? root : root->FirstChildElement("profiles");
  std::map<ProfileKind, std::vector<std::string>> names;
  if (profiles == nullptr) return names;
  const std::pair<const char*, ProfileKind> kinds[] = {
      {"participant", ProfileKind::participant}, {"data_writer", ProfileKind::data_writer},
      {"publisher", ProfileKind::data_writer},   {"data_reader", ProfileKind::data_reader},
      {"subscriber", ProfileKind::data_reader},  {"topic", ProfileKind::topic}};
  for (const auto& [tag, kind] : kinds) {
    for (auto* e = profiles->FirstChildElement(tag); e != nullptr; e = e->NextSiblingElement(tag)) {
      const char* name = e->Attribute("profile_name");
      if (name != nullptr) names[kind].emplace_back(name);
    }
  }
  return names;
}

}  // namespace

void QosProfiles::load_into_fast_dds(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!g_factory_profiles_loaded) {
    // Loads FASTRTPS_DEFAULT_PROFILES_FILE (and ./DEFAULT_FASTRTPS_PROFILES.xml) the way Fast DDS
    // users expect, before anything asks for default QoS.
    factory->load_profiles();
    g_factory_profiles_loaded = true;
    if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env != nullptr && *env != '\0') {
      std::error_code ec;
      g_loaded.insert(fs::weakly_canonical(env, ec).string());
    }
  }
  std::error_code ec;
  const std::string canon = fs::weakly_canonical(path, ec).string();
  if (g_loaded.count(canon) == 0) {
    if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
      throw Error(
          fmt::format("{}: Fast DDS rejected the QoS profiles file (its log above names the "
                      "element at fault)",
                      path));
    g_loaded.insert(canon);
  }
}

QosProfiles QosProfiles::load(const std::string& explicit_path) {
  QosProfiles q;
  q.paths_ = {resolve_path(explicit_path)};
  q.names_ = index_profiles(q.paths_.front());  // checks existence and well-formedness first
  load_into_fast_dds(q.paths_.front());
  return q;
}

QosProfiles QosProfiles::with(const std::string& extra_path) const {
  QosProfiles q = *this;
  for (const std::string& p : paths_)
    if (p == extra_path) return q;
  const auto more = index_profiles(extra_path);
  for (const auto& [kind, names] : more)
    for (const auto& n : names)
      if (has(kind, n))
        throw Error(
            fmt::format("{}: {} profile '{}' is already defined by {}: an added file may only add profiles "
                        "(give yours a name of its own and choose it by that name)",
                        extra_path, to_string(kind), n, files_text()));
  load_into_fast_dds(extra_path);
  q.paths_.push_back(extra_path);
  for (const auto& [kind, names] : more) q.names_[kind].insert(q.names_[kind].end(), names.begin(), names.end());
  return q;
}

std::string QosProfiles::files_text() const {
  return paths_.size() == 1 ? paths_.front() : fmt::format("{}", fmt::join(paths_, " + "));
}

bool QosProfiles::has(ProfileKind kind, const std::string& name) const {
  auto it = names_.find(kind);
  if (it == names_.end()) return false;
  for (const auto& n : it->second)
    if (n == name) return true;
  return false;
}

std::vector<std::string> QosProfiles::names(ProfileKind kind) const {
  auto it = names_.find(kind);
  return it == names_.end() ? std::vector<std::string>{} : it->second;
}

void QosProfiles::require(ProfileKind kind, const std::string& name) const {
  if (has(kind, name)) return;
  const auto known = names(kind);
  throw Error(fmt::format("{}: no {} profile named '{}' (the file has: {})", files_text(), to_string(kind), name,
                          known.empty() ? std::string("none") : fmt::format("{}", fmt::join(known, ", "))));
}

fdds::DomainParticipantQos QosProfiles::participant_qos(const std::string& name) const {
  require(ProfileKind::participant, name);
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(name, qos) !=
      ReturnCode_t::RETCODE_OK)
    throw Error(fmt::format("{}: Fast DDS has no participant profile '{}' loaded", files_text(), name));
  if (security_ && security_enabled(qos)) add_security_files(qos, *security_, name);
  apply_discovery(qos, name);
  return qos;
}

namespace {

struct Endpoint {
  std::string address;
  std::uint32_t port = 0;  ///< 0: the well-known ports
};

/// "a.b.c.d" or "a.b.c.d:port"; nullopt when malformed.
std::optional<Endpoint> parse_endpoint(const std::string& text, bool port_required) {
  Endpoint e;
  const auto colon = text.find(':');
  e.address = text.substr(0, colon);
  in_addr a{};
  if (::inet_pton(AF_INET, e.address.c_str(), &a) != 1) return std::nullopt;
  if (colon == std::string::npos) return port_required ? std::nullopt : std::optional<Endpoint>(e);
  const std::string p = text.substr(colon + 1);
  if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const unsigned long v = std::stoul(p);
  if (v == 0 || v > 65535) return std::nullopt;
  e.port = static_cast<std::uint32_t>(v);
  return e;
}

eprosima::fastrtps::rtps::Locator_t udp_locator(const Endpoint& e) {
  eprosima::fastrtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, e.address);
  loc.port = e.port;
  return loc;
}

}  // namespace

void validate(const Discovery& d, const std::string& what) {
  if (!d.peers.empty() && !d.servers.empty())
    throw Error(
        fmt::format("{}: initial peers and discovery servers are two ways to discover: give one of them", what));
  for (const auto& p : d.peers)
    if (!parse_endpoint(p, false))
      throw Error(fmt::format("{}: peer '{}' is not an IPv4 address (a.b.c.d) or address:port", what, p));
  for (const auto& sv : d.servers)
    if (!parse_endpoint(sv, true))
      throw Error(fmt::format("{}: discovery server '{}' is not IPv4 address:port (e.g. 10.0.0.1:11811)", what, sv));
}

void QosProfiles::apply_discovery(fdds::DomainParticipantQos& qos, const std::string& name) const {
  if (discovery_.empty()) return;
  validate(discovery_, "participant profile '" + name + "'");
  auto& b = qos.wire_protocol().builtin;
  if (!discovery_.peers.empty()) {
    if (!b.initialPeersList.empty())
      throw Error(
          fmt::format("{}: participant profile '{}' has its own initial peers list: give --peers or that "
                      "profile, not both",
                      files_text(), name));
    for (const auto& p : discovery_.peers) b.initialPeersList.push_back(udp_locator(*parse_endpoint(p, false)));
    return;
  }
  auto& dc = b.discovery_config;
  if (dc.discoveryProtocol != eprosima::fastrtps::rtps::DiscoveryProtocol::SIMPLE)
    throw Error(
        fmt::format("{}: participant profile '{}' does not use simple discovery: it cannot be made a "
                    "discovery-server client by --discovery-server",
                    files_text(), name));
  dc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol::CLIENT;
  for (std::size_t i = 0; i < discovery_.servers.size(); ++i) {
    eprosima::fastrtps::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(static_cast<int>(i), server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(udp_locator(*parse_endpoint(discovery_.servers[i], true)));
    dc.m_DiscoveryServers.push_back(server);
  }
}

std::string QosProfiles::discovery_text(const std::string& name) const {
  if (!discovery_.peers.empty())
    return fmt::format("initial peers {} (--peers) on participant profile '{}'", fmt::join(discovery_.peers, ", "),
                       name);
  if (!discovery_.servers.empty())
    return fmt::format("discovery-server client of {} (--discovery-server) on participant profile '{}'",
                       fmt::join(discovery_.servers, ", "), name);
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(name, qos) ==
      ReturnCode_t::RETCODE_OK) {
    const auto& b = qos.wire_protocol().builtin;
    if (b.discovery_config.discoveryProtocol == eprosima::fastrtps::rtps::DiscoveryProtocol::CLIENT)
      return fmt::format("discovery-server client (participant profile '{}')", name);
    if (!b.initialPeersList.empty()) return fmt::format("initial peers of participant profile '{}'", name);
  }
  if (const char* env = std::getenv("ROS_DISCOVERY_SERVER"); env != nullptr && *env != '\0')
    return fmt::format("discovery-server client of {} (ROS_DISCOVERY_SERVER) on participant profile '{}'", env, name);
  return fmt::format("multicast SPDP (participant profile '{}')", name);
}

const char* policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::USERDATA_QOS_POLICY_ID:
      return "USER_DATA";
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::OWNERSHIPSTRENGTH_QOS_POLICY_ID:
      return "OWNERSHIP_STRENGTH";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::TIMEBASEDFILTER_QOS_POLICY_ID:
      return "TIME_BASED_FILTER";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::HISTORY_QOS_POLICY_ID:
      return "HISTORY";
    case fdds::RESOURCELIMITS_QOS_POLICY_ID:
      return "RESOURCE_LIMITS";
    case fdds::ENTITYFACTORY_QOS_POLICY_ID:
      return "ENTITY_FACTORY";
    case fdds::WRITERDATALIFECYCLE_QOS_POLICY_ID:
      return "WRITER_DATA_LIFECYCLE";
    case fdds::READERDATALIFECYCLE_QOS_POLICY_ID:
      return "READER_DATA_LIFECYCLE";
    case fdds::TOPICDATA_QOS_POLICY_ID:
      return "TOPIC_DATA";
    case fdds::GROUPDATA_QOS_POLICY_ID:
      return "GROUP_DATA";
    case fdds::TRANSPORTPRIORITY_QOS_POLICY_ID:
      return "TRANSPORT_PRIORITY";
    case fdds::LIFESPAN_QOS_POLICY_ID:
      return "LIFESPAN";
    case fdds::DURABILITYSERVICE_QOS_POLICY_ID:
      return "DURABILITY_SERVICE";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case fdds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY_ENFORCEMENT";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "DISABLE_POSITIVE_ACKS";
    default:
      return "UNKNOWN_POLICY";
  }
}

}  // namespace tadds::dds
