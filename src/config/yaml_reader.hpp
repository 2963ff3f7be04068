#pragma once
// Strict reading of the YAML files of tadds (installation, scenario, calibration): every error
// names the file, line, column and key path; unknown keys are errors listing the allowed ones;
// numbers must be finite. Internal to the libraries (yaml-cpp is not a public dependency).
//
// The rule for every number that enters from a file (docs/installation.md): finite, in the
// physically possible range stated by the reader (range() / positive()), in the unit of its key.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tadds/core/error.hpp"
#include "tadds/core/types.hpp"

namespace tadds::config::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& what) const {
    const YAML::Mark m = n.Mark();
    if (m.line >= 0) throw Error(fmt::format("{}:{}:{}: {}: {}", source_, m.line + 1, m.column + 1, path, what));
    throw Error(fmt::format("{}: {}: {}", source_, path, what));
  }

  void expect_map(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(n, path, "expected a mapping (key: value)");
  }

  /// Rejects keys not in `allowed`, naming the key and listing the allowed ones.
  void check_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) const {
    expect_map(map, path);
    for (const auto& kv : map) {
      // A list or mapping as a key (`[a]: 1`, `? {a: 1}`) has no name to check.
      if (kv.first.IsSequence() || kv.first.IsMap())
        fail(kv.first, path.empty() ? "(top level)" : path, "expected a key name, not a list or mapping");
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, key), fmt::format("unknown key '{}' (allowed here: {})", key, list));
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, path, fmt::format("'{}' is not a number", n.Scalar()));
    }
    if (!std::isfinite(v)) fail(n, path, "must be finite");
    return v;
  }

  double get(const YAML::Node& map, const std::string& path, const std::string& key, double def) const {
    const YAML::Node n = map[key];
    return n ? number(n, join(path, key)) : def;
  }

  /// A 3-vector: [x, y, z], or one number for all three axes.
  core::Vec3 get3(const YAML::Node& map, const std::string& path, const std::string& key, const core::Vec3& def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    const std::string p = join(path, key);
    if (n.IsScalar()) return core::Vec3::Constant(number(n, p));
    if (!n.IsSequence() || n.size() != 3) fail(n, p, "expected [x, y, z] or one number");
    return core::Vec3(number(n[0], p + "[0]"), number(n[1], p + "[1]"), number(n[2], p + "[2]"));
  }

  std::optional<core::Vec3> get3_opt(const YAML::Node& map, const std::string& path, const std::string& key) const {
    if (!map[key]) return std::nullopt;
    return get3(map, path, key, core::Vec3::Zero());
  }

  /// A number in file units times `scale` (to SI), or `current` (already SI) when absent.
  double getu(const YAML::Node& map, const std::string& path, const std::string& key, double current,
              double scale) const {
    return map[key] ? number(map[key], join(path, key)) * scale : current;
  }
  core::Vec3 get3u(const YAML::Node& map, const std::string& path, const std::string& key, const core::Vec3& current,
                   double scale) const {
    return map[key] ? (get3(map, path, key, core::Vec3::Zero()) * scale).eval() : current;
  }

  /// One quantity that may be given in either of two units (e.g. mounting_sigma_deg or
  /// mounting_sigma_arcmin): at most one of the keys; SI result, `current` when absent.
  core::Vec3 get3_either(const YAML::Node& map, const std::string& path, const std::string& key_a, double scale_a,
                         const std::string& key_b, double scale_b, const core::Vec3& current) const {
    if (map[key_a] && map[key_b])
      fail(map[key_b], join(path, key_b), fmt::format("give one of '{}' and '{}', not both", key_a, key_b));
    if (map[key_a]) return get3u(map, path, key_a, current, scale_a);
    return get3u(map, path, key_b, current, scale_b);
  }
  double get_either(const YAML::Node& map, const std::string& path, const std::string& key_a, double scale_a,
                    const std::string& key_b, double scale_b, double current) const {
    if (map[key_a] && map[key_b])
      fail(map[key_b], join(path, key_b), fmt::format("give one of '{}' and '{}', not both", key_a, key_b));
    if (map[key_a]) return getu(map, path, key_a, current, scale_a);
    return getu(map, path, key_b, current, scale_b);
  }

  bool get_bool(const YAML::Node& map, const std::string& path, const std::string& key, bool def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "expected true or false");
    }
  }

  std::string get_string(const YAML::Node& map, const std::string& path, const std::string& key,
                         const std::string& def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    if (!n.IsScalar()) fail(n, join(path, key), "expected a string");
    return n.Scalar();
  }

  std::uint64_t get_uint(const YAML::Node& map, const std::string& path, const std::string& key,
                         std::uint64_t def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    try {
      if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') throw YAML::Exception(n.Mark(), "");
      return n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "expected a non-negative integer");
    }
  }

  std::uint32_t get_uint32(const YAML::Node& map, const std::string& path, const std::string& key,
                           std::uint32_t def) const {
    const std::uint64_t v = get_uint(map, path, key, def);
    if (v > 0xFFFFFFFFULL) fail(map[key], join(path, key), "must fit in 32 bits");
    return static_cast<std::uint32_t>(v);
  }

  int get_int(const YAML::Node& map, const std::string& path, const std::string& key, int def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "expected an integer");
    }
  }

  // ---- range checks of values already read (the node locates the message) ----
  void range(const YAML::Node& map, const std::string& path, const std::string& key, double v, double lo, double hi,
             const std::string& unit = "") const {
    if (!(v >= lo && v <= hi))
      fail(map[key] ? map[key] : map, join(path, key),
           fmt::format("{:g}{} is outside the allowed range [{:g}, {:g}]{}", v, unit.empty() ? "" : " " + unit, lo, hi,
                       unit.empty() ? "" : " " + unit));
  }
  void range3(const YAML::Node& map, const std::string& path, const std::string& key, const core::Vec3& v, double lo,
              double hi, const std::string& unit = "") const {
    for (int i = 0; i < 3; ++i) range(map, path, key, v[i], lo, hi, unit);
  }

  /// Parses text; a syntax error names the file, line and column.
  static YAML::Node load(const std::string& text, const std::string& source) {
    try {
      return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw Error(fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
    }
  }

 private:
  std::string source_;
};

/// Reads a whole text file; throws naming the file (and the OS error) if it cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace tadds::config::detail
