// io::NavCsvReader (read_nav_csv: MINS files and the simulator's aircraft truth) on arbitrary
// bytes: a solution it returns has increasing time stamps, a latitude within +-pi/2, finite values
// and a unit attitude quaternion; bad data is a tadds::Error naming the file.
#include <cmath>
#include <optional>

#include "fuzz_common.hpp"
#include "tadds/io/nav_csv.hpp"

namespace {
constexpr double kHalfPi = 1.5707963267948966;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tadds::fuzz::check;
  static tadds::fuzz::InputFile file("nav", ".csv");
  const std::string& path = file.write(data, size);
  try {
    tadds::io::NavCsvReader r(path);
    std::optional<tadds::core::TimeNs> last;
    while (const auto s = r.next()) {
      check(!last || s->stamp_ns > *last, "navigation time stamps that do not increase");
      last = s->stamp_ns;
      check(std::isfinite(s->lat_rad) && std::fabs(s->lat_rad) <= kHalfPi + 1e-9, "latitude outside +-pi/2");
      check(std::isfinite(s->lon_rad) && std::isfinite(s->h_m) && s->vel_n_mps.allFinite(), "non-finite position");
      check(s->q_an.coeffs().allFinite() && std::fabs(s->q_an.norm() - 1.0) < 1e-9, "attitude not a unit quaternion");
      check(s->omega_ia_a_radps.allFinite() && s->f_a_mps2.allFinite(), "non-finite rate or force");
    }
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
  }
  return 0;
}
