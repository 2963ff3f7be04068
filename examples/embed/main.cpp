// An avionics application embeds the tadds alignment participant on its OWN DomainParticipant:
// it creates the participant as it always does, hands it to tadds::dds::AlignmentNode configured
// from the aircraft's installation file (nothing else: no simulator, no truth), with a callback for
// new alignment states, and keeps ownership (the node deletes only what it created).
// To be self-contained, the example also plays the MINS and the SIMUs from recorded files (the
// CSV files `tadds record` or `tadds simulate` write), published flat out with reliable QoS from a
// second participant, as the other nodes of the network would.
//
//   tadds_embed INSTALLATION.yaml DATA_DIR [domain]      DATA_DIR: mins_nav.csv, simu_<id>_imu.csv
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "tadds/config/installation.hpp"
#include "tadds/core/units.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: tadds_embed INSTALLATION.yaml DATA_DIR [domain]\n");
    return 2;
  }
  const std::string data = argv[2];
  const int domain = argc > 3 ? std::atoi(argv[3]) : 100 + static_cast<int>(getpid() % 100);
  const std::string tag = std::to_string(getpid());
  try {
    const tadds::config::Installation installation = tadds::config::load_installation(argv[1]);
    const auto qos = tadds::dds::QosProfiles::load(TADDS_QOS_FILE);
    tadds::dds::TopicNames topics;  // the defaults, made unique so parallel runs never cross
    topics.imu += "_" + tag;
    topics.nav += "_" + tag;
    topics.alignment += "_" + tag;

    // The application's own participant (here from the loopback profile of the tadds file).
    fdds::DomainParticipant* app = fdds::DomainParticipantFactory::get_instance()->create_participant_with_profile(
        domain, "tadds.participant.loopback");
    if (app == nullptr) {
      std::fprintf(stderr, "tadds_embed: cannot create the application's participant on domain %d\n", domain);
      return 1;
    }

    // The recorded flight: the MINS and every station of the installation that has a file.
    const auto nav = tadds::io::read_nav_csv(data + "/mins_nav.csv");
    std::map<std::uint32_t, std::vector<tadds::core::ImuIncrement>> imu;
    for (std::uint32_t id : installation.sensor_ids()) {
      const std::string f = data + "/simu_" + std::to_string(id) + "_imu.csv";
      if (std::filesystem::exists(f)) imu[id] = tadds::io::read_imu_csv(f);
    }
    int code = 1;
    {
      tadds::dds::AlignmentNodeConfig cfg;
      cfg.topics = topics;
      cfg.profiles.imu_reader = "tadds.imu.reliable.reader";
      cfg.profiles.nav_reader = "tadds.nav.lossless.reader";
      cfg.installation = installation;  // what the filter knows: the installation drawing
      for (auto& st : cfg.installation.stations) st.filter.mins_wait_s = 1e6;  // a flat-out replay: never coast
      double next_print_s = 0.0;
      cfg.on_state = [&](const tadds::pipeline::AlignmentEstimate& e) {
        const double t = tadds::core::ns_to_s(e.stamp_ns);
        if (t < next_print_s) return;
        next_print_s = t + 10.0;
        std::printf("t=%5.1f s  SIMU %u  mounting rpy [deg] %7.3f %7.3f %7.3f  sigma [arcmin] %5.2f %5.2f %5.2f\n", t,
                    e.sensor_id, tadds::units::to_deg(e.mount_rpy_rad.x()), tadds::units::to_deg(e.mount_rpy_rad.y()),
                    tadds::units::to_deg(e.mount_rpy_rad.z()), tadds::units::to_arcmin(e.zeta_sigma_rad.x()),
                    tadds::units::to_arcmin(e.zeta_sigma_rad.y()), tadds::units::to_arcmin(e.zeta_sigma_rad.z()));
      };
      tadds::dds::AlignmentNode node(app, qos, cfg);

      // "The network": a MINS and the SIMUs on another participant.
      tadds::dds::Participant net(qos, "tadds.participant.loopback", domain);
      tadds::dds::MinsPublisher mins(net, topics.nav, "tadds.nav.lossless.writer", 1);
      std::map<std::uint32_t, std::unique_ptr<tadds::dds::SimuPublisher>> simu;
      for (const auto& [id, s] : imu)
        simu[id] = std::make_unique<tadds::dds::SimuPublisher>(net, topics.imu, "tadds.imu.reliable.writer", id);
      bool matched = mins.writer().wait_for_readers(1, std::chrono::seconds(10));
      for (auto& [id, p] : simu) matched = matched && p->writer().wait_for_readers(1, std::chrono::seconds(10));
      if (!matched) {
        std::fprintf(stderr, "tadds_embed: the alignment node's readers did not match within 10 s\n");
        return 1;
      }
      std::map<std::uint32_t, std::size_t> k;
      for (const auto& n : nav) {
        for (auto& [id, s] : imu)
          while (k[id] < s.size() && s[k[id]].stamp_ns < n.stamp_ns) simu[id]->publish(s[k[id]++]);
        mins.publish(n);
      }
      for (auto& [id, s] : imu)
        while (k[id] < s.size()) simu[id]->publish(s[k[id]++]);
      for (auto& [id, p] : simu) p->writer().wait_for_acknowledgments(std::chrono::seconds(10));
      mins.writer().wait_for_acknowledgments(std::chrono::seconds(10));
      node.wait_idle(std::chrono::seconds(30));
      node.finish();

      code = imu.empty() ? 1 : 0;
      for (const auto& [id, s] : imu) {
        const auto e = node.latest(id);
        if (!e) {
          std::fprintf(stderr, "tadds_embed: no alignment state for SIMU %u\n", id);
          code = 1;
          continue;
        }
        const bool converged = (e->health & tadds::pipeline::kHealthConverged) != 0;
        std::printf(
            "final: SIMU %u t=%.1f s  boresight zeta_stat [arcmin] %+.2f %+.2f %+.2f +- %.2f %.2f %.2f  "
            "converged %s  (%llu states)\n",
            id, tadds::core::ns_to_s(e->stamp_ns), tadds::units::to_arcmin(e->zeta_stat_rad.x()),
            tadds::units::to_arcmin(e->zeta_stat_rad.y()), tadds::units::to_arcmin(e->zeta_stat_rad.z()),
            tadds::units::to_arcmin(e->zeta_stat_sigma_rad.x()), tadds::units::to_arcmin(e->zeta_stat_sigma_rad.y()),
            tadds::units::to_arcmin(e->zeta_stat_sigma_rad.z()), converged ? "yes" : "no",
            static_cast<unsigned long long>(node.counters().states_published));
        if (!converged) code = 1;
      }
    }  // the node is gone; the application's participant is still the application's
    if (app->delete_contained_entities() != ReturnCode_t::RETCODE_OK ||
        fdds::DomainParticipantFactory::get_instance()->delete_participant(app) != ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "tadds_embed: the application's participant could not be deleted\n");
      return 1;
    }
    return code;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "tadds_embed: %s\n", ex.what());
    return 1;
  }
}
