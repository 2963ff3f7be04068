// io::ImuCsvReader (what read_imu_csv and `tadds align --offline` use) on arbitrary bytes: a
// sample it returns keeps the reader's promises (finite values, dt_s > 0, time stamps that
// increase); bad data is a tadds::Error naming the file.
#include <cmath>
#include <optional>

#include "fuzz_common.hpp"
#include "tadds/io/imu_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tadds::fuzz::check;
  static tadds::fuzz::InputFile file("imu", ".csv");
  const std::string& path = file.write(data, size);
  try {
    tadds::io::ImuCsvReader r(path);
    std::optional<tadds::core::TimeNs> last;
    while (const auto s = r.next()) {
      check(std::isfinite(s->dt_s) && s->dt_s > 0.0, "IMU sample with dt_s <= 0 or not finite");
      check(s->dtheta_b_rad.allFinite() && s->dv_b_mps.allFinite(), "IMU sample with a non-finite increment");
      check(!last || s->stamp_ns > *last, "IMU time stamps that do not increase");
      last = s->stamp_ns;
    }
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
  }
  return 0;
}
