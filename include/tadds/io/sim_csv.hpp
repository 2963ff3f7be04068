#pragma once
// Simulator output files (the MINS and IMU files use nav_csv.hpp and imu_csv.hpp):
//
// Aircraft truth: the MINS navigation format (nav_csv.hpp) of the error-free truth.
//
// SIMU truth, one row per instant (row 0: the start of the first IMU interval, then one row per
// IMU sample, at its stamp). n is NED at the SIMU, b the SIMU body, a the MINS body:
//   t_s, lat_rad, lon_rad, h_m, vn_mps, ve_mps, vd_mps, qw_bn, qx_bn, qy_bn, qz_bn,
//   roll_rad, pitch_rad, yaw_rad, w{x,y,z}_ib_b_radps, f{x,y,z}_b_mps2,
//   zeta_{x,y,z}_rad, zeta_stat_{x,y,z}_rad, zeta_flex_{x,y,z}_rad, zeta_vib_{x,y,z}_rad,
//   zeta_rate_{x,y,z}_radps, qw_ab, qx_ab, qy_ab, qz_ab,
//   lever_{x,y,z}_m, lever_rate_{x,y,z}_mps, dlever_stat_{x,y,z}_m, dlever_flex_{x,y,z}_m,
//   dlever_vib_{x,y,z}_m, accel_bias_{x,y,z}_mps2, gyro_bias_{x,y,z}_radps
// (ζ, lever arm and its parts as in sim/simulate.hpp). Reading checks every column is present and
// names file, line and column on bad data.

#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::io {

const std::vector<std::string>& simu_truth_csv_columns();

void write_simu_truth_csv(const std::string& path, const sim::SimuTruthSample& initial,
                          const std::vector<sim::SimuTruthSample>& samples,
                          const std::vector<std::string>& comments = {});
std::vector<sim::SimuTruthSample> read_simu_truth_csv(const std::string& path);

}  // namespace tadds::io
