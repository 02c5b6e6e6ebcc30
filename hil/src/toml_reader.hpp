// Reading the harness's TOML files (the scenario loader, the BCU parameter
// file): typed, ranged lookups whose every refusal is an abs_hil::ConfigError
// naming the file and the dotted key. Private to hil/src.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "abs_hil/config_error.hpp"

namespace abs_hil {

std::string num(double v);  // 10 significant digits, for messages
std::string join(const std::vector<std::string>& v);
std::string dotted(const std::string& prefix, const std::string& key);
const char* type_name(toml::node_type t);

// An interval with open or closed ends.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string str() const;
};

constexpr Range open_closed(double lo, double hi) { return Range{lo, hi, true, false}; }
constexpr Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // Every key of t is one of allowed; what names the kind of key in the message.
  void check_keys(const toml::table& t, const std::string& prefix, const std::vector<std::string>& allowed,
                  const char* what) const;
  // Optional sub-table; wrong type refused.
  const toml::table* table(const toml::table& t, const std::string& key, const std::string& prefix) const;
  // Each returns def when the key is absent and refuses a wrong type or a value out of range.
  double number(const toml::table& t, const std::string& key, const std::string& prefix, Range range,
                double def) const;
  double finite_number(const toml::table& t, const std::string& key, const std::string& prefix) const;  // present
  long long integer(const toml::table& t, const std::string& key, const std::string& prefix, long long lo,
                    long long hi, long long def) const;
  std::string string(const toml::table& t, const std::string& key, const std::string& prefix,
                     const std::string& def) const;
  std::string choice(const toml::table& t, const std::string& key, const std::string& prefix,
                     const std::vector<std::string>& allowed, const std::string& def) const;
};

// lambda_d and lambda_p of table t (a BCU parameter file's top level, a
// scenario's [controller]) over the values given: a number each, lambda_p
// above lambda_d, or lambda_d = "auto" (then no lambda_p).
void read_slip_reference(const Reader& r, const toml::table& t, const std::string& prefix, bool& lambda_auto,
                         double& lambda_d, double& lambda_p);

// The file parsed; a missing file or invalid TOML is a ConfigError naming the line and column.
toml::table parse_toml_file(const std::string& path);

}  // namespace abs_hil
