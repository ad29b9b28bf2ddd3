#include "scene/overrides.hpp"

#include <cmath>

#include "fallrecon/error.hpp"
#include "scene/case_schema.hpp"
#include "scene/json_location.hpp"

namespace fallrecon {
namespace {

using scene_detail::SchemaKind;
using scene_detail::SchemaNode;

constexpr const char* kSetSource = "--set";

std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> segments;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = path.find('.', start);
        segments.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) return segments;
        start = dot + 1;
    }
}

std::string join(const std::vector<std::string>& segments, std::size_t count) {
    std::string text;
    for (std::size_t i = 0; i < count; ++i) text += (i ? "." : "") + segments[i];
    return text.empty() ? std::string("the case") : text;
}

// Walks the path through the schema and the JSON together, creating missing
// schema-known objects on the way; returns the JSON value to replace.
class PathWalker {
public:
    PathWalker(nlohmann::json& root, const std::string& key, const std::string& source)
        : node_(&root), schema_(&scene_detail::case_schema()), key_(key), source_(source), segments_(split_path(key)) {}

    // The value at the end of the path and its schema (nullptr below a reserved section).
    std::pair<nlohmann::json*, const SchemaNode*> walk() {
        for (std::size_t i = 0; i < segments_.size(); ++i) {
            const bool last = i + 1 == segments_.size();
            if (schema_ == nullptr) step_raw(i);
            else step_schema(i, last);
            pointer_ = scene_detail::pointer_child(pointer_, segments_[i]);
        }
        return {node_, schema_};
    }

    const std::string& pointer() const { return pointer_; }

    [[noreturn]] void fail(const std::string& expected) const { throw InputError(source_, key_, expected); }

private:
    void step_schema(std::size_t i, bool last) {
        const std::string& segment = segments_[i];
        const SchemaNode* child = scene_detail::schema_child(*schema_, segment);
        if (child == nullptr) {
            if (schema_->kind == SchemaKind::object)
                fail("unknown path: " + join(segments_, i) + " has no '" + segment + "' (known: " + scene_detail::known_keys(*schema_) + ")");
            if (scene_detail::is_raw(*schema_)) {  // the reserved section itself is the parent
                schema_ = nullptr;
                step_raw(i);
                return;
            }
            fail("unknown path: " + join(segments_, i) + " cannot be indexed by '" + segment + "'");
        }
        if (schema_->kind == SchemaKind::posture && !node_->is_object()) *node_ = nlohmann::json::object();  // "standing" = no angles
        if (schema_->kind == SchemaKind::object || schema_->kind == SchemaKind::posture) {
            if (!node_->is_object()) fail("unknown path: " + join(segments_, i) + " is not an object in the case");
            if (!node_->contains(segment)) {
                const bool creatable = last || child->kind == SchemaKind::object || child->kind == SchemaKind::posture;
                if (!creatable) fail("unknown path: the case has no " + join(segments_, i + 1));
                if (!last) (*node_)[segment] = nlohmann::json::object();
            }
            node_ = &(*node_)[segment];
        } else {
            node_ = &indexed(i);
        }
        schema_ = child;
    }

    nlohmann::json& indexed(std::size_t i) {
        const std::string& segment = segments_[i];
        if (!node_->is_array()) fail("unknown path: " + join(segments_, i) + " is not an array in the case");
        if (!scene_detail::is_index_segment(segment)) fail("unknown path: " + join(segments_, i) + " is indexed by numbers, got '" + segment + "'");
        const std::size_t index = std::stoul(segment);
        if (index >= node_->size())
            fail("unknown path: " + join(segments_, i) + " has " + std::to_string(node_->size()) + " entries (indices from 0)");
        return (*node_)[index];
    }

    // Below a reserved section the case itself is the only map: the path must exist.
    void step_raw(std::size_t i) {
        const std::string& segment = segments_[i];
        if (node_->is_object()) {
            if (!node_->contains(segment)) fail("unknown path: the case has no " + join(segments_, i + 1));
            node_ = &(*node_)[segment];
        } else {
            node_ = &indexed(i);
        }
        schema_ = nullptr;
    }

    nlohmann::json* node_;
    const SchemaNode* schema_;
    std::string key_;
    std::string source_;
    std::vector<std::string> segments_;
    std::string pointer_;
};

bool same_json_kind(const nlohmann::json& a, const nlohmann::json& b) {
    if (a.is_number() && b.is_number()) return true;
    return a.type() == b.type();
}

}  // namespace

CaseOverride parse_override(const std::string& assignment) {
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos) throw InputError(kSetSource, assignment, "expected key=value, e.g. initial.push.speed=2.5");
    CaseOverride result;
    result.key = assignment.substr(0, equals);
    for (const auto& segment : split_path(result.key))
        if (segment.empty()) throw InputError(kSetSource, assignment, "expected a dotted key such as simulation.step_s before '='");
    const std::string text = assignment.substr(equals + 1);
    // JSON when it is JSON (numbers, true/false, arrays, objects, "quoted"), else the text itself.
    result.value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (result.value.is_discarded()) result.value = text;
    return result;
}

std::string set_case_value(nlohmann::json& case_json, const std::string& dotted_path, const nlohmann::json& value,
                           const std::string& source) {
    if (!case_json.is_object()) throw InputError(source, dotted_path, "expected a case JSON object to override");
    for (const auto& segment : split_path(dotted_path))
        if (segment.empty()) throw InputError(source, dotted_path, "expected a dotted key such as simulation.step_s");
    PathWalker walker(case_json, dotted_path, source);
    auto [target, schema] = walker.walk();
    if (schema != nullptr) {
        scene_detail::check_against_schema(value, *schema, source, dotted_path);
    } else if (!same_json_kind(*target, value)) {
        walker.fail("expected a value of the same JSON type as the case's (" + std::string(target->type_name()) + "), got " +
                    scene_detail::describe_value(value));
    }
    *target = value;
    return walker.pointer();
}

nlohmann::json case_value_from_number(const std::string& dotted_path, double value) {
    const scene_detail::SchemaNode* node = &scene_detail::case_schema();
    for (const auto& segment : split_path(dotted_path)) {
        node = scene_detail::schema_child(*node, segment);
        if (node == nullptr) return value;
    }
    if (node->kind == scene_detail::SchemaKind::boolean) return value != 0.0;
    if (!node->choices.empty() && value >= 0.0 && value < static_cast<double>(node->choices.size()) && value == std::floor(value))
        return node->choices[static_cast<std::size_t>(value)];
    return value;
}

std::vector<AppliedOverride> apply_overrides(nlohmann::json& case_json, const std::vector<std::string>& assignments) {
    std::vector<AppliedOverride> applied;
    for (const auto& assignment : assignments) {
        const CaseOverride o = parse_override(assignment);
        applied.push_back({o.key, set_case_value(case_json, o.key, o.value, kSetSource)});
    }
    return applied;
}

}  // namespace fallrecon
