// An AlignmentState payload (idl/AlignmentState.idl; the whole input) as the alignment node takes
// it from the network: kept as the newest state of its sensor, then the flight's valid MINS and
// SIMU streams, so that sensor_id 1 resumes from it (config::resume_prior) if it is recent enough;
// any other state leaves sensor 1 to start from the installation.
#include <cmath>

#include "cdr_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tadds::fuzz;
  const Flight& f = flight();
  tadds::AlignmentState m;
  if (!deserialize(data, size, m)) return 0;
  check_round_trip(m);
  Node node(f);
  node.state(m);
  // Merged by time stamp, MINS first at equal stamps.
  std::size_t i = 0, j = 0;
  while (i < f.nav_msgs.size() || j < f.imu_msgs.size()) {
    if (j == f.imu_msgs.size() || (i < f.nav_msgs.size() && f.nav_msgs[i].stamp_ns() <= f.imu_msgs[j].stamp_ns()))
      node.nav(f.nav_msgs[i++]);
    else
      node.imu(f.imu_msgs[j++]);
  }
  node.finish();
  // Sensor 1 runs unless this state was its to resume from and its prior was refused.
  const double age_s =
      std::fabs(tadds::core::ns_to_s(f.imu_msgs.front().stamp_ns()) - tadds::core::ns_to_s(m.stamp_ns()));
  check(node.aligned(1) || (m.sensor_id() == 1 && age_s <= 60.0),
        "sensor 1 not aligned, though the state was not one to resume it from");
  return 0;
}
