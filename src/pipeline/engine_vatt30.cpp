#include "engine.hpp"

namespace tadds::pipeline::detail {

std::unique_ptr<EngineBase> make_engine_vatt30(const AlignerConfig& cfg) {
  return std::make_unique<Engine<filter::LayoutVAtt30>>(cfg);
}

}  // namespace tadds::pipeline::detail
