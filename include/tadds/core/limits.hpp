#pragma once
// What is physically possible, in one place. The rule for every number that enters tadds (a CSV
// cell, a scenario or installation value, a command-line option, a DDS sample): it is checked to
// be finite and inside the range below before anything uses it. Offline, a value outside is an
// error naming file:line:column (or the key, or the option) and the range; live, the sample is
// dropped, counted as bad input and logged with its topic and sequence number. Sizes that follow
// from the input (samples to simulate, rows to write) are estimated before the work starts and
// checked against a stated limit (kMaxSimulatedSamples). docs/reliability.md lists every reader.
//
// The bounds are generous on purpose: they reject what no sensor or vehicle can produce (a
// corrupted cell, degrees given for radians, a unit slip of 1e3), not unusual flights.
#include <cfloat>
#include <cmath>
#include <optional>
#include <string>

#include "tadds/core/types.hpp"

namespace tadds::core::limits {

/// A closed interval with the unit of its bounds, for messages ("outside [-1.5708, 1.5708] rad").
struct Range {
  double lo, hi;
  const char* unit;
  bool contains(double v) const { return std::isfinite(v) && v >= lo && v <= hi; }
};

/// Any finite number.
inline constexpr Range kFinite{-DBL_MAX, DBL_MAX, ""};
/// |angular rate| [rad/s]: 100 rad/s = 5730 °/s, above every tactical gyro's range (≤ 2000 °/s).
inline constexpr double kMaxRate_radps = 100.0;
/// |specific force| [m/s²]: 2000 m/s² ≈ 204 g, above shock-rated MEMS accelerometers (200 g).
inline constexpr double kMaxSpecificForce_mps2 = 2000.0;
/// |velocity component| [m/s]: 3000 m/s ≈ Mach 9.
inline constexpr double kMaxSpeed_mps = 3000.0;
/// One IMU integration interval [s]: (0, 1]; 1 Hz is below any strapdown output rate.
inline constexpr Range kImuInterval_s{1e-6, 1.0, "s"};
/// Time stamps [s]: within ±2^62 ns (146 years about the time base's zero, e.g. the Unix epoch),
/// so that every difference of two stamps and every stamp plus a period stays within int64 ns.
inline constexpr Range kTime_s{-4.6e9, 4.6e9, "s"};
inline constexpr Range kLatitude_rad{-1.5707963267948966 - 1e-12, 1.5707963267948966 + 1e-12, "rad"};
inline constexpr Range kLongitude_rad{-6.283185307179586, 6.283185307179586, "rad"};
/// Height above the ellipsoid [m]: from below the Dead Sea shore to the edge of space.
inline constexpr Range kHeight_m{-2000.0, 100000.0, "m"};
inline constexpr Range kVelocity_mps{-kMaxSpeed_mps, kMaxSpeed_mps, "m/s"};
inline constexpr Range kRate_radps{-kMaxRate_radps, kMaxRate_radps, "rad/s"};
inline constexpr Range kSpecificForce_mps2{-kMaxSpecificForce_mps2, kMaxSpecificForce_mps2, "m/s^2"};
/// Euler angles [rad] (roll and yaw may be given in [0, 2π) as well as in (-π, π]).
inline constexpr Range kEulerAngle_rad{-6.283185307179586, 6.283185307179586, "rad"};
inline constexpr Range kPitch_rad{-1.5707963267948966 - 1e-9, 1.5707963267948966 + 1e-9, "rad"};
/// Samples one run may simulate per sensor: 2.5e6 is 3.5 h at 200 Hz, a few GB of memory and of
/// truth CSV (about 1.5 kB per row). Sizes follow from the scenario's durations and rates and are
/// checked before any memory is taken.
inline constexpr double kMaxSimulatedSamples = 2.5e6;

/// The angle increment range over an interval of dt_s seconds [rad].
inline Range angle_increment(double dt_s) {
  return {-kMaxRate_radps * dt_s, kMaxRate_radps * dt_s, "rad"};
}
/// The velocity increment range over an interval of dt_s seconds [m/s].
inline Range velocity_increment(double dt_s) {
  return {-kMaxSpecificForce_mps2 * dt_s, kMaxSpecificForce_mps2 * dt_s, "m/s"};
}

/// "value 1e+308 outside [-0.5, 0.5] rad" (empty if inside).
std::string outside(double v, const Range& r);

/// The first field of `s` that is not finite or not possible, as "dtheta_y_rad = 1e+308 outside
/// [-0.5, 0.5] rad"; nullopt if the whole sample is possible. Names are the CSV column names.
std::optional<std::string> check(const ImuIncrement& s);
std::optional<std::string> check(const NavSample& s);

}  // namespace tadds::core::limits
