// sim::load_scenario on arbitrary bytes (an `installation:` path in it is read relative to the
// input file, in the temporary directory). What it accepts must validate and be written back by
// scenario_to_yaml as text it loads again; a scenario of at most 1 s of flight is also simulated.
// Bad input is a tadds::Error naming the file.
#include "fuzz_common.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

namespace {
// Longer flights cost more than they find: the simulation of each sample does not depend on
// the flight's length.
constexpr double kMaxSimulatedS = 1.0;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sim = tadds::sim;
  using tadds::fuzz::fail;
  static tadds::fuzz::InputFile file("scenario", ".yaml");
  const std::string& path = file.write(data, size);
  sim::Scenario s;
  try {
    s = sim::load_scenario(path);
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
    return 0;
  }
  try {
    s.validate();
  } catch (const tadds::Error& e) {
    fail(std::string("a loaded scenario does not validate: ") + e.what());
  }
  const std::string text = sim::scenario_to_yaml(s);
  try {
    sim::parse_scenario(text, path);
  } catch (const tadds::Error& e) {
    fail(std::string("scenario_to_yaml wrote what the reader refuses: ") + e.what() + "\n" + text);
  }
  double duration_s = 0.0;
  for (const auto& seg : s.flight.segments) duration_s += seg.duration_s;
  if (duration_s <= kMaxSimulatedS && s.simu.size() <= 4) {
    try {
      sim::SimOptions opt;
      opt.imu_ideal = false;
      sim::simulate(s, s.seed, opt);
    } catch (const tadds::Error&) {
      // A flight the trajectory cannot fly (e.g. a turn that does not fit): refused by name.
    }
  }
  return 0;
}
