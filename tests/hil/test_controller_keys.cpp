// The one table of [controller] keys (hil/src/controller_keys.cpp) against what
// it must agree with: the firmware's parameter set (abs_bcu_params_t, checked
// by abs_bcu_init), the scenario loader, and docs/scenarios.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "abs_hil/bcu_params.hpp"
#include "abs_hil/controller_keys.hpp"
#include "abs_hil/scenario.hpp"

namespace {

using abs_hil::ControllerKey;
using abs_hil::ParamField;

constexpr double kDt = 0.001;

std::vector<abs_algorithm_t> algorithms() {
  std::vector<abs_algorithm_t> v;
  for (int k = 0; k < static_cast<int>(ABS_ALG_COUNT); ++k) v.push_back(static_cast<abs_algorithm_t>(k));
  return v;
}

// The firmware's parameter set of the reference scenario for an algorithm.
abs_bcu_params_t reference_params(abs_algorithm_t alg) {
  return abs_hil::bcu_params_from_scenario(abs_hil::reference_scenario(), abs_algorithm_name(alg));
}

// A value in the key's range that differs from what the default holds.
double probe_value(const ControllerKey& k, const abs_bcu_params_t& p, bool qlf) {
  const ParamField& f = k.fields_for(qlf).front();
  const auto* base = reinterpret_cast<const unsigned char*>(&p);
  if (f.type == ParamField::Type::flag) {
    bool b;
    std::memcpy(&b, base + f.offset, sizeof b);
    return b ? 0.0 : 1.0;
  }
  const double lo = k.lo_for(kDt);
  for (double frac : {0.37, 0.61, 0.013}) {
    const double v = lo + frac * (k.hi - lo);
    if (f.type == ParamField::Type::f32) {
      float x;
      std::memcpy(&x, base + f.offset, sizeof x);
      if (float(v) != x) return v;
    } else {
      uint16_t n;
      std::memcpy(&n, base + f.offset, sizeof n);
      if (std::lround(v / kDt) != n) return v;
    }
  }
  return k.hi;
}

TEST(ControllerKeys, NamesAreUniqueAndTheLoaderListsExactlyThem) {
  std::set<std::string> seen;
  std::vector<std::string> names;
  for (const ControllerKey& k : abs_hil::controller_keys()) {
    EXPECT_TRUE(seen.insert(k.key).second) << "key listed twice: " << k.key;
    names.emplace_back(k.key);
    EXPECT_FALSE(k.fields.empty()) << k.key << " writes no firmware field";
    EXPECT_LT(k.lo_for(kDt), k.hi) << k.key;
  }
  EXPECT_EQ(abs_hil::controller_number_keys(), names);
}

TEST(ControllerKeys, AlgorithmNamesAreTheFirmwares) {
  const std::vector<std::string>& names = abs_hil::controller_algorithms();
  ASSERT_EQ(names.size(), static_cast<std::size_t>(ABS_ALG_COUNT));
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(names[k], abs_algorithm_name(static_cast<abs_algorithm_t>(k)));
    abs_algorithm_t a;
    ASSERT_TRUE(abs_algorithm_from_name(names[k].c_str(), &a)) << names[k];
    EXPECT_EQ(static_cast<std::size_t>(a), k);
  }
}

// Each field lies inside abs_bcu_params_t, and no two keys write the same bytes
// under one algorithm.
TEST(ControllerKeys, FieldsAreInsideTheParameterSetAndDisjoint) {
  for (bool qlf : {false, true}) {
    std::vector<int> owner(sizeof(abs_bcu_params_t), -1);
    const auto& keys = abs_hil::controller_keys();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      for (const ParamField& f : keys[i].fields_for(qlf)) {
        ASSERT_LE(f.offset + f.size, sizeof(abs_bcu_params_t)) << keys[i].key << " " << f.name;
        for (std::size_t b = f.offset; b < f.offset + f.size; ++b) {
          EXPECT_EQ(owner[b], -1) << keys[i].key << " (" << f.name << ") overlaps "
                                  << (owner[b] >= 0 ? keys[static_cast<std::size_t>(owner[b])].key : "");
          owner[b] = static_cast<int>(i);
        }
      }
    }
  }
}

// Applying a key changes its fields and nothing else of the parameter set.
TEST(ControllerKeys, AKeyWritesItsFieldsAndNothingElse) {
  for (abs_algorithm_t alg : algorithms()) {
    const bool qlf = alg == ABS_ALG_QLF;
    const abs_bcu_params_t base = reference_params(alg);
    for (const ControllerKey& k : abs_hil::controller_keys()) {
      abs_bcu_params_t p = base;
      abs_hil::apply_controller_key(k, p, probe_value(k, base, qlf), qlf, kDt);
      std::vector<bool> mine(sizeof p, false);
      for (const ParamField& f : k.fields_for(qlf)) {
        bool changed = false;
        for (std::size_t b = f.offset; b < f.offset + f.size; ++b) {
          mine[b] = true;
          changed = changed || reinterpret_cast<const unsigned char*>(&p)[b] !=
                                   reinterpret_cast<const unsigned char*>(&base)[b];
        }
        EXPECT_TRUE(changed) << abs_algorithm_name(alg) << ": " << k.key << " did not change " << f.name;
      }
      for (std::size_t b = 0; b < sizeof p; ++b)
        if (!mine[b])
          ASSERT_EQ(reinterpret_cast<const unsigned char*>(&p)[b], reinterpret_cast<const unsigned char*>(&base)[b])
              << abs_algorithm_name(alg) << ": " << k.key << " changed byte " << b << " outside its fields";
    }
  }
}

// The firmware accepts every key at both ends of the range the table allows,
// for every algorithm: the harness offers nothing the BCU refuses.
TEST(ControllerKeys, TheFirmwareAcceptsEveryKeyAtBothEndsOfItsRange) {
  for (abs_algorithm_t alg : algorithms()) {
    const bool qlf = alg == ABS_ALG_QLF;
    const abs_bcu_params_t base = reference_params(alg);
    for (const ControllerKey& k : abs_hil::controller_keys()) {
      for (double v : {k.lo_for(kDt), k.hi}) {
        abs_bcu_params_t p = base;
        abs_hil::apply_controller_key(k, p, v, qlf, kDt);
        abs_bcu_t bcu;
        EXPECT_TRUE(abs_bcu_init(&bcu, &p)) << abs_algorithm_name(alg) << ": the firmware refuses " << k.key
                                            << " = " << v << " (table range [" << k.lo_for(kDt) << ", " << k.hi
                                            << "])";
      }
    }
  }
}

// A scenario file with every key reaches the firmware fields the table names.
TEST(ControllerKeys, TheLoaderCarriesEveryKeyToItsFields) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "abs_controller_keys_test";
  std::filesystem::create_directories(dir);
  for (abs_algorithm_t alg : {ABS_ALG_NSMCR, ABS_ALG_QLF}) {
    const bool qlf = alg == ABS_ALG_QLF;
    const abs_bcu_params_t base = reference_params(alg);
    std::ostringstream toml;
    toml.precision(17);
    toml << "[controller]\nalgorithm = \"" << abs_algorithm_name(alg) << "\"\n";
    std::vector<double> values;
    for (const ControllerKey& k : abs_hil::controller_keys()) {
      values.push_back(probe_value(k, base, qlf));
      toml << k.key << " = " << std::fixed << values.back() << "\n";
      toml.unsetf(std::ios::floatfield);
    }
    const std::filesystem::path file = dir / (std::string(abs_algorithm_name(alg)) + ".toml");
    std::ofstream(file) << toml.str();
    const abs_hil::Scenario sc = abs_hil::load_scenario(file.string());
    const abs_bcu_params_t p = abs_hil::bcu_params_from_scenario(sc, abs_algorithm_name(alg));
    const auto& keys = abs_hil::controller_keys();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      abs_bcu_params_t expect = base;
      abs_hil::apply_controller_key(keys[i], expect, values[i], qlf, kDt);
      for (const ParamField& f : keys[i].fields_for(qlf))
        EXPECT_EQ(0, std::memcmp(reinterpret_cast<const unsigned char*>(&p) + f.offset,
                                 reinterpret_cast<const unsigned char*>(&expect) + f.offset, f.size))
            << abs_algorithm_name(alg) << ": " << keys[i].key << " -> " << f.name;
    }
  }
  std::filesystem::remove_all(dir);
}

// docs/scenarios.md's table of tuning keys lists exactly the table's keys.
TEST(ControllerKeys, TheDocsListExactlyTheKeys) {
  std::ifstream in(std::string(ABS_SOURCE_DIR) + "/docs/scenarios.md");
  ASSERT_TRUE(in) << "cannot read docs/scenarios.md";
  std::string line;
  bool in_table = false;
  std::vector<std::string> documented;
  while (std::getline(in, line)) {
    if (line.rfind("| keys | used by |", 0) == 0) { in_table = true; continue; }
    if (!in_table) continue;
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    const std::regex cell("^\\| `([a-z0-9_ ]+)` \\|");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(line, m, cell)) << "unexpected row: " << line;
    std::istringstream words(m[1].str());
    for (std::string w; words >> w;) documented.push_back(w);
  }
  std::vector<std::string> names;
  for (const ControllerKey& k : abs_hil::controller_keys()) names.emplace_back(k.key);
  EXPECT_EQ(documented, names);
}

}  // namespace
