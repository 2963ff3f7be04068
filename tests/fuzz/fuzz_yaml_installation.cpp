// config::load_installation on arbitrary bytes. What it accepts must validate, its own writer's
// text must load again, and each station's tuning must either build an Aligner or be refused with
// a tadds::Error; bad input is a tadds::Error naming the file.
#include "fuzz_common.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/pipeline/aligner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tadds::fuzz::fail;
  namespace config = tadds::config;
  static tadds::fuzz::InputFile file("installation", ".yaml");
  const std::string& path = file.write(data, size);
  config::Installation inst;
  try {
    inst = config::load_installation(path);
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
    return 0;
  }
  try {
    inst.validate();
  } catch (const tadds::Error& e) {
    fail(std::string("a loaded installation does not validate: ") + e.what());
  }
  const std::string text = config::installation_to_yaml(inst);
  try {
    config::parse_installation(text, "installation_to_yaml");
  } catch (const tadds::Error& e) {
    fail(std::string("installation_to_yaml wrote what the reader refuses: ") + e.what() + "\n" + text);
  }
  for (const std::uint32_t id : inst.sensor_ids()) {
    try {
      tadds::pipeline::Aligner a(config::aligner_config(inst, id));
    } catch (const tadds::Error&) {
      // A model the station cannot run: refused by name, as documented.
    }
  }
  return 0;
}
