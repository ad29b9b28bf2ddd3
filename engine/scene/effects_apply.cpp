// Applying a case's effects to a trial's descriptions (docs/effects.md):
// static effects edit copies of the body, scene and initial conditions;
// time-dependent ones become InitialConditions::drives for the engine.
#include <cstdio>
#include <type_traits>

#include "fallrecon/effects.hpp"
#include "fallrecon/error.hpp"
#include "scene/case_body.hpp"
#include "scene/case_sections.hpp"

namespace fallrecon {
namespace {

// Angles given in degrees and ranges converted separately must not fail by a
// rounding bit at a limit.
constexpr double kRangeTolerance_rad = 1e-9;

std::string degrees_text(double radians) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", scene_detail::degrees(radians));
    return buffer;
}

class Applier {
public:
    Applier(BodyModel& body, Scene& scene, InitialConditions& initial, const std::string& file)
        : body_(body), scene_(scene), initial_(initial), file_(file) {}

    void apply(const Effect& effect) {
        at_ = effect.pointer;
        std::visit([this](const auto& p) { apply_one(p); }, effect.parameters);
    }

private:
    [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
        // Keys here are plain names and indices ("dofs/1"): no escaping needed.
        throw InputError(file_, key.empty() ? at_ : at_ + "/" + key, expected);
    }

    Segment& segment(const std::string& name, const std::string& key) {
        for (Segment& s : body_.segments)
            if (s.name == name) return s;
        std::string list;
        for (const Segment& s : body_.segments) list += (list.empty() ? "" : ", ") + s.name;
        fail(key, "expected a segment of body '" + body_.name + "' (" + list + "), got '" + name + "'");
    }

    Surface& surface(const std::string& name) {
        for (Surface& s : scene_.surfaces)
            if (s.name == name) return s;
        std::string list;
        for (const Surface& s : scene_.surfaces) list += (list.empty() ? "" : ", ") + s.name;
        fail("surface", "expected a surface of the scene (" + (list.empty() ? std::string("none") : list) + "), got '" +
                            name + "'");
    }

    int joint_index(const std::string& name) const {
        for (std::size_t j = 0; j < body_.joints.size(); ++j)
            if (body_.joints[j].name == name) return static_cast<int>(j);
        std::string list;
        for (const Joint& j : body_.joints) list += (list.empty() ? "" : ", ") + j.name;
        fail("joint", "expected a joint of body '" + body_.name + "' (" + list + "), got '" + name + "'");
    }

    static std::string dof_names(const Joint& joint) {
        std::string list;
        for (std::size_t k = 0; k < joint.dofs.size(); ++k)
            list += (list.empty() ? "" : ", ") + std::to_string(k) + " " + joint.dofs[k].name;
        return list;
    }

    // The DOF index of `dof` (name or digits) in `joint`; "" is DOF 0 of a
    // one-DOF joint. `key` names the JSON key for errors.
    int dof_index(const Joint& joint, const std::string& dof, const std::string& key) const {
        if (dof.empty()) {
            if (joint.dofs.size() == 1) return 0;
            fail("", "expected a \"dof\": joint '" + joint.name + "' has " + std::to_string(joint.dofs.size()) +
                         " DOFs (" + dof_names(joint) + ")");
        }
        if (dof.find_first_not_of("0123456789") == std::string::npos) {
            const std::size_t k = std::stoul(dof);
            if (k < joint.dofs.size()) return static_cast<int>(k);
        } else {
            for (std::size_t k = 0; k < joint.dofs.size(); ++k)
                if (joint.dofs[k].name == dof) return static_cast<int>(k);
        }
        fail(key, "expected a DOF of joint '" + joint.name + "' (" + dof_names(joint) + "), got '" + dof + "'");
    }

    void check_in_range(const Joint& joint, int k, double angle, const std::string& key) const {
        const DofRange& r = joint.dofs[k].range;
        if (angle < r.lower_rad - kRangeTolerance_rad || angle > r.upper_rad + kRangeTolerance_rad)
            fail(key, "expected an angle within the range of motion of " + joint.name + " " + joint.dofs[k].name + " [" +
                          degrees_text(r.lower_rad) + ", " + degrees_text(r.upper_rad) + "] deg, got " +
                          degrees_text(angle));
    }

    void apply_one(const PushEffect& p) {
        segment(p.push.segment, "segment");
        initial_.drives.pushes.push_back(p.push);
    }

    void apply_one(const JointKelvinVoigtEffect& p) {
        const Joint& joint = body_.joints[joint_index(p.dof.joint)];
        const int k = dof_index(joint, p.dof.dof, "dof");
        initial_.drives.springs.push_back(
            {joint.name, k, p.stiffness_Nm_per_rad, p.damping_Nm_s_per_rad, p.reference_rad});
    }

    static void scale_law(PassiveLaw& law, double s) {
        // Every curve type is linear in these coefficients, so the scaled
        // law is exactly s times the curve; the hard stop is rebuilt from the
        // scaled curve at the limit as for any law (its guards keep it
        // restoring at s = 0).
        std::visit(
            [s](auto& curve) {
                using T = std::decay_t<decltype(curve)>;
                if constexpr (std::is_same_v<T, LinearLaw>) {
                    curve.k_negative_Nm_per_rad *= s;
                    curve.k_positive_Nm_per_rad *= s;
                } else if constexpr (std::is_same_v<T, SplineLaw>) {
                    for (double& t : curve.torques_Nm) t *= s;
                } else {
                    curve.constant_Nm *= s;
                    for (ExponentialTerm& term : curve.terms) term.sign *= s;
                }
            },
            law.curve);
        law.offset_Nm *= s;
    }

    void apply_one(const JointLawScaleEffect& p) {
        Joint& joint = body_.joints[joint_index(p.dof.joint)];
        if (p.dof.dof.empty()) {
            for (Dof& dof : joint.dofs) scale_law(dof.law, p.scale);
        } else {
            scale_law(joint.dofs[dof_index(joint, p.dof.dof, "dof")].law, p.scale);
        }
    }

    void apply_one(const JointRangeEffect& p) {
        Joint& joint = body_.joints[joint_index(p.dof.joint)];
        const int k = dof_index(joint, p.dof.dof, "dof");
        joint.dofs[k].range = {p.lower_rad, p.upper_rad};
        // A start beyond the new range would begin inside a hard stop.
        if (auto it = initial_.posture_rad.find(joint.name); it != initial_.posture_rad.end() && k < static_cast<int>(it->second.size()))
            if (it->second[k] < p.lower_rad - kRangeTolerance_rad || it->second[k] > p.upper_rad + kRangeTolerance_rad)
                fail("lower_deg", "expected a range that holds the case's initial posture (" + joint.name + " " +
                                      joint.dofs[k].name + " at " + degrees_text(it->second[k]) + " deg)");
    }

    void apply_one(const ContactComplianceEffect& p) {
        if (!p.surface.empty()) {
            SurfaceMaterial& m = surface(p.surface).material;
            // A value the surface's law does not use would change nothing, silently.
            const bool cubic = m.law == ContactLawType::cubic;
            if (cubic && (p.stiffness_N_per_m || p.damping_N_s_per_m))
                fail(p.stiffness_N_per_m ? "stiffness_N_per_m" : "damping_N_s_per_m",
                     "expected \"cubic_stiffness_N_per_m3\" / \"cubic_damping_s_per_m\": surface '" + p.surface +
                         "' has the cubic contact law, which does not use the linear stiffness and damping");
            if (!cubic && (p.cubic_stiffness_N_per_m3 || p.cubic_damping_s_per_m))
                fail(p.cubic_stiffness_N_per_m3 ? "cubic_stiffness_N_per_m3" : "cubic_damping_s_per_m",
                     "expected \"stiffness_N_per_m\" / \"damping_N_s_per_m\": surface '" + p.surface +
                         "' has the linear spring-damper law");
            if (p.stiffness_N_per_m) m.stiffness_N_per_m = *p.stiffness_N_per_m;
            if (p.damping_N_s_per_m) m.damping_N_s_per_m = *p.damping_N_s_per_m;
            if (p.cubic_stiffness_N_per_m3) m.cubic_stiffness_N_per_m3 = *p.cubic_stiffness_N_per_m3;
            if (p.cubic_damping_s_per_m) m.cubic_damping_s_per_m = *p.cubic_damping_s_per_m;
            return;
        }
        for (std::size_t i = 0; i < p.segments.size(); ++i) {
            Segment& s = segment(p.segments[i], p.listed ? "segments/" + std::to_string(i) : "segment");
            if (!s.contact && !(p.stiffness_N_per_m && p.damping_N_s_per_m))
                fail("", "expected both \"stiffness_N_per_m\" and \"damping_N_s_per_m\": segment '" + s.name +
                             "' has no soft tissue of its own to keep the other from");
            ContactCompliance c = s.contact.value_or(ContactCompliance{});
            if (p.stiffness_N_per_m) c.stiffness_N_per_m = *p.stiffness_N_per_m;
            if (p.damping_N_s_per_m) c.damping_N_s_per_m = *p.damping_N_s_per_m;
            s.contact = c;
        }
    }

    void apply_one(const SurfaceFrictionEffect& p) { surface(p.surface).material.friction = p.friction; }

    void apply_one(const SegmentInertiaEffect& p) {
        Segment& s = segment(p.segment, "segment");
        s.mass_kg *= p.mass_scale;
        s.inertia_kg_m2 *= p.mass_scale;  // same shape, same density change
        s.com_m += p.com_offset_m;
    }

    void apply_one(const SegmentContactOffEffect& p) {
        for (std::size_t i = 0; i < p.segments.size(); ++i)
            segment(p.segments[i], p.listed ? "segments/" + std::to_string(i) : "segment").collides = false;
    }

    void apply_one(const PrescribedJointMotionEffect& p) {
        const Joint& joint = body_.joints[joint_index(p.joint)];
        std::vector<int> dofs;
        if (p.dofs.empty()) {
            if (p.to_rad.size() != joint.dofs.size())
                fail("to_deg", "expected " + std::to_string(joint.dofs.size()) + " angle(s), one per DOF of joint '" +
                                   joint.name + "' (" + dof_names(joint) + "), or a \"dofs\" list");
            for (std::size_t k = 0; k < joint.dofs.size(); ++k) dofs.push_back(static_cast<int>(k));
        } else {
            for (std::size_t i = 0; i < p.dofs.size(); ++i)
                dofs.push_back(dof_index(joint, p.dofs[i], "dofs/" + std::to_string(i)));
        }
        for (std::size_t i = 0; i < dofs.size(); ++i) {
            check_in_range(joint, dofs[i], p.to_rad[i], "to_deg/" + std::to_string(i));
            JointMotion m = p.law;
            m.joint = joint.name;
            m.dof = dofs[i];
            m.to_rad = p.to_rad[i];
            if (!p.from_rad.empty()) {
                check_in_range(joint, dofs[i], p.from_rad[i], "from_deg/" + std::to_string(i));
                m.from_rad = p.from_rad[i];
            }
            for (const JointMotion& other : initial_.drives.motions)
                if (other.joint == m.joint && other.dof == m.dof && m.start_s < other.end_s + other.hold_s &&
                    other.start_s < m.end_s + m.hold_s)
                    fail("start_s", "expected a time window that does not overlap another prescribed motion of " + joint.name +
                                        " " + joint.dofs[m.dof].name);
            initial_.drives.motions.push_back(m);
        }
    }

    void apply_one(const JointTorquePulseEffect& p) {
        const Joint& joint = body_.joints[joint_index(p.dof.joint)];
        JointTorquePulse pulse = p.pulse;
        pulse.joint = joint.name;
        pulse.dof = dof_index(joint, p.dof.dof, "dof");
        initial_.drives.torques.push_back(pulse);
    }

    void apply_one(const InitialAngularVelocityEffect& p) { initial_.angular_velocity_rad_s += p.angular_velocity_rad_s; }

    BodyModel& body_;
    Scene& scene_;
    InitialConditions& initial_;
    const std::string& file_;
    std::string at_;
};

}  // namespace

void apply_effects(const Effects& effects, BodyModel& body, Scene& scene, InitialConditions& initial,
                   const std::string& file) {
    Applier applier(body, scene, initial, file);
    for (const Effect& effect : effects) applier.apply(effect);
}

CaseTrial case_trial(const Case& c, const BodyModel& case_body) {
    CaseTrial trial{case_body, c.scene, c.initial, c.settings};
    apply_effects(case_effects(c), trial.body, trial.scene, trial.initial, c.file);
    return trial;
}

CaseTrial case_trial(const Case& c) { return case_trial(c, build_case_body(c)); }

}  // namespace fallrecon
