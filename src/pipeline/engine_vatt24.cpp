#include "engine.hpp"

namespace tadds::pipeline::detail {

std::unique_ptr<EngineBase> make_engine_vatt24(const AlignerConfig& cfg) {
  return std::make_unique<Engine<filter::LayoutVAtt24>>(cfg);
}

}  // namespace tadds::pipeline::detail
