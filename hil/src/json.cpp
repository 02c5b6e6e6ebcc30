#include "abs_hil/json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace abs_hil {

namespace {
double parsed(const char* text) { return std::strtod(text, nullptr); }
}  // namespace

Json json_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  if (digits < 1) digits = 1;
  if (digits > 17) digits = 17;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  const double r = parsed(buf);
  // "%.*g" prints an integral value below 10^digits without '.' or exponent:
  // those were integers to every reader, and stay so.
  if (r == std::floor(r) && std::fabs(r) < std::pow(10.0, digits)) return static_cast<std::int64_t>(r);
  return r;
}

Json json_fixed(double v, int places) {
  if (!std::isfinite(v)) return nullptr;
  if (places < 0) places = 0;
  if (places > 17) places = 17;
  char buf[400];  // "%.17f" of 1e308: 309 digits, the point, 17 decimals
  std::snprintf(buf, sizeof buf, "%.*f", places, v);
  return parsed(buf);
}

std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace abs_hil
