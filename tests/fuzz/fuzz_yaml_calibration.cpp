// config::load_calibration (`tadds align --warm-start`) on arbitrary bytes. What it accepts must be
// written back by calibration_to_yaml as text it loads again; each station's warm start either
// builds an Aligner or is refused with a tadds::Error. Bad input is a tadds::Error naming the file.
#include "fuzz_common.hpp"
#include "tadds/config/calibration.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/pipeline/aligner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace config = tadds::config;
  static tadds::fuzz::InputFile file("calibration", ".yaml");
  const std::string& path = file.write(data, size);
  config::Calibration cal;
  try {
    cal = config::load_calibration(path);
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
    return 0;
  }
  const std::string text = config::calibration_to_yaml(cal);
  try {
    config::parse_calibration(text, "calibration_to_yaml");
  } catch (const tadds::Error& e) {
    tadds::fuzz::fail(std::string("calibration_to_yaml wrote what the reader refuses: ") + e.what() + "\n" + text);
  }
  const config::Installation inst = config::default_installation();
  for (const config::StationCalibration& c : cal.stations) {
    config::StationSpec station = inst.stations.front();
    station.sensor_id = c.sensor_id;
    try {
      const config::StationPrior prior = config::warm_start_prior(c, station);
      tadds::pipeline::Aligner a(config::aligner_config(station, inst.mins, &prior));
    } catch (const tadds::Error&) {
      // A calibration unfit for a warm start: refused by name, as documented.
    }
  }
  return 0;
}
