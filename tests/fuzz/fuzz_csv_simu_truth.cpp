// io::read_simu_truth_csv (the simulator's SIMU truth files) on arbitrary bytes: the samples it
// returns have increasing time stamps and unit quaternions; bad data is a tadds::Error naming the
// file.
#include <cmath>

#include "fuzz_common.hpp"
#include "tadds/io/sim_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tadds::fuzz::check;
  static tadds::fuzz::InputFile file("simu-truth", ".csv");
  const std::string& path = file.write(data, size);
  try {
    const auto samples = tadds::io::read_simu_truth_csv(path);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto& s = samples[i];
      check(i == 0 || s.stamp_ns > samples[i - 1].stamp_ns, "truth time stamps that do not increase");
      check(std::fabs(s.q_bn.norm() - 1.0) < 1e-9 && std::fabs(s.q_ab.norm() - 1.0) < 1e-9,
            "truth attitude or mounting not a unit quaternion");
    }
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
  }
  return 0;
}
