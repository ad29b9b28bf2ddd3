#include "scene/case_schema.hpp"

#include <cmath>
#include <utility>

#include "fallrecon/case.hpp"
#include "fallrecon/error.hpp"
#include "scene/json_location.hpp"

namespace fallrecon::scene_detail {
namespace {

SchemaNode leaf(SchemaKind kind) { return SchemaNode{kind, {}, {}, {}}; }
SchemaNode number() { return leaf(SchemaKind::number); }
SchemaNode integer() { return leaf(SchemaKind::integer); }
SchemaNode boolean() { return leaf(SchemaKind::boolean); }
SchemaNode string() { return leaf(SchemaKind::string); }
SchemaNode one_of(std::vector<std::string> names) {
    SchemaNode node = leaf(SchemaKind::string);
    node.choices = std::move(names);
    return node;
}
SchemaNode vec3() { return leaf(SchemaKind::vec3); }
SchemaNode object(std::vector<SchemaField> fields) { return SchemaNode{SchemaKind::object, std::move(fields), {}, {}}; }
SchemaNode array_of(SchemaNode element) { return SchemaNode{SchemaKind::array, {}, {std::move(element)}, {}}; }

SchemaNode material() {
    return object({{"friction", number()},
                   {"restitution", number()},
                   {"stiffness_N_per_m", number()},
                   {"damping_N_s_per_m", number()},
                   {"law", string()},
                   {"cubic_stiffness_N_per_m3", number()},
                   {"cubic_damping_s_per_m", number()}});
}

SchemaNode build_case_schema() {
    // Box and plane keys share one surface object; the scene reader rejects
    // a key that does not belong to the surface's type.
    SchemaNode surface = object({{"name", string()},
                                 {"type", string()},
                                 {"center_m", vec3()},
                                 {"size_m", vec3()},
                                 {"rotation_deg", vec3()},
                                 {"point_m", vec3()},
                                 {"normal", vec3()},
                                 {"material", material()}});
    SchemaNode push = object({{"segment", string()},
                              {"direction", vec3()},
                              {"speed", number()},
                              {"impulse_Ns", number()},
                              {"time_s", number()},
                              {"duration_s", number()},
                              {"whole_body", boolean()}});
    return object({
        {"schema", string()},
        {"name", string()},
        {"description", string()},
        {"body", object({{"builder", string()},
                         {"height_m", number()},
                         {"mass_kg", number()},
                         {"sex", string()},
                         {"file", string()},
                         {"segment_overrides", leaf(SchemaKind::raw_object)}})},
        {"scene", object({{"gravity_m_s2", vec3()},
                          {"surfaces", array_of(surface)},
                          {"default_material", material()}})},
        {"initial", object({{"x", number()},
                            {"y", number()},
                            {"heading_deg", number()},
                            {"floor_z_m", number()},
                            {"lift_m", number()},
                            {"posture", leaf(SchemaKind::posture)},
                            {"joint_velocity_deg_s", leaf(SchemaKind::posture)},
                            {"angular_velocity_deg_s", vec3()},
                            {"linear_velocity_m_s", vec3()},
                            {"push", push}})},
        {"simulation", object({{"step_s", number()},
                               {"solver_iterations", integer()},
                               {"max_time_s", number()},
                               {"sample_rate_hz", number()},
                               {"self_collision", boolean()},
                               {"joint_damping", boolean()},
                               {"joint_limits", boolean()},
                               {"passive_laws", boolean()},
                               {"contacts", boolean()},
                               {"contact_resolution", number()},
                               {"single_point_contacts", boolean()},
                               {"stop_rows", boolean()},
                               {"rigid_stops", boolean()},
                               {"integrator", one_of({integrator_name(Integrator::semi_implicit_euler), integrator_name(Integrator::midpoint)})},
                               {"rest", object({{"kinetic_energy_J", number()}, {"hold_s", number()}, {"min_time_s", number()}})},
                               {"energy_growth_tolerance_J", number()}})},
        {"effects", leaf(SchemaKind::raw_array)},
        {"evidence", leaf(SchemaKind::raw_object)},
        {"unknowns", leaf(SchemaKind::raw_array)},
        {"objective", leaf(SchemaKind::raw_object)},
        {"search", leaf(SchemaKind::raw_object)},
        {"hypotheses", leaf(SchemaKind::raw_array)},
    });
}

[[noreturn]] void wrong_type(const std::string& file, const std::string& where, const std::string& expected,
                             const nlohmann::json& value) {
    throw InputError(file, where, "expected " + expected + ", got " + describe_value(value));
}

bool is_number_array(const nlohmann::json& value) {
    if (!value.is_array()) return false;
    for (const auto& item : value)
        if (!item.is_number()) return false;
    return true;
}

}  // namespace

const SchemaNode& case_schema() {
    static const SchemaNode schema = build_case_schema();
    return schema;
}

bool is_index_segment(const std::string& segment) {
    // Short enough that std::stoul cannot overflow.
    return !segment.empty() && segment.size() < 10 && segment.find_first_not_of("0123456789") == std::string::npos;
}

std::string known_keys(const SchemaNode& node) {
    std::string list;
    for (const auto& field : node.fields) list += (list.empty() ? "" : ", ") + field.key;
    return list;
}

bool is_raw(const SchemaNode& node) {
    return node.kind == SchemaKind::raw_object || node.kind == SchemaKind::raw_array;
}

const SchemaNode* schema_child(const SchemaNode& parent, const std::string& segment) {
    static const SchemaNode number_node = number();
    static const SchemaNode angles_node = leaf(SchemaKind::number_array);
    switch (parent.kind) {
        case SchemaKind::object:
            for (const auto& field : parent.fields)
                if (field.key == segment) return &field.node;
            return nullptr;
        case SchemaKind::array: return is_index_segment(segment) ? &parent.element.front() : nullptr;
        case SchemaKind::vec3: return (segment == "0" || segment == "1" || segment == "2") ? &number_node : nullptr;
        case SchemaKind::number_array: return is_index_segment(segment) ? &number_node : nullptr;
        case SchemaKind::posture: return segment.empty() ? nullptr : &angles_node;
        default: return nullptr;
    }
}

void check_against_schema(const nlohmann::json& value, const SchemaNode& node, const std::string& file,
                          const std::string& where) {
    // `where` may be a JSON Pointer ("/a/0") or a dotted --set key ("a.0").
    const bool dotted = !where.empty() && where.front() != '/';
    auto below = [&](const std::string& key) { return dotted ? where + "." + key : pointer_child(where, key); };

    switch (node.kind) {
        case SchemaKind::object:
            if (!value.is_object()) wrong_type(file, where, "an object", value);
            for (const auto& [key, item] : value.items()) {
                const SchemaNode* child = schema_child(node, key);
                if (child == nullptr)
                    throw InputError(file, below(key), "unknown key; expected one of: " + known_keys(node));
                check_against_schema(item, *child, file, below(key));
            }
            return;
        case SchemaKind::array:
            if (!value.is_array()) wrong_type(file, where, "an array", value);
            for (std::size_t i = 0; i < value.size(); ++i)
                check_against_schema(value[i], node.element.front(), file, below(std::to_string(i)));
            return;
        case SchemaKind::number:
            if (!value.is_number()) wrong_type(file, where, "a number", value);
            return;
        case SchemaKind::integer:
            if (!value.is_number() || std::floor(value.get<double>()) != value.get<double>())
                wrong_type(file, where, "an integer", value);
            return;
        case SchemaKind::boolean:
            if (!value.is_boolean()) wrong_type(file, where, "true or false", value);
            return;
        case SchemaKind::string:
            if (!value.is_string()) wrong_type(file, where, "a string", value);
            return;
        case SchemaKind::vec3:
            if (!is_number_array(value) || value.size() != 3) wrong_type(file, where, "an array of 3 numbers", value);
            return;
        case SchemaKind::number_array:
            if (!is_number_array(value)) wrong_type(file, where, "an array of numbers", value);
            return;
        case SchemaKind::posture:
            if (value.is_string() && value.get<std::string>() == "standing") return;
            if (!value.is_object())
                wrong_type(file, where, "\"standing\" or an object {joint name: [angle_deg per DOF]}", value);
            for (const auto& [joint, angles] : value.items())
                if (!is_number_array(angles))
                    wrong_type(file, below(joint), "an array of angles in degrees, one per DOF", angles);
            return;
        case SchemaKind::raw_object:
            if (!value.is_object()) wrong_type(file, where, "an object", value);
            return;
        case SchemaKind::raw_array:
            if (!value.is_array()) wrong_type(file, where, "an array", value);
            return;
    }
}

}  // namespace fallrecon::scene_detail
