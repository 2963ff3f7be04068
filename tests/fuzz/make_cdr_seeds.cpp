// Writes the seed corpora of the CDR fuzz targets (corpus/cdr_imu, cdr_nav, cdr_state) from the
// flight they run with (cdr_common.hpp: 0.5 s of the built-in scenario, as `tadds simulate`
// makes it) and from the estimates the Aligner publishes on it: valid streams and slightly broken
// ones (gaps, time backwards, bad values, big-endian, truncated). Usage: fuzz_make_cdr_seeds DIR
// (writes DIR/cdr_imu/... ; the corpus is tests/fuzz/corpus).
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "cdr_common.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tadds::fuzz;
using Bytes = std::vector<std::uint8_t>;

template <class T>
Bytes big_endian(const T& m) {
  std::vector<char> buf(T::getMaxCdrSerializedSize() + 4);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  m.serialize(ser);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(ser.getSerializedDataLength())};
}

/// Frames of cdr_common.hpp: a length byte, then the payload.
template <class T>
Bytes frames(const std::vector<T>& msgs, std::function<Bytes(const T&)> ser = serialize<T>) {
  Bytes out;
  for (const T& m : msgs) {
    const Bytes b = ser(m);
    out.push_back(static_cast<std::uint8_t>(b.size()));
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

template <class T>
std::vector<T> pick(const std::vector<T>& v, std::initializer_list<std::pair<std::size_t, std::size_t>> ranges) {
  std::vector<T> out;
  for (const auto& [a, b] : ranges)
    for (std::size_t i = a; i < b; ++i) out.push_back(v.at(i));
  return out;
}

void write(const fs::path& p, const Bytes& b) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path dir = argv[1];
  const Flight& f = flight();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // cdr_imu: the SIMU stream (the MINS stream is the flight's own).
  const auto& imu = f.imu_msgs;
  write(dir / "cdr_imu/flight.bin", frames(pick(imu, {{0, 20}})));
  write(dir / "cdr_imu/gap_bridged.bin", frames(pick(imu, {{0, 10}, {14, 20}})));
  write(dir / "cdr_imu/gap_restart.bin", frames(pick(imu, {{0, 6}, {80, 86}})));
  write(dir / "cdr_imu/backwards_duplicate.bin", frames(pick(imu, {{0, 6}, {5, 6}, {4, 5}, {6, 9}})));
  {
    auto v = pick(imu, {{0, 8}});
    v[3].dtheta_b()[1] = nan;
    v[4].status(tadds::IMU_STATUS_GYRO_SATURATED);
    v[5].interval_ns(0);
    v[6].seq(v[5].seq());
    write(dir / "cdr_imu/bad_values.bin", frames(v));
  }
  write(dir / "cdr_imu/big_endian.bin", frames<tadds::ImuSample>(pick(imu, {{0, 10}}), big_endian<tadds::ImuSample>));
  {
    Bytes b = frames(pick(imu, {{0, 5}}));
    const Bytes last = serialize(imu.at(5));
    b.push_back(static_cast<std::uint8_t>(last.size()));
    b.insert(b.end(), last.begin(), last.begin() + 40);
    write(dir / "cdr_imu/truncated.bin", b);
  }
  {
    auto v = pick(imu, {{0, 4}});
    for (auto& m : v) m.sensor_id(2);
    const auto w = pick(imu, {{0, 6}});
    v.insert(v.end(), w.begin(), w.end());
    write(dir / "cdr_imu/other_sensor.bin", frames(v));
  }

  // cdr_nav: the MINS stream (the SIMU stream is the flight's own).
  const auto& nav = f.nav_msgs;
  write(dir / "cdr_nav/flight.bin", frames(pick(nav, {{0, 20}})));
  write(dir / "cdr_nav/gap.bin", frames(pick(nav, {{0, 8}, {24, 30}})));
  write(dir / "cdr_nav/backwards_duplicate.bin", frames(pick(nav, {{0, 6}, {5, 6}, {3, 4}, {6, 10}})));
  {
    auto v = pick(nav, {{0, 12}});
    v[2].q_an()[0] = 0.5;
    v[3].lat_rad(nan);
    v[4].validity(tadds::NAV_VALID_POSITION | tadds::NAV_VALID_VELOCITY | tadds::NAV_VALID_ATTITUDE);
    v[5].source_id(3);
    write(dir / "cdr_nav/bad_values.bin", frames(v));
  }
  {
    auto v = pick(nav, {{0, 3}});
    for (auto& m : v) m.source_id(5);
    const auto w = pick(nav, {{0, 10}});
    v.insert(v.end(), w.begin(), w.end());
    write(dir / "cdr_nav/other_source_first.bin", frames(v));
  }
  write(dir / "cdr_nav/big_endian.bin",
        frames<tadds::NavSolution>(pick(nav, {{0, 12}}), big_endian<tadds::NavSolution>));

  // cdr_state: estimates the Aligner publishes on the flight.
  std::vector<tadds::AlignmentState> states;
  {
    tadds::pipeline::Aligner a(tadds::config::aligner_config(f.installation, 1));
    a.set_estimate_callback(
        [&](const tadds::pipeline::AlignmentEstimate& e) { states.push_back(tadds::dds::to_msg(e)); });
    tadds::pipeline::run_offline(a, f.nav, f.imu);
  }
  if (states.size() < 2) {
    std::fprintf(stderr, "fuzz_make_cdr_seeds: the flight gave %zu estimates\n", states.size());
    return 1;
  }
  const tadds::AlignmentState last = states.back();
  write(dir / "cdr_state/last.bin", serialize(last));
  write(dir / "cdr_state/first.bin", serialize(states.front()));
  write(dir / "cdr_state/big_endian.bin", big_endian(last));
  {
    auto m = last;
    m.sensor_id(2);
    write(dir / "cdr_state/other_sensor.bin", serialize(m));
    m = last;
    m.stamp_ns(m.stamp_ns() - 100'000'000'000);
    write(dir / "cdr_state/too_old.bin", serialize(m));
    m = last;
    m.zeta_stat_sigma_rad()[1] = nan;
    m.lever_arm_err_sigma_a_m()[0] = 0.0;
    write(dir / "cdr_state/bad_sigma.bin", serialize(m));
    m = last;
    m.variant(static_cast<tadds::FilterVariant>(7));
    m.accel_bias_sigma_b_mps2()[2] = -1.0;
    write(dir / "cdr_state/bad_variant_bias_sigma.bin", serialize(m));
  }
  std::printf("fuzz_make_cdr_seeds: wrote %s/cdr_imu, cdr_nav, cdr_state\n", dir.c_str());
  return 0;
}
