// tadds denoise: the paper's db8 wavelet cascade on an IMU file, batch or streaming.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "commands.hpp"
#include "tadds/core/error.hpp"
#include "tadds/denoise/cascade.hpp"
#include "tadds/denoise/streaming.hpp"
#include "tadds/io/imu_csv.hpp"

namespace tadds::cli {
namespace {

struct DenoiseOptions {
  std::string in, out;
  double fs_hz = 0.0;  // 0: 1 / dt_s of the first sample
  std::string wavelet = "db8";
  int accel_level = -1, gyro_level = -1;  // -1: paper Table 3 for the rate
  int threshold_levels = 1;
  std::string threshold = "soft";
  std::string stage2 = "overlap-band";
  std::string mode = "batch";
  std::string boundary = "symmetric";
  std::string sigma;  // empty: record (batch), window (stream)
  double sigma_window_s = 5.0;
  double fixed_sigma_dtheta_rad = 0.0, fixed_sigma_dv_mps = 0.0;
  long lookahead_samples = -1;  // -1: the exact delay
  std::string on_gap = "error";
};

denoise::CascadeConfig make_config(const DenoiseOptions& o, double fs_hz) {
  denoise::CascadeConfig c;
  if (o.accel_level < 0 || o.gyro_level < 0) c = denoise::CascadeConfig::for_rate(fs_hz);
  c.fs_hz = fs_hz;
  if (o.accel_level >= 0) c.accel_level = o.accel_level;
  if (o.gyro_level >= 0) c.gyro_level = o.gyro_level;
  c.wavelet = o.wavelet;
  c.threshold_levels = o.threshold_levels;
  c.threshold = denoise::threshold_mode_from_string(o.threshold);
  c.stage2 = denoise::stage2_reading_from_string(o.stage2);
  c.boundary = denoise::boundary_from_string(o.boundary);
  c.sigma = denoise::sigma_source_from_string(o.sigma.empty() ? (o.mode == "stream" ? "window" : "record") : o.sigma);
  c.sigma_window_s = o.sigma_window_s;
  c.fixed_sigma_dtheta_rad = o.fixed_sigma_dtheta_rad;
  c.fixed_sigma_dv_mps = o.fixed_sigma_dv_mps;
  c.validate();
  return c;
}

std::vector<std::string> provenance(const denoise::CascadeConfig& c, const DenoiseOptions& o,
                                    const std::string& extra) {
  return {fmt::format(
      "tadds denoise of {}: {} at {} Hz, gyro L = {}, accelerometer L = {}, d = {}, {} threshold, "
      "stage 2 {}, sigma {}, {} mode{}",
      o.in, c.wavelet, c.fs_hz, c.gyro_level, c.accel_level, c.threshold_levels, denoise::to_string(c.threshold),
      denoise::to_string(c.stage2), denoise::to_string(c.sigma), o.mode, extra)};
}

double rate_of(const core::ImuIncrement& first, const std::string& path) {
  if (!(first.dt_s > 0.0)) throw Error(fmt::format("{}: first sample has dt_s = {}; give --fs", path, first.dt_s));
  return 1.0 / first.dt_s;
}

void run_batch(const DenoiseOptions& o) {
  const auto in = io::read_imu_csv(o.in);
  if (in.empty()) throw Error(fmt::format("{}: no samples", o.in));
  const denoise::CascadeConfig c = make_config(o, o.fs_hz > 0.0 ? o.fs_hz : rate_of(in.front(), o.in));
  std::vector<std::pair<std::size_t, std::size_t>> pieces;
  std::vector<core::ImuIncrement> out;
  out.reserve(in.size());
  try {
    pieces = denoise::split_at_gaps(in, c);
    if (pieces.size() > 1 && o.on_gap == "error") denoise::cascade_denoise(in, c);  // throws, naming the gap
    for (const auto& [first, last] : pieces) {
      const std::vector<core::ImuIncrement> piece(in.begin() + static_cast<std::ptrdiff_t>(first),
                                                  in.begin() + static_cast<std::ptrdiff_t>(last));
      const auto y = denoise::cascade_denoise(piece, c);
      out.insert(out.end(), y.begin(), y.end());
    }
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", o.in, e.what()));
  }
  io::write_imu_csv(
      o.out, out,
      provenance(c, o, fmt::format(", {} boundary, {} segment(s)", denoise::to_string(c.boundary), pieces.size())));
  spdlog::info("tadds denoise: {} samples in {} segment(s) -> {}", out.size(), pieces.size(), o.out);
}

void run_stream(const DenoiseOptions& o) {
  io::ImuCsvReader reader(o.in);
  auto first = reader.next();
  if (!first) throw Error(fmt::format("{}: no samples", o.in));
  const denoise::CascadeConfig c = make_config(o, o.fs_hz > 0.0 ? o.fs_hz : rate_of(*first, o.in));
  if (c.boundary != denoise::Boundary::kSymmetric)
    throw Error("tadds denoise: --mode stream is symmetric only (periodization needs the whole record)");
  denoise::StreamingConfig sc;
  sc.cascade = c;
  if (o.lookahead_samples >= 0) sc.lookahead_samples = static_cast<std::size_t>(o.lookahead_samples);
  denoise::StreamingDenoiser d(sc);
  io::ImuCsvWriter writer(o.out,
                          provenance(c, o, fmt::format(", delay {} samples ({} s)", d.delay_samples(), d.delay_s())));
  std::vector<core::ImuIncrement> out;
  std::size_t n_in = 0, n_out = 0, segments = 1;
  const auto drain = [&] {
    for (const auto& s : out) writer.write(s);
    n_out += out.size();
    out.clear();
  };
  try {
    for (auto s = first; s; s = reader.next()) {
      if (o.on_gap == "restart" && d.check(*s) == denoise::InputFault::kGap) {
        spdlog::warn("tadds denoise: gap before seq {}: ending the segment and starting a new one", s->seq);
        d.flush(out);
        ++segments;
      }
      d.push(*s, out);
      ++n_in;
      drain();
    }
    d.flush(out);
    drain();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", o.in, e.what()));
  }
  writer.close();
  spdlog::info("tadds denoise: {} samples in {} segment(s), delay {} samples ({} s) -> {}", n_out, segments,
               d.delay_samples(), d.delay_s(), o.out);
  if (n_out != n_in) throw Error(fmt::format("tadds denoise: internal error, {} samples in, {} out", n_in, n_out));
}

}  // namespace

void register_denoise(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<DenoiseOptions>();
  auto* sub = app.add_subcommand("denoise", "Wavelet cascade denoising of an IMU file (db8, batch or streaming)");
  sub->add_option("--in", opt->in, "IMU CSV file to read")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", opt->out, "IMU CSV file to write (same format, same time stamps)")->required();
  sub->add_option("--fs", opt->fs_hz, "nominal sample rate [Hz] (default: 1 / dt_s of the first sample)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--wavelet", opt->wavelet, "db1 ... db10 (haar = db1)")->capture_default_str();
  sub->add_option("--accel-level", opt->accel_level, "accelerometer level L (default: paper Table 3 for the rate)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--gyro-level", opt->gyro_level, "gyro level L (default: paper Table 3 for the rate)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--threshold-levels", opt->threshold_levels, "stage-2 bands d (paper: 1, at most 3)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--threshold", opt->threshold, "soft or hard")
      ->check(CLI::IsMember({"soft", "hard"}))
      ->capture_default_str();
  sub->add_option("--stage2", opt->stage2, "overlap-band (threshold d_(L+1..L+d)) or paper-text (literal reading)")
      ->check(CLI::IsMember({"overlap-band", "paper-text"}))
      ->capture_default_str();
  sub->add_option("--mode", opt->mode, "batch (whole file) or stream (the live denoiser, fixed delay)")
      ->check(CLI::IsMember({"batch", "stream"}))
      ->capture_default_str();
  sub->add_option("--boundary", opt->boundary, "batch boundary: symmetric or periodization")
      ->check(CLI::IsMember({"symmetric", "periodization"}))
      ->capture_default_str();
  sub->add_option("--sigma", opt->sigma, "noise sigma from: record (batch default), window (stream default), fixed")
      ->check(CLI::IsMember({"record", "window", "fixed"}));
  sub->add_option("--sigma-window-s", opt->sigma_window_s, "sigma window and universal-threshold N [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--fixed-sigma-dtheta-rad", opt->fixed_sigma_dtheta_rad, "--sigma fixed: gyro increment sigma [rad]")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--fixed-sigma-dv-mps", opt->fixed_sigma_dv_mps, "--sigma fixed: accelerometer increment sigma [m/s]")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--lookahead-samples", opt->lookahead_samples,
                  "stream: shorter delay than the exact one, at an accuracy cost (docs/denoise.md)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--on-gap", opt->on_gap, "a time step that is not 1/fs: error, or restart (denoise the pieces)")
      ->check(CLI::IsMember({"error", "restart"}))
      ->capture_default_str();
  sub->callback([opt, &ctx] {
    if (opt->mode == "stream" && opt->sigma == "record")
      throw Error("tadds denoise: --sigma record needs the whole file; use --mode batch or --sigma window");
    if (opt->mode == "batch" && opt->lookahead_samples >= 0)
      throw Error("tadds denoise: --lookahead-samples applies to --mode stream");
    if (opt->mode == "stream") {
      run_stream(*opt);
    } else {
      run_batch(*opt);
    }
    ctx.exit_code = 0;
  });
}

}  // namespace tadds::cli
