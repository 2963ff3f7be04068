// dds::QosProfiles::load of an XML profiles file (--qos-file) on arbitrary bytes, then what the
// commands do with it: the profile names by kind, the tadds profiles required, and each
// participant profile's QoS with and without the discovery options (--peers, --discovery-server).
// Bad input is a tadds::Error naming the file.
//
// Fast DDS keeps loaded profiles process-wide and QosProfiles loads a path once per process: each
// input gets a path of its own, and Fast DDS's profiles (and any log consumer a <log> element
// added) are cleared after it, so that inputs do not depend on each other.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/log/Log.hpp>

#include "fuzz_common.hpp"
#include "tadds/dds/qos.hpp"

namespace {

void use(const tadds::dds::QosProfiles& q) {
  using tadds::dds::ProfileKind;
  for (const ProfileKind k :
       {ProfileKind::participant, ProfileKind::data_writer, ProfileKind::data_reader, ProfileKind::topic})
    for (const std::string& n : q.names(k)) tadds::fuzz::check(q.has(k, n), "a listed profile that has() denies");
  const std::pair<ProfileKind, const char*> required[] = {{ProfileKind::data_reader, "tadds.imu.reader"},
                                                          {ProfileKind::data_reader, "tadds.nav.reader"},
                                                          {ProfileKind::data_writer, "tadds.alignment.writer"}};
  for (const auto& [kind, name] : required) {
    try {
      q.require(kind, name);
    } catch (const tadds::Error& e) {
      tadds::fuzz::expect_names(e, q.path());
    }
  }
  const auto participants = q.names(ProfileKind::participant);
  for (std::size_t i = 0; i < participants.size() && i < 4; ++i) {
    const std::string& name = participants[i];
    for (int discovery = 0; discovery < 3; ++discovery) {
      tadds::dds::QosProfiles p = q;
      if (discovery == 1) p.set_discovery({{"127.0.0.1", "127.0.0.1:7412"}, {}});
      if (discovery == 2) p.set_discovery({{}, {"127.0.0.1:11811"}});
      try {
        (void)p.participant_qos(name);
        (void)p.discovery_text(name);
      } catch (const tadds::Error& e) {
        tadds::fuzz::expect_names(e, q.path());
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tadds::fuzz::InputFile file("qos", ".xml", true);
  static const bool quiet = [] {
    eprosima::fastdds::dds::Log::ClearConsumers();  // a rejected file is logged by Fast DDS: noise here
    return true;
  }();
  (void)quiet;
  const std::string& path = file.write(data, size);
  try {
    use(tadds::dds::QosProfiles::load(path));
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
  }
  eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
  eprosima::fastdds::dds::Log::ClearConsumers();
  return 0;
}
