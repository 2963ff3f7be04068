#include "tadds/io/sim_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"

namespace tadds::io {

namespace {

void add3(std::vector<std::string>& c, const std::string& pre, const std::string& post) {
  for (const char* a : {"x", "y", "z"}) c.push_back(pre + a + post);
}

}  // namespace

const std::vector<std::string>& simu_truth_csv_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"t_s",   "lat_rad", "lon_rad", "h_m",   "vn_mps",   "ve_mps",    "vd_mps",
                                  "qw_bn", "qx_bn",   "qy_bn",   "qz_bn", "roll_rad", "pitch_rad", "yaw_rad"};
    add3(c, "w", "_ib_b_radps");
    add3(c, "f", "_b_mps2");
    add3(c, "zeta_", "_rad");
    add3(c, "zeta_stat_", "_rad");
    add3(c, "zeta_flex_", "_rad");
    add3(c, "zeta_vib_", "_rad");
    add3(c, "zeta_rate_", "_radps");
    for (const char* q : {"qw_ab", "qx_ab", "qy_ab", "qz_ab"}) c.push_back(q);
    add3(c, "lever_", "_m");
    add3(c, "lever_rate_", "_mps");
    add3(c, "dlever_stat_", "_m");
    add3(c, "dlever_flex_", "_m");
    add3(c, "dlever_vib_", "_m");
    add3(c, "accel_bias_", "_mps2");
    add3(c, "gyro_bias_", "_radps");
    return c;
  }();
  return cols;
}

void write_simu_truth_csv(const std::string& path, const sim::SimuTruthSample& initial,
                          const std::vector<sim::SimuTruthSample>& samples, const std::vector<std::string>& comments) {
  CsvWriter w(path, simu_truth_csv_columns(), comments);
  std::vector<double> v;
  v.reserve(simu_truth_csv_columns().size());
  auto put3 = [&v](const core::Vec3& x) { v.insert(v.end(), {x.x(), x.y(), x.z()}); };
  auto put_q = [&v](const core::Quat& q) { v.insert(v.end(), {q.w(), q.x(), q.y(), q.z()}); };
  auto row = [&](const sim::SimuTruthSample& s) {
    v.clear();
    v.insert(v.end(), {core::ns_to_s(s.stamp_ns), s.lat_rad, s.lon_rad, s.h_m});
    put3(s.vel_n_mps);
    put_q(s.q_bn);
    put3(core::quat_to_euler(s.q_bn));
    put3(s.omega_ib_b_radps);
    put3(s.f_b_mps2);
    put3(s.zeta_rad);
    put3(s.zeta_stat_rad);
    put3(s.zeta_flex_rad);
    put3(s.zeta_vib_rad);
    put3(s.zeta_rate_radps);
    put_q(s.q_ab);
    put3(s.lever_arm_m);
    put3(s.lever_arm_rate_mps);
    put3(s.dlever_stat_m);
    put3(s.dlever_flex_m);
    put3(s.dlever_vib_m);
    put3(s.accel_bias_mps2);
    put3(s.gyro_bias_radps);
    w.row(v);
  };
  row(initial);
  for (const auto& s : samples) row(s);
  w.close();
}

std::vector<sim::SimuTruthSample> read_simu_truth_csv(const std::string& path) {
  CsvReader r(path);
  const auto& cols = simu_truth_csv_columns();
  std::vector<std::size_t> idx;
  for (const auto& c : cols) idx.push_back(r.index(c));
  std::vector<sim::SimuTruthSample> out;
  std::optional<core::TimeNs> last;
  while (r.next()) {
    std::size_t i = 0;
    namespace lim = core::limits;
    auto get = [&] { return r.get(idx[i++]); };
    auto get_in = [&](const lim::Range& range) { return r.get(idx[i++], range); };
    auto get3 = [&] {
      const double x = get(), y = get(), z = get();
      return core::Vec3(x, y, z);
    };
    auto get_q = [&](const char* what) {
      const std::size_t col = idx[i];
      const double w = get(), x = get(), y = get(), z = get();
      const core::Quat q(w, x, y, z);
      if (std::fabs(q.norm() - 1.0) > 1e-6)
        throw Error(fmt::format("{}: {} quaternion has norm {} (must be 1)", r.where(col), what, q.norm()));
      return q.normalized();
    };
    sim::SimuTruthSample s;
    s.stamp_ns = core::s_to_ns(get_in(lim::kTime_s));
    if (last && s.stamp_ns <= *last) throw Error(fmt::format("{}: time stamp does not increase", r.where(idx[0])));
    last = s.stamp_ns;
    s.lat_rad = get_in(lim::kLatitude_rad);
    s.lon_rad = get_in(lim::kLongitude_rad);
    s.h_m = get_in(lim::kHeight_m);
    s.vel_n_mps = get3();
    s.q_bn = get_q("attitude");
    get3();  // roll, pitch, yaw: for people
    s.omega_ib_b_radps = get3();
    s.f_b_mps2 = get3();
    s.zeta_rad = get3();
    s.zeta_stat_rad = get3();
    s.zeta_flex_rad = get3();
    s.zeta_vib_rad = get3();
    s.zeta_rate_radps = get3();
    s.q_ab = get_q("mounting");
    s.lever_arm_m = get3();
    s.lever_arm_rate_mps = get3();
    s.dlever_stat_m = get3();
    s.dlever_flex_m = get3();
    s.dlever_vib_m = get3();
    s.accel_bias_mps2 = get3();
    s.gyro_bias_radps = get3();
    out.push_back(s);
  }
  return out;
}

}  // namespace tadds::io
