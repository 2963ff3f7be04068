// ImuSample payloads (idl/ImuSample.idl) as the alignment node takes them: the input is a stream
// of samples (cdr_common.hpp: Frames) for the flight's SIMU (sensor_id 1) or any other, merged by
// time stamp with the flight's valid MINS stream, into the node's Aligner, then finish().
#include "cdr_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tadds::fuzz;
  const Flight& f = flight();
  Node node(f);
  std::size_t next_nav = 0;
  Frames frames(data, size);
  const std::uint8_t* p = nullptr;
  std::size_t n = 0;
  while (frames.next(p, n)) {
    tadds::ImuSample m;
    if (!deserialize(p, n, m)) continue;
    check_round_trip(m);
    // MINS first at equal stamps, as the offline pipeline merges them.
    while (next_nav < f.nav_msgs.size() && f.nav_msgs[next_nav].stamp_ns() <= m.stamp_ns())
      node.nav(f.nav_msgs[next_nav++]);
    node.imu(m);
  }
  while (next_nav < f.nav_msgs.size()) node.nav(f.nav_msgs[next_nav++]);
  node.finish();
  return 0;
}
