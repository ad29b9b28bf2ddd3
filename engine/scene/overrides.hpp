#pragma once
// Command-line overrides of a case: `--set initial.push.speed=2.5`.
//
// An override is applied to the case JSON before it is parsed, so the parsed
// case and the recorded effective case always agree. The key is a dotted path
// (object keys, and array indices as numbers: scene.surfaces.0.material.friction).
// It may name a value the case already has, or one the schema knows but the
// case leaves out (initial.push.speed on a case without a push creates the
// push); missing array entries are never created. Below the reserved sections
// (unknowns, evidence, ...) only existing values can be replaced, by a value
// of the same JSON type. The value is JSON when it parses as JSON (2.5, true,
// [1,0,0], {"speed":2}) and a plain string otherwise (standing, fast); it must
// have the type the schema expects there.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fallrecon {

struct CaseOverride {
    std::string key;        // dotted path as given
    nlohmann::json value;
};

// "key=value" -> the override. Throws InputError("--set", text, ...) when
// there is no '=' or the key is empty or has an empty segment.
CaseOverride parse_override(const std::string& assignment);

// Sets the value at the dotted path in `case_json` and returns the JSON
// Pointer it set ("/initial/push/speed"). Throws InputError(source, key, ...)
// for an unknown path or a value of the wrong type. The search uses this with
// its own `source` to vary a case's unknowns.
std::string set_case_value(nlohmann::json& case_json, const std::string& dotted_path, const nlohmann::json& value,
                           const std::string& source = "--set");

// A search's factor values are numbers; at a path where the case schema
// holds a boolean (simulation.single_point_contacts) a number stands for
// false (0) or true (any other value), and where it holds one of a closed
// set of names (simulation.integrator) the number k stands for the k-th
// name (the enum's order). Returns the JSON to set there.
nlohmann::json case_value_from_number(const std::string& dotted_path, double value);

struct AppliedOverride {
    std::string key;
    std::string pointer;
};

// Parses and applies each "key=value" in order (a later one wins).
std::vector<AppliedOverride> apply_overrides(nlohmann::json& case_json, const std::vector<std::string>& assignments);

}  // namespace fallrecon
