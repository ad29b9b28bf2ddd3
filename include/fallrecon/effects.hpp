#pragma once
// Effects: named, parameterised extensions of a simulation case, written as
// data in the case's "effects" array (docs/effects.md). They are the
// candidate causes a diagnosis can add to a model (a push at t > 0, a joint
// stiffness, a soft floor, a mass error ...) and the set-up of experiments
// (a dummy's driven joints, an arm switched off).
//
// Two kinds:
//  - static effects change the immutable descriptions before a trial (the
//    body's laws, ranges, tissue, inertia; the scene's materials; the initial
//    velocity): apply_effects edits copies of them;
//  - time-dependent effects (pushes, prescribed joint motion, torque pulses)
//    and Kelvin-Voigt springs become InitialConditions::drives, which the
//    engine executes each step.
//
// Units: SI; angles in degrees in the JSON, radians here.

#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/body_model.hpp"
#include "fallrecon/case.hpp"

namespace fallrecon {

// A DOF named in an effect: the joint and, within it, a DOF by name or index
// ("" = every DOF of the joint where the effect allows it).
struct DofRef {
    std::string joint;
    std::string dof;  // DOF name, or its 0-based index written in digits
};

struct PushEffect {
    Push push;  // enabled; whole_body defaults to false for an effect
};
struct JointKelvinVoigtEffect {
    DofRef dof;
    double stiffness_Nm_per_rad = 0.0;
    double damping_Nm_s_per_rad = 0.0;
    double reference_rad = 0.0;
};
struct JointLawScaleEffect {
    DofRef dof;  // dof "" = every DOF of the joint
    double scale = 1.0;
};
struct JointRangeEffect {
    DofRef dof;
    double lower_rad = 0.0;
    double upper_rad = 0.0;
};
struct ContactComplianceEffect {
    std::vector<std::string> segments;  // soft tissue of these segments ...
    bool listed = false;                // (given as "segments": [...])
    std::string surface;                // ... or the material of this surface
    std::optional<double> stiffness_N_per_m;
    std::optional<double> damping_N_s_per_m;
    // A surface with the cubic law (F = k d^3 (1 + b dd/dt)) uses these, not the linear pair.
    std::optional<double> cubic_stiffness_N_per_m3;
    std::optional<double> cubic_damping_s_per_m;
};
struct SurfaceFrictionEffect {
    std::string surface;
    double friction = 0.0;
};
struct SegmentInertiaEffect {
    std::string segment;
    double mass_scale = 1.0;       // inertia scaled with the mass
    Vec3 com_offset_m = Vec3::Zero();  // segment frame
};
struct SegmentContactOffEffect {
    std::vector<std::string> segments;
    bool listed = false;  // given as "segments": [...]
};
struct PrescribedJointMotionEffect {
    std::string joint;
    std::vector<std::string> dofs;   // empty = every DOF of the joint, in order
    std::vector<double> to_rad;      // one per driven DOF
    std::vector<double> from_rad;    // empty = from the angle at start_s
    JointMotion law;                 // times, profile, tracking (joint/dof/angles unused)
};
struct JointTorquePulseEffect {
    DofRef dof;
    JointTorquePulse pulse;          // joint/dof unused
};
struct InitialAngularVelocityEffect {
    Vec3 angular_velocity_rad_s = Vec3::Zero();  // added to the case's, world frame
};

using EffectParameters =
    std::variant<PushEffect, JointKelvinVoigtEffect, JointLawScaleEffect, JointRangeEffect, ContactComplianceEffect,
                 SurfaceFrictionEffect, SegmentInertiaEffect, SegmentContactOffEffect, PrescribedJointMotionEffect,
                 JointTorquePulseEffect, InitialAngularVelocityEffect>;

struct Effect {
    std::string type;      // e.g. "push", as in the JSON
    std::string name;      // optional label
    std::string pointer;   // where it was read, e.g. "/effects/2" (errors name it)
    EffectParameters parameters;
};

using Effects = std::vector<Effect>;

// The effect types, in the order docs/effects.md lists them.
const std::vector<std::string>& effect_types();

// Reads and checks an "effects" array (everything that does not need the
// body: keys, JSON types, value ranges); InputError(file, "/effects/2/..."),
// unknown keys and types included.
Effects read_effects(const nlohmann::json& effects, const std::string& file = "",
                     const std::string& pointer = "/effects");

// The case's effects (its "effects" section, empty when it has none).
Effects case_effects(const Case& c);

// Applies the effects, in order, to copies of a trial's descriptions: static
// effects edit body, scene and initial; time-dependent ones are appended to
// initial.drives. Throws InputError(file, "/effects/i/...") when an effect
// names a segment, joint, DOF or surface the body or scene does not have, or
// its values do not fit them (a target outside the DOF's range ...).
void apply_effects(const Effects& effects, BodyModel& body, Scene& scene, InitialConditions& initial,
                   const std::string& file = "");

// What one trial of a case simulates: the case's body, scene and initial
// conditions with its effects applied. Every command that simulates a case
// goes through case_trial, so effects (and --set or unknowns that target
// them) act everywhere alike.
struct CaseTrial {
    BodyModel body;
    Scene scene;
    InitialConditions initial;
    SimulationSettings settings;
};
CaseTrial case_trial(const Case& c);                              // builds the body
CaseTrial case_trial(const Case& c, const BodyModel& case_body);  // body = build_case_body(c), built once

}  // namespace fallrecon
