#pragma once
// The shape of a case JSON as data: which keys exist where and what JSON type
// each holds. One table serves two jobs: rejecting unknown keys and wrong
// types in a case file, and deciding which paths a --set override may touch.
// Value ranges and cross-field rules are checked by the section readers.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fallrecon::scene_detail {

enum class SchemaKind {
    object,        // fixed keys, listed in `fields`
    array,         // elements all of `element[0]`
    number,
    integer,       // a number with an integral value
    boolean,
    string,
    vec3,          // [x, y, z]
    number_array,  // [a, b, ...] of any length (a joint's angles)
    posture,       // "standing" or {joint: number_array}
    raw_object,    // reserved section: any object, read by a later stage
    raw_array,     // reserved section: any array
};

struct SchemaField;

struct SchemaNode {
    SchemaKind kind = SchemaKind::number;
    std::vector<SchemaField> fields;
    std::vector<SchemaNode> element;
    // A string with a closed set of names (simulation.integrator), in the
    // order of their enum: a search's number k stands for the k-th name.
    std::vector<std::string> choices;
};

struct SchemaField {
    std::string key;
    SchemaNode node;
};

const SchemaNode& case_schema();

// The node under `parent` for one path segment (an object key, or an array or
// vector index written as digits); nullptr when the schema has no such child.
// Reserved (raw) sections have no schema below them: nullptr too.
const SchemaNode* schema_child(const SchemaNode& parent, const std::string& segment);

bool is_raw(const SchemaNode& node);

// A path segment that indexes an array: decimal digits only.
bool is_index_segment(const std::string& segment);

// "a, b, c": the keys of an object node, for messages.
std::string known_keys(const SchemaNode& node);

// Throws InputError(file, where + ..., "expected ..., got ...") for the first
// unknown key or wrong type found in `value`. `where` is a JSON Pointer, or a
// --set key when checking an override value.
void check_against_schema(const nlohmann::json& value, const SchemaNode& node, const std::string& file,
                          const std::string& where);

}  // namespace fallrecon::scene_detail
