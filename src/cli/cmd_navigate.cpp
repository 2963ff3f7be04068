// tadds navigate: pure strapdown navigation (core/mechanization.hpp) on any IMU file.
//   tadds navigate --imu IMU.csv --init "lat_deg=45,lon_deg=126,h_m=5000,vn_mps=200,yaw_deg=0" --out NAV.csv
//   tadds navigate --imu simu_1_imu.csv --init-from simu_1_truth.csv --out nav.csv
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/mechanization.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"

namespace tadds::cli {

namespace {

struct NavigateArgs {
  std::string imu, init, init_from, out;
  std::size_t every = 1;
  bool no_coning = false, no_sculling = false, quiet = false;
};

// "key=value,key=value" with the unit in every key.
core::NavState parse_init(const std::string& text) {
  static const std::vector<std::string> keys = {"lat_deg", "lon_deg",  "h_m",       "vn_mps", "ve_mps",
                                                "vd_mps",  "roll_deg", "pitch_deg", "yaw_deg"};
  std::map<std::string, double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    if (eq == std::string::npos || std::find(keys.begin(), keys.end(), key) == keys.end())
      throw Error(
          fmt::format("--init: '{}' is not key=value with a key among lat_deg, lon_deg, h_m, vn_mps, ve_mps, "
                      "vd_mps, roll_deg, pitch_deg, yaw_deg",
                      item));
    const std::string val = item.substr(eq + 1);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(val, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != val.size() || val.empty() || !std::isfinite(x))
      throw Error(fmt::format("--init: {}: '{}' is not a finite number", key, val));
    if (v.count(key)) throw Error(fmt::format("--init: {} given twice", key));
    v[key] = x;
  }
  for (const char* req : {"lat_deg", "lon_deg", "h_m"})
    if (!v.count(req)) throw Error(fmt::format("--init: {} is required (velocity and attitude default to 0)", req));
  auto get = [&](const char* k) { return v.count(k) ? v[k] : 0.0; };
  if (std::abs(get("lat_deg")) >= 89.0) throw Error("--init: lat_deg must be within ±89°");
  core::NavState s;
  s.lat_rad = units::deg(get("lat_deg"));
  s.lon_rad = units::deg(get("lon_deg"));
  s.h_m = get("h_m");
  s.vel_n_mps = core::Vec3(get("vn_mps"), get("ve_mps"), get("vd_mps"));
  s.q_bn = core::euler_to_quat(
      core::Vec3(units::deg(get("roll_deg")), units::deg(get("pitch_deg")), units::deg(get("yaw_deg"))));
  return s;
}

// The row of a navigation or truth file at `t_ns` (±1 µs): position, velocity and attitude from
// q?_bn, q?_an or roll/pitch/yaw columns.
core::NavState init_from_file(const std::string& path, core::TimeNs t_ns) {
  io::CsvReader r(path);
  const std::size_t ct = r.index("t_s"), clat = r.index("lat_rad"), clon = r.index("lon_rad"), ch = r.index("h_m");
  const std::size_t cv[3] = {r.index("vn_mps"), r.index("ve_mps"), r.index("vd_mps")};
  std::vector<std::size_t> cq;
  for (const char* frame : {"bn", "an"}) {
    if (r.has(fmt::format("qw_{}", frame))) {
      for (const char* c : {"qw", "qx", "qy", "qz"}) cq.push_back(r.index(fmt::format("{}_{}", c, frame)));
      break;
    }
  }
  std::vector<std::size_t> ce;
  if (cq.empty())
    for (const char* c : {"roll_rad", "pitch_rad", "yaw_rad"}) ce.push_back(r.index(c));
  double first = NAN, last = NAN;
  while (r.next()) {
    const double t = r.get(ct);
    if (std::isnan(first)) first = t;
    last = t;
    if (std::llabs(core::s_to_ns(t) - t_ns) > 1000) continue;
    core::NavState s;
    s.lat_rad = r.get(clat);
    s.lon_rad = r.get(clon);
    s.h_m = r.get(ch);
    for (int i = 0; i < 3; ++i) s.vel_n_mps[i] = r.get(cv[i]);
    if (!cq.empty()) {
      const core::Quat q(r.get(cq[0]), r.get(cq[1]), r.get(cq[2]), r.get(cq[3]));
      if (std::abs(q.norm() - 1.0) > 1e-6)
        throw Error(fmt::format("{}: attitude quaternion has norm {}", r.where(cq[0]), q.norm()));
      s.q_bn = q.normalized();
    } else {
      s.q_bn = core::euler_to_quat(core::Vec3(r.get(ce[0]), r.get(ce[1]), r.get(ce[2])));
    }
    s.stamp_ns = t_ns;
    return s;
  }
  throw Error(fmt::format("{}: no row at t_s = {} (the start of the first IMU interval); the file covers [{}, {}] s",
                          path, core::ns_to_s(t_ns), first, last));
}

int run_navigate(const NavigateArgs& a) {
  if (a.init.empty() == a.init_from.empty()) throw Error("navigate: give exactly one of --init and --init-from");
  io::ImuCsvReader in(a.imu);
  auto first = in.next();
  if (!first) throw Error(fmt::format("{}: no IMU samples", a.imu));
  const core::TimeNs t0 = first->stamp_ns - core::s_to_ns(first->dt_s);
  core::NavState init = a.init.empty() ? init_from_file(a.init_from, t0) : parse_init(a.init);
  init.stamp_ns = t0;
  core::MechanizationOptions opt;
  opt.coning = !a.no_coning;
  opt.sculling = !a.no_sculling;
  core::Strapdown ins(init, opt);
  io::NavCsvWriter out(a.out, {fmt::format("tadds navigate: {} ({}), pure strapdown", a.imu,
                                           a.init.empty() ? "initial state from " + a.init_from : "--init " + a.init)});
  auto write = [&out](const core::NavState& s, const core::ImuIncrement* imu, std::uint64_t seq) {
    core::NavSample n;
    n.stamp_ns = s.stamp_ns;
    n.lat_rad = s.lat_rad;
    n.lon_rad = s.lon_rad;
    n.h_m = s.h_m;
    n.vel_n_mps = s.vel_n_mps;
    n.q_an = s.q_bn;
    n.seq = seq;
    n.validity = core::kNavValidPosition | core::kNavValidVelocity | core::kNavValidAttitude;
    if (imu) {  // mean rate and specific force over the sample interval
      n.omega_ia_a_radps = imu->dtheta_b_rad / imu->dt_s;
      n.f_a_mps2 = imu->dv_b_mps / imu->dt_s;
      n.validity = core::kNavValidAll;
    }
    out.write(n);
  };
  write(init, nullptr, 0);
  std::uint64_t k = 0;
  for (std::optional<core::ImuIncrement> s = first; s; s = in.next()) {
    const core::NavState& st = ins.update(*s);
    ++k;
    if (k % a.every == 0) write(st, &*s, k);
  }
  out.close();
  if (!a.quiet) {
    const core::NavState& e = ins.state();
    std::cout << fmt::format("tadds navigate: {} samples, {:.3f} s, final lat {:.9f}° lon {:.9f}° h {:.3f} m -> {}\n",
                             k, core::ns_to_s(e.stamp_ns - t0), units::to_deg(e.lat_rad), units::to_deg(e.lon_rad),
                             e.h_m, a.out);
  }
  return 0;
}

}  // namespace

void register_navigate(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<NavigateArgs>();
  auto* sub = app.add_subcommand("navigate", "Pure strapdown navigation on an IMU file");
  sub->add_option("--imu", args->imu, "IMU file (io/imu_csv.hpp format: t_s, dt_s, dtheta_*_rad, dv_*_mps)")
      ->required();
  sub->add_option("--init", args->init,
                  "Initial state at the start of the first IMU interval: "
                  "lat_deg=..,lon_deg=..,h_m=..[,vn_mps=..,ve_mps=..,vd_mps=..,roll_deg=..,pitch_deg=..,yaw_deg=..]");
  sub->add_option("--init-from", args->init_from,
                  "Take the initial state from the row of a navigation or truth CSV at the start of the first IMU "
                  "interval (e.g. simu_<id>_truth.csv of tadds simulate)");
  sub->add_option("--out", args->out, "Navigation output (io/nav_csv.hpp format)")->required();
  sub->add_option("--every", args->every, "Write every N-th solution (default 1)")->check(CLI::PositiveNumber);
  sub->add_flag("--no-coning", args->no_coning, "Switch off the two-sample coning correction");
  sub->add_flag("--no-sculling", args->no_sculling, "Switch off the rotation and sculling corrections");
  sub->add_flag("--quiet", args->quiet, "No summary line");
  sub->callback([args, &ctx] { ctx.exit_code = run_navigate(*args); });
}

}  // namespace tadds::cli
