// The harness's TOML reading helpers (toml_reader.hpp).
#include "toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace abs_hil {

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

std::string compose(const std::string& file, const std::string& key, const std::string& message) {
  std::string out = file + ": ";
  if (!key.empty()) out += key + ": ";
  return one_line(out + message);
}

}  // namespace

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Range::str() const {
  return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

ConfigError::ConfigError(std::string file, std::string key, const std::string& message)
    : std::runtime_error(compose(file, key, message)), file_(std::move(file)), key_(std::move(key)) {}

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

std::string dotted(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void Reader::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(file, key, message);
}

void Reader::check_keys(const toml::table& t, const std::string& prefix, const std::vector<std::string>& allowed,
                        const char* what) const {
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      fail(dotted(prefix, key), std::string("unknown ") + what + " (allowed: " + join(allowed) + ")");
    (void)node;
  }
}

const toml::table* Reader::table(const toml::table& t, const std::string& key, const std::string& prefix) const {
  const toml::node* n = t.get(key);
  if (!n) return nullptr;
  if (!n->is_table())
    fail(dotted(prefix, key), std::string("expected a table, got ") + type_name(n->type()));
  return n->as_table();
}

double Reader::number(const toml::table& t, const std::string& key, const std::string& prefix, Range range,
                      double def) const {
  const toml::node* n = t.get(key);
  if (!n) return def;
  double v;
  if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  else if (auto f = n->as_floating_point()) v = f->get();
  else fail(dotted(prefix, key), std::string("expected a number in ") + range.str() + ", got " + type_name(n->type()));
  if (!std::isfinite(v) || !range.contains(v))
    fail(dotted(prefix, key), "value " + num(v) + " out of range, allowed " + range.str());
  return v;
}

double Reader::finite_number(const toml::table& t, const std::string& key, const std::string& prefix) const {
  const toml::node* n = t.get(key);
  double v = 0.0;
  if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  else if (auto f = n->as_floating_point()) v = f->get();
  else fail(dotted(prefix, key), std::string("expected a finite number, got ") + type_name(n->type()));
  if (!std::isfinite(v)) fail(dotted(prefix, key), "expected a finite number, got " + num(v));
  return v;
}

long long Reader::integer(const toml::table& t, const std::string& key, const std::string& prefix, long long lo,
                          long long hi, long long def) const {
  const toml::node* n = t.get(key);
  if (!n) return def;
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  auto i = n->as_integer();
  if (!i) fail(dotted(prefix, key), "expected an integer in " + range + ", got " + type_name(n->type()));
  const long long v = i->get();
  if (v < lo || v > hi) fail(dotted(prefix, key), "value " + std::to_string(v) + " out of range, allowed " + range);
  return v;
}

std::string Reader::string(const toml::table& t, const std::string& key, const std::string& prefix,
                           const std::string& def) const {
  const toml::node* n = t.get(key);
  if (!n) return def;
  auto s = n->as_string();
  if (!s) fail(dotted(prefix, key), std::string("expected a string, got ") + type_name(n->type()));
  return s->get();
}

std::string Reader::choice(const toml::table& t, const std::string& key, const std::string& prefix,
                           const std::vector<std::string>& allowed, const std::string& def) const {
  const std::string v = string(t, key, prefix, def);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(dotted(prefix, key), "\"" + v + "\" is not one of: " + join(allowed));
  return v;
}

void read_slip_reference(const Reader& r, const toml::table& t, const std::string& prefix, bool& lambda_auto,
                         double& lambda_d, double& lambda_p) {
  const Range unit_open{0.0, 1.0, true, true};
  const toml::node* ld = t.get("lambda_d");
  if (ld && ld->is_string()) {
    if (ld->as_string()->get() != "auto")
      r.fail(dotted(prefix, "lambda_d"),
             "expected a number in (0, 1) or \"auto\", got \"" + ld->as_string()->get() + "\"");
    lambda_auto = true;
  } else if (ld) {
    lambda_auto = false;
  }
  if (lambda_auto) {
    if (t.get("lambda_p"))
      r.fail(dotted(prefix, "lambda_p"), "must not be given with lambda_d = \"auto\" (the BCU derives it)");
    return;
  }
  lambda_d = r.number(t, "lambda_d", prefix, unit_open, lambda_d);
  lambda_p = r.number(t, "lambda_p", prefix, unit_open, lambda_p);
  if (!(lambda_p > lambda_d))
    r.fail(dotted(prefix, "lambda_p"), "must be greater than " + dotted(prefix, "lambda_d") + " (" + num(lambda_d) +
                                           "), got " + num(lambda_p));
}

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return toml::parse(ss.str(), path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(path, "",
                      "invalid TOML at line " + std::to_string(b.line) + ", column " + std::to_string(b.column) +
                          ": " + std::string(e.description()));
  }
}

}  // namespace abs_hil
