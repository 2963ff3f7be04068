// NavSolution payloads (idl/NavSolution.idl) as the alignment node takes them: the input is a
// stream of solutions (cdr_common.hpp: Frames) of any source, merged by time stamp with the
// flight's valid SIMU stream, into the node's history and Aligner, then finish().
#include "cdr_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tadds::fuzz;
  const Flight& f = flight();
  Node node(f);
  std::size_t next_imu = 0;
  Frames frames(data, size);
  const std::uint8_t* p = nullptr;
  std::size_t n = 0;
  while (frames.next(p, n)) {
    tadds::NavSolution m;
    if (!deserialize(p, n, m)) continue;
    check_round_trip(m);
    // SIMU samples before the solution's stamp first (MINS first at equal stamps).
    while (next_imu < f.imu_msgs.size() && f.imu_msgs[next_imu].stamp_ns() < m.stamp_ns())
      node.imu(f.imu_msgs[next_imu++]);
    node.nav(m);
  }
  while (next_imu < f.imu_msgs.size()) node.imu(f.imu_msgs[next_imu++]);
  node.finish();
  return 0;
}
