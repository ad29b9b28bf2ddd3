// Reading the case's "effects" array: one object per effect, its keys
// depending on its "type" (docs/effects.md). The case schema keeps the
// section raw, so every key and JSON type is checked here.
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "fallrecon/effects.hpp"
#include "fallrecon/error.hpp"
#include "scene/case_sections.hpp"
#include "scene/json_location.hpp"

namespace fallrecon {
namespace {

using scene_detail::Located;
using scene_detail::radians;

// One effect object: typed getters that fail with the key's JSON Pointer, and
// a record of the keys read so that the rest can be rejected as unknown.
class EffectObject {
public:
    EffectObject(const nlohmann::json& value, const std::string& file, const std::string& pointer)
        : at_{value, file, pointer} {}

    bool has(const std::string& key) {
        known_.insert(key);
        return at_.has(key);
    }
    Located child(const std::string& key) const { return at_.child(key); }
    [[noreturn]] void fail(const std::string& expected) const { at_.fail(expected); }

    double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
        if (!has(key)) {
            if (fallback) return *fallback;
            at_.fail("a \"" + key + "\" (a number)");
        }
        const nlohmann::json& v = at_.value.at(key);
        if (!v.is_number() || !std::isfinite(v.get<double>())) child(key).fail("a finite number");
        return v.get<double>();
    }
    std::optional<double> optional_number(const std::string& key) {
        if (!has(key)) return std::nullopt;
        return number(key);
    }
    std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
        if (!has(key)) {
            if (fallback) return *fallback;
            at_.fail("a \"" + key + "\" (a string)");
        }
        const nlohmann::json& v = at_.value.at(key);
        if (!v.is_string() || v.get<std::string>().empty()) child(key).fail("a non-empty string");
        return v.get<std::string>();
    }
    bool boolean(const std::string& key, bool fallback) {
        if (!has(key)) return fallback;
        const nlohmann::json& v = at_.value.at(key);
        if (!v.is_boolean()) child(key).fail("true or false");
        return v.get<bool>();
    }
    Vec3 vec3(const std::string& key, const Vec3& fallback) {
        if (!has(key)) return fallback;
        const nlohmann::json& v = at_.value.at(key);
        if (!v.is_array() || v.size() != 3) child(key).fail("an array of 3 numbers, got " + scene_detail::describe_value(v));
        Vec3 out;
        for (int i = 0; i < 3; ++i) {
            if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
                child(key).element(i).fail("a finite number");
            out[i] = v[i].get<double>();
        }
        return out;
    }
    std::vector<double> numbers(const std::string& key) {
        const nlohmann::json& v = at_.value.at(key);
        known_.insert(key);
        if (!v.is_array() || v.empty()) child(key).fail("a non-empty array of numbers, got " + scene_detail::describe_value(v));
        std::vector<double> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) child(key).element(i).fail("a finite number");
            out.push_back(v[i].get<double>());
        }
        return out;
    }
    // A DOF by name (string) or 0-based index (integer), "" when absent.
    std::string dof(const std::string& key) {
        if (!has(key)) return "";
        const nlohmann::json& v = at_.value.at(key);
        if (v.is_string() && !v.get<std::string>().empty()) return v.get<std::string>();
        if (v.is_number_integer() && v.get<long long>() >= 0) return std::to_string(v.get<long long>());
        if (v.is_number() && v.get<double>() >= 0.0 && std::floor(v.get<double>()) == v.get<double>() &&
            v.get<double>() < 1e6)
            return std::to_string(static_cast<long long>(v.get<double>()));
        child(key).fail("a DOF name (e.g. \"flexion_extension\") or its index from 0");
    }
    std::vector<std::string> dofs(const std::string& key) {
        const nlohmann::json& v = at_.value.at(key);
        known_.insert(key);
        if (!v.is_array() || v.empty()) child(key).fail("a non-empty array of DOF names or indices");
        std::vector<std::string> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const nlohmann::json wrapped = nlohmann::json::object({{"dof", v[i]}});  // outlives `item`, which refers to it
            EffectObject item(wrapped, at_.file, scene_detail::pointer_child(child(key).pointer, i));
            try {
                out.push_back(item.dof("dof"));
            } catch (const InputError& e) {
                throw InputError(at_.file, scene_detail::pointer_child(child(key).pointer, i), e.expected());
            }
        }
        return out;
    }
    // "segment": "x" or "segments": ["x", ...] (one of them).
    std::vector<std::string> segment_list() {
        const bool one = has("segment"), many = has("segments");
        if (one && many) at_.fail("either \"segment\" or \"segments\", not both");
        if (one) return {string("segment")};
        if (!many) at_.fail("a \"segment\" (a segment name) or \"segments\" (an array of names)");
        const nlohmann::json& v = at_.value.at("segments");
        if (!v.is_array() || v.empty()) child("segments").fail("a non-empty array of segment names");
        std::vector<std::string> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_string() || v[i].get<std::string>().empty()) child("segments").element(i).fail("a segment name");
            out.push_back(v[i].get<std::string>());
        }
        return out;
    }
    template <typename T>
    T choice(const std::string& key, const std::map<std::string, T>& options, T fallback) {
        if (!has(key)) return fallback;
        const nlohmann::json& v = at_.value.at(key);
        std::string list;
        for (const auto& [name, value] : options) list += (list.empty() ? "\"" : ", \"") + name + "\"";
        if (v.is_string())
            if (auto it = options.find(v.get<std::string>()); it != options.end()) return it->second;
        child(key).fail("one of " + list);
    }

    void reject_unknown_keys() const {
        std::string list;
        for (const auto& key : known_) list += (list.empty() ? "" : ", ") + key;
        for (const auto& [key, item] : at_.value.items())
            if (!known_.count(key)) at_.child(key).fail("no such key for a \"" + type_ + "\" effect (known: " + list + ")");
    }
    void set_type(const std::string& type) { type_ = type; }

private:
    Located at_;
    std::set<std::string> known_ = {"type", "name", "note"};
    std::string type_;
};

void non_negative(EffectObject& e, const std::string& key, double value, const std::string& what) {
    if (value < 0.0) e.child(key).fail(what + " >= 0");
}

DofRef dof_ref(EffectObject& e, bool dof_optional_for_multi) {
    (void)dof_optional_for_multi;  // checked against the joint when applied
    return DofRef{e.string("joint"), e.dof("dof")};
}

EffectParameters read_push(EffectObject& e) {
    PushEffect out;
    Push& p = out.push;
    p.enabled = true;
    p.whole_body = false;
    p.segment = e.string("segment");
    const Vec3 direction = e.vec3("direction", Vec3::UnitX());
    if (!(direction.norm() > 1e-12)) e.child("direction").fail("a non-zero direction");
    p.direction = direction.normalized();
    const bool speed = e.has("speed_m_s"), impulse = e.has("impulse_Ns");
    if (speed == impulse) e.fail("exactly one of \"impulse_Ns\" (N*s) and \"speed_m_s\" (a velocity change, m/s)");
    if (speed) {
        p.kind = PushKind::velocity_change;
        p.speed_m_s = e.number("speed_m_s");
    } else {
        p.kind = PushKind::impulse;
        p.impulse_N_s = e.number("impulse_Ns");
    }
    p.time_s = e.number("time_s", 0.0);
    non_negative(e, "time_s", p.time_s, "a push time");
    p.duration_s = e.number("duration_s", 0.0);
    non_negative(e, "duration_s", p.duration_s, "a push duration");
    if (speed && p.duration_s > 0.0) e.child("duration_s").fail("0 for a velocity change (a spread push takes \"impulse_Ns\")");
    p.whole_body = e.boolean("whole_body", false);
    if (p.whole_body && !speed) e.child("whole_body").fail("false for an impulse (whole_body is for a velocity change)");
    return out;
}

EffectParameters read_kelvin_voigt(EffectObject& e) {
    JointKelvinVoigtEffect out;
    out.dof = dof_ref(e, false);
    const double k = e.number("stiffness_Nm_per_deg", 0.0);
    const double c = e.number("damping_Nm_s_per_deg", 0.0);
    non_negative(e, "stiffness_Nm_per_deg", k, "a stiffness");
    non_negative(e, "damping_Nm_s_per_deg", c, "a damping");
    if (!e.has("stiffness_Nm_per_deg") && !e.has("damping_Nm_s_per_deg"))
        e.fail("\"stiffness_Nm_per_deg\" and/or \"damping_Nm_s_per_deg\"");
    // Per degree at the interface (as seed 003 Table 3 prints joint stiffness), per radian inside.
    out.stiffness_Nm_per_rad = k * 180.0 / scene_detail::kPi;
    out.damping_Nm_s_per_rad = c * 180.0 / scene_detail::kPi;
    out.reference_rad = radians(e.number("reference_deg", 0.0));
    return out;
}

EffectParameters read_law_scale(EffectObject& e) {
    JointLawScaleEffect out;
    out.dof = dof_ref(e, true);
    out.scale = e.number("scale");
    non_negative(e, "scale", out.scale, "a scale");
    return out;
}

EffectParameters read_range(EffectObject& e) {
    JointRangeEffect out;
    out.dof = dof_ref(e, false);
    out.lower_rad = radians(e.number("lower_deg"));
    out.upper_rad = radians(e.number("upper_deg"));
    if (!(out.lower_rad < out.upper_rad)) e.child("upper_deg").fail("an upper limit above lower_deg");
    return out;
}

EffectParameters read_compliance(EffectObject& e) {
    ContactComplianceEffect out;
    if (e.has("surface")) {
        if (e.has("segment") || e.has("segments")) e.fail("either \"surface\" or \"segment\"/\"segments\", not both");
        out.surface = e.string("surface");
    } else {
        out.segments = e.segment_list();
        out.listed = e.has("segments");
    }
    out.stiffness_N_per_m = e.optional_number("stiffness_N_per_m");
    out.damping_N_s_per_m = e.optional_number("damping_N_s_per_m");
    out.cubic_stiffness_N_per_m3 = e.optional_number("cubic_stiffness_N_per_m3");
    out.cubic_damping_s_per_m = e.optional_number("cubic_damping_s_per_m");
    const bool cubic = out.cubic_stiffness_N_per_m3 || out.cubic_damping_s_per_m;
    if (cubic && out.surface.empty())
        e.child(out.cubic_stiffness_N_per_m3 ? "cubic_stiffness_N_per_m3" : "cubic_damping_s_per_m")
            .fail("a surface for the cubic law's values (soft tissue is a linear spring-damper)");
    if (!out.stiffness_N_per_m && !out.damping_N_s_per_m && !cubic)
        e.fail("\"stiffness_N_per_m\" and/or \"damping_N_s_per_m\" (or, for a surface with the cubic law, "
               "\"cubic_stiffness_N_per_m3\" and/or \"cubic_damping_s_per_m\")");
    if (out.cubic_stiffness_N_per_m3 && !(*out.cubic_stiffness_N_per_m3 > 0.0))
        e.child("cubic_stiffness_N_per_m3").fail("a cubic contact stiffness > 0 N/m^3");
    if (out.cubic_damping_s_per_m && !(*out.cubic_damping_s_per_m >= 0.0))
        e.child("cubic_damping_s_per_m").fail("a cubic contact damping >= 0 s/m");
    if (out.stiffness_N_per_m && !(*out.stiffness_N_per_m > 0.0)) e.child("stiffness_N_per_m").fail("a contact stiffness > 0 N/m");
    if (out.damping_N_s_per_m && !(*out.damping_N_s_per_m > 0.0)) e.child("damping_N_s_per_m").fail("a contact damping > 0 N*s/m");
    return out;
}

EffectParameters read_friction(EffectObject& e) {
    SurfaceFrictionEffect out;
    out.surface = e.string("surface");
    out.friction = e.number("friction");
    non_negative(e, "friction", out.friction, "a friction coefficient");
    return out;
}

EffectParameters read_inertia(EffectObject& e) {
    SegmentInertiaEffect out;
    out.segment = e.string("segment");
    if (!e.has("mass_scale") && !e.has("com_offset_m")) e.fail("\"mass_scale\" and/or \"com_offset_m\"");
    out.mass_scale = e.number("mass_scale", 1.0);
    if (!(out.mass_scale > 0.0)) e.child("mass_scale").fail("a mass scale > 0");
    out.com_offset_m = e.vec3("com_offset_m", Vec3::Zero());
    return out;
}

EffectParameters read_contact_off(EffectObject& e) {
    SegmentContactOffEffect out{e.segment_list()};
    out.listed = e.has("segments");
    return out;
}

const std::map<std::string, MotionProfile>& motion_profiles() {
    static const std::map<std::string, MotionProfile> profiles = {{"smoothstep", MotionProfile::smoothstep},
                                                                  {"linear", MotionProfile::linear},
                                                                  {"sine_squared", MotionProfile::sine_squared}};
    return profiles;
}

EffectParameters read_motion(EffectObject& e) {
    PrescribedJointMotionEffect out;
    out.joint = e.string("joint");
    if (e.has("dofs")) out.dofs = e.dofs("dofs");
    if (!e.has("to_deg")) e.fail("a \"to_deg\" (the target angles, one per driven DOF)");
    for (double a : e.numbers("to_deg")) out.to_rad.push_back(radians(a));
    if (e.has("from_deg")) {
        for (double a : e.numbers("from_deg")) out.from_rad.push_back(radians(a));
        if (out.from_rad.size() != out.to_rad.size()) e.child("from_deg").fail("as many angles as to_deg");
    }
    if (!out.dofs.empty() && out.dofs.size() != out.to_rad.size())
        e.child("to_deg").fail("one angle per DOF listed in \"dofs\"");
    JointMotion& m = out.law;
    m.start_s = e.number("start_s", 0.0);
    non_negative(e, "start_s", m.start_s, "a start time");
    m.end_s = e.number("end_s");
    if (m.end_s < m.start_s) e.child("end_s").fail("an end time >= start_s");
    m.hold_s = e.number("hold_s", 0.0);
    non_negative(e, "hold_s", m.hold_s, "a hold time");
    m.profile = e.choice("profile", motion_profiles(), MotionProfile::smoothstep);
    if (m.profile == MotionProfile::sine_squared) {  // the keys exist only for this profile
        m.sine_rate_per_s_n = e.number("sine_rate_per_s_n");
        if (!(m.sine_rate_per_s_n > 0.0)) e.child("sine_rate_per_s_n").fail("a rate > 0 (1/s^exponent)");
        m.sine_exponent = e.number("sine_exponent", m.sine_exponent);
        if (!(m.sine_exponent > 0.0)) e.child("sine_exponent").fail("an exponent > 0");
    }
    constexpr double kPerDeg = 180.0 / scene_detail::kPi;
    m.tracking_stiffness_Nm_per_rad =
        kPerDeg * e.number("tracking_stiffness_Nm_per_deg", m.tracking_stiffness_Nm_per_rad / kPerDeg);
    if (!(m.tracking_stiffness_Nm_per_rad > 0.0)) e.child("tracking_stiffness_Nm_per_deg").fail("a tracking stiffness > 0");
    m.tracking_damping_Nm_s_per_rad =
        kPerDeg * e.number("tracking_damping_Nm_s_per_deg", m.tracking_damping_Nm_s_per_rad / kPerDeg);
    non_negative(e, "tracking_damping_Nm_s_per_deg", m.tracking_damping_Nm_s_per_rad, "a tracking damping");
    return out;
}

EffectParameters read_torque_pulse(EffectObject& e) {
    JointTorquePulseEffect out;
    out.dof = dof_ref(e, false);
    JointTorquePulse& p = out.pulse;
    p.torque_Nm = e.number("torque_Nm");
    p.start_s = e.number("start_s", 0.0);
    non_negative(e, "start_s", p.start_s, "a start time");
    p.duration_s = e.number("duration_s");
    if (!(p.duration_s > 0.0)) e.child("duration_s").fail("a duration > 0 s");
    static const std::map<std::string, PulseShape> shapes = {{"constant", PulseShape::constant},
                                                             {"half_sine", PulseShape::half_sine}};
    p.shape = e.choice("shape", shapes, PulseShape::constant);
    return out;
}

EffectParameters read_angular_velocity(EffectObject& e) {
    if (!e.has("angular_velocity_deg_s")) e.fail("an \"angular_velocity_deg_s\" [x, y, z] (deg/s, world frame)");
    return InitialAngularVelocityEffect{scene_detail::radians(e.vec3("angular_velocity_deg_s", Vec3::Zero()))};
}

using Reader = std::function<EffectParameters(EffectObject&)>;

const std::vector<std::pair<std::string, Reader>>& readers() {
    static const std::vector<std::pair<std::string, Reader>> table = {
        {"push", read_push},
        {"joint_kelvin_voigt", read_kelvin_voigt},
        {"joint_law_scale", read_law_scale},
        {"joint_range", read_range},
        {"contact_compliance", read_compliance},
        {"surface_friction", read_friction},
        {"segment_inertia", read_inertia},
        {"segment_contact_off", read_contact_off},
        {"prescribed_joint_motion", read_motion},
        {"joint_torque_pulse", read_torque_pulse},
        {"initial_angular_velocity", read_angular_velocity},
    };
    return table;
}

}  // namespace

const std::vector<std::string>& effect_types() {
    static const std::vector<std::string> types = [] {
        std::vector<std::string> out;
        for (const auto& [type, reader] : readers()) out.push_back(type);
        return out;
    }();
    return types;
}

Effects read_effects(const nlohmann::json& effects, const std::string& file, const std::string& pointer) {
    const Located section{effects, file, pointer};
    if (!effects.is_array()) section.fail("an array of effect objects");
    Effects out;
    for (std::size_t i = 0; i < effects.size(); ++i) {
        const Located item = section.element(i);
        if (!item.value.is_object()) item.fail("an effect object {\"type\": ..., parameters}");
        EffectObject e(item.value, file, item.pointer);
        std::string types;
        for (const std::string& t : effect_types()) types += (types.empty() ? "" : ", ") + t;
        if (!item.has("type")) item.fail("an effect with a \"type\" (one of: " + types + ")");
        const nlohmann::json& type = item.value.at("type");
        const Reader* reader = nullptr;
        if (type.is_string())
            for (const auto& [name, r] : readers())
                if (name == type.get<std::string>()) reader = &r;
        if (reader == nullptr) item.child("type").fail("an effect type (one of: " + types + ")");
        Effect effect;
        effect.type = type.get<std::string>();
        effect.pointer = item.pointer;
        e.set_type(effect.type);
        effect.name = e.string("name", "");
        if (e.has("note") && !item.value.at("note").is_string()) item.child("note").fail("a string (free text)");
        effect.parameters = (*reader)(e);
        e.reject_unknown_keys();
        out.push_back(std::move(effect));
    }
    return out;
}

Effects case_effects(const Case& c) {
    if (!c.extra.is_object() || !c.extra.contains("effects")) return {};
    return read_effects(c.extra.at("effects"), c.file, "/effects");
}

}  // namespace fallrecon
