#pragma once
// The installation schema for other readers and writers of the libraries (the scenario file embeds
// it or refers to a file of it; the calibration file reuses its pieces). Internal.
#include <yaml-cpp/yaml.h>

#include <string>

#include "tadds/config/installation.hpp"
#include "yaml_reader.hpp"

namespace tadds::config::detail {

/// Reads an installation mapping at key path `prefix` ("" for a file of its own), validated.
Installation read_installation(const YamlReader& r, const YAML::Node& root, const std::string& prefix);
/// The `structure:` mapping of a station (model, flexure, vibration), range-checked; keys absent
/// keep the values of `f` and `v`.
void read_structure(const YamlReader& r, const YAML::Node& n, const std::string& path, FlexureSpec& f,
                    VibrationSpec& v);
void emit_installation(YAML::Emitter& e, const Installation& inst);
void emit_vibration(YAML::Emitter& e, const VibrationSpec& v);
void emit_flexure_keys(YAML::Emitter& e, const FlexureSpec& fx);

}  // namespace tadds::config::detail
