#pragma once
// Conversions between the core sample types and the IDL types. Field for field, no math.

#include <cstdint>

#include "tadds/core/types.hpp"
#include "tadds/dds/types.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::dds {

tadds::ImuSample to_msg(const core::ImuIncrement& s, std::uint32_t sensor_id);
core::ImuIncrement from_msg(const tadds::ImuSample& m);
/// Fills `m` in place (a loaned sample of the per-sensor topic, or any other).
void to_msg(const core::ImuIncrement& s, std::uint32_t sensor_id, tadds::ImuStreamSample& m);
core::ImuIncrement from_msg(const tadds::ImuStreamSample& m);

tadds::NavSolution to_msg(const core::NavSample& s, std::uint32_t source_id);
core::NavSample from_msg(const tadds::NavSolution& m);

tadds::AlignmentState to_msg(const pipeline::AlignmentEstimate& e);
pipeline::AlignmentEstimate from_msg(const tadds::AlignmentState& m);

}  // namespace tadds::dds
