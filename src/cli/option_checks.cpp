// The number rule of core/limits.hpp for the command line. CLI11 converts integers with
// strtoull/strtoll in base 0: "-1" for an unsigned option wraps to 2^64-1 and "010" is octal 8.
// Every numeric option of every subcommand gets a check here, by its declared type, so that no
// option can miss it: unsigned ones take plain decimal digits, signed ones an optional '-', and
// floating ones any finite number. Ranges beyond that are checked where each option is declared.
#include <cmath>
#include <cstdlib>
#include <string>

#include "commands.hpp"

namespace tadds::cli {
namespace {

bool all_digits(const std::string& s, std::size_t from) {
  if (s.size() <= from) return false;
  for (std::size_t i = from; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

/// Drops leading zeros so that CLI11 reads decimal ("010" -> "10", "-007" -> "-7").
std::string decimal(std::string s) {
  const std::size_t sign = (!s.empty() && s[0] == '-') ? 1 : 0;
  std::size_t z = sign;
  while (z + 1 < s.size() && s[z] == '0') ++z;
  return s.substr(0, sign) + s.substr(z);
}

CLI::Validator number_rule(const std::string& type) {
  return CLI::Validator(
      [type](std::string& v) -> std::string {
        if (type == "UINT") {
          if (!all_digits(v, 0)) return "'" + v + "' is not a whole number >= 0 (decimal digits only)";
          v = decimal(v);
        } else if (type == "INT") {
          if (!all_digits(v, v.empty() || v[0] != '-' ? 0 : 1)) return "'" + v + "' is not a whole number (decimal)";
          v = decimal(v);
        } else {
          char* end = nullptr;
          const double x = std::strtod(v.c_str(), &end);
          if (v.empty() || end != v.c_str() + v.size()) return "'" + v + "' is not a number";
          if (!std::isfinite(x)) return "'" + v + "' is not a finite number";
        }
        return {};
      },
      "", "number");
}

}  // namespace

void check_numeric_options(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string full = o->get_type_name();
    const std::string type = full.substr(0, full.find(':'));
    if (type == "UINT" || type == "INT" || type == "FLOAT") o->transform(number_rule(type));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) check_numeric_options(*sub);
}

}  // namespace tadds::cli
