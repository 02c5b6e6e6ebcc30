#pragma once
// The one JSON writer of the harness's files (the run record, the properties,
// timing.json, floor.json): nlohmann-json, keys kept in the order they are set.
//
// Numbers keep what the records have carried since the first record: a value
// rounded to 10 significant digits (the old "%.10g"), an integral value below
// 10^10 written as an integer ("3", not "3.0"), so a reader sees the same
// number, and of the same Python type, as before. Fixed-decimal fields (the
// timing figures, formerly "%.2f" and the like) are rounded to their decimals
// and stay floats. JSON has no NaN or infinity: a non-finite number is null.
#include <string>

#include <nlohmann/json.hpp>

namespace abs_hil {

using Json = nlohmann::ordered_json;

// v rounded to `digits` significant digits (1..17); integral and below
// 10^digits in magnitude: an integer; non-finite: null.
Json json_number(double v, int digits = 10);

// v rounded to `places` decimals (0..17), always a float; non-finite: null.
Json json_fixed(double v, int places);

// The text of a file: two-space indent, "key": value, a final newline. Bytes
// that are not UTF-8 (none are expected: names come from TOML, which is UTF-8)
// are written as U+FFFD rather than making the writer throw.
std::string json_text(const Json& j);

}  // namespace abs_hil
