// io::StateCsvReader (the resume of a restarted aligner reads its own state files) on arbitrary
// bytes: bad data is a tadds::Error naming the file, except a torn final line, which ends the data.
#include "fuzz_common.hpp"
#include "tadds/io/state_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tadds::fuzz::InputFile file("state", ".csv");
  const std::string& path = file.write(data, size);
  try {
    tadds::io::StateCsvReader r(path, 7);
    while (const auto e = r.next()) tadds::fuzz::check(e->sensor_id == 7, "state of another sensor_id");
    // After the end (or a torn final line) the reader stays at the end.
    tadds::fuzz::check(!r.next(), "a state after the end of the data");
  } catch (const tadds::Error& e) {
    tadds::fuzz::expect_names(e, path);
  }
  return 0;
}
