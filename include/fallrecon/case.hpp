#pragma once
// A simulation case: the scene, the body, the initial conditions and the
// simulation settings. All immutable descriptions; the per-trial mutable state
// (a Bullet world, the recorded trajectory) lives in the engine.
//
// Units: SI; angles in degrees in the JSON, radians here.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/body_model.hpp"

namespace fallrecon {

enum class ContactLawType { spring_damper, cubic };

struct SurfaceMaterial {
    double friction = 0.6;
    double restitution = 0.0;
    // Contact compliance (a penalty spring-damper along the normal); decides
    // impact forces. Segment soft tissue, where set, is in series with it.
    double stiffness_N_per_m = 2.0e5;
    double damping_N_s_per_m = 2.0e3;
    // The contact law: the linear spring-damper above, or the cubic law of
    // seed 004 eq. 26, F = k d^3 (1 + b dd/dt) at penetration d
    // (engine/sim/contact_laws.hpp), which then replaces stiffness and damping.
    ContactLawType law = ContactLawType::spring_damper;
    double cubic_stiffness_N_per_m3 = 0.0;
    double cubic_damping_s_per_m = 0.0;
};

enum class SurfaceType { plane, box };

struct Surface {
    std::string name;
    SurfaceType type = SurfaceType::box;
    // box: centre and full size along its own axes; plane: a point on it and
    // its unit normal.
    Vec3 center_m = Vec3::Zero();
    Vec3 size_m = Vec3::Zero();
    Vec3 rotation_rad = Vec3::Zero();  // XYZ intrinsic
    Vec3 normal = Vec3::UnitZ();
    SurfaceMaterial material;
};

struct Scene {
    Vec3 gravity_m_s2 = Vec3(0.0, 0.0, -9.81);
    std::vector<Surface> surfaces;
};

enum class PushKind { velocity_change, impulse };

struct Push {
    bool enabled = false;
    std::string segment = "central_torso";
    Vec3 direction = Vec3::UnitX();  // world frame, normalised on load
    PushKind kind = PushKind::velocity_change;
    double speed_m_s = 0.0;          // velocity_change: the segment's (and, at t=0, whole body's) speed change
    double impulse_N_s = 0.0;        // impulse: J applied to the segment
    double time_s = 0.0;
    double duration_s = 0.0;         // 0 = instantaneous
    bool whole_body = true;          // velocity_change at t=0: every segment gets it (a shove of the standing body)
};

// Joint actions the engine executes during a trial, on one DOF each. They
// are what a case's time-dependent effects become (apply_effects,
// include/fallrecon/effects.hpp, docs/effects.md); a plain case has none.
// Carried in InitialConditions, like the push, so that every simulate() caller
// (and search's SimulateFunction) passes them through unchanged.

// A Kelvin-Voigt element added to a DOF's passive law, always on:
// tau = -k (q - q_ref) - c qdot. Its elastic energy is counted as spring energy.
struct JointSpring {
    std::string joint;
    int dof = 0;                       // index within the joint's DOFs
    double stiffness_Nm_per_rad = 0.0;
    double damping_Nm_s_per_rad = 0.0;
    double reference_rad = 0.0;
};

enum class MotionProfile { smoothstep, linear, sine_squared };

// A prescribed joint-angle law: over [start_s, end_s] the reference angle goes
// from `from_rad` (or the DOF's angle at start_s) to `to_rad` along `profile`,
// is held for hold_s, and the DOF is then released. The DOF tracks it through a
// stiff spring-damper (absolute gains: a DOF's own inverse inertia says
// nothing of what it moves when a foot or knee is on the ground), treated
// implicitly like a hard stop (docs/effects.md). Its work is counted as input work.
struct JointMotion {
    std::string joint;
    int dof = 0;
    double start_s = 0.0;
    double end_s = 0.0;
    double hold_s = 0.0;
    std::optional<double> from_rad;
    double to_rad = 0.0;
    MotionProfile profile = MotionProfile::smoothstep;
    // sine_squared: from + (to - from) sin^2(rate (t - start_s)^exponent)
    // until end_s, `to` after it (seed 004 eqs. 29-30: rate lambda, exponent 3).
    double sine_rate_per_s_n = 0.0;
    double sine_exponent = 3.0;
    double tracking_stiffness_Nm_per_rad = 2000.0 * 57.29577951308232;   // 2000 N·m/deg
    double tracking_damping_Nm_s_per_rad = 20.0 * 57.29577951308232;     // 20 N·m·s/deg
};

enum class PulseShape { constant, half_sine };

// A torque on a DOF over [start_s, start_s + duration_s): constant, or a half
// sine with peak torque_Nm. Its work is counted as input work.
struct JointTorquePulse {
    std::string joint;
    int dof = 0;
    double start_s = 0.0;
    double duration_s = 0.0;
    double torque_Nm = 0.0;
    PulseShape shape = PulseShape::constant;
};

struct Drives {
    std::vector<Push> pushes;          // besides InitialConditions::push
    std::vector<JointSpring> springs;
    std::vector<JointMotion> motions;
    std::vector<JointTorquePulse> torques;
    bool empty() const { return pushes.empty() && springs.empty() && motions.empty() && torques.empty(); }
};

struct InitialConditions {
    double x_m = 0.0;
    double y_m = 0.0;
    double heading_rad = 0.0;        // rotation of the body's x axis about world z
    double floor_z_m = 0.0;          // height of the surface the feet stand on
    double lift_m = 0.0;             // extra clearance above it
    std::map<std::string, std::vector<double>> posture_rad;  // joint -> one angle per DOF
    std::map<std::string, std::vector<double>> joint_velocity_rad_s;  // joint -> one rate per DOF (0 otherwise)
    Vec3 angular_velocity_rad_s = Vec3::Zero();  // whole body, about its COM, world frame
    Vec3 linear_velocity_m_s = Vec3::Zero();     // whole body
    Push push;
    Drives drives;                   // from the case's effects (apply_effects)
};

struct RestCriterion {
    double kinetic_energy_J = 0.5;
    double hold_s = 0.1;
    // No rest before this time: a standing body is an unstable equilibrium
    // whose kinetic energy stays below the threshold for the first ~0.2 s of
    // its passive collapse (measured: the stairwell's standing trials with a
    // 0.1 m/s shove were declared at rest, standing, at 0.15 s).
    double min_time_s = 1.5;
};

// How a (sub)step advances the positions (docs/engine.md, "Midpoint steps").
//   semi_implicit_euler: Bullet's: velocity from the forces, contacts and
//     solve at the step's start, then positions by the whole step with it;
//   midpoint: positions drift half the step with the start velocity, the
//     forces, contacts and solve are taken there, and the positions go the
//     other half with the solved velocity (Moreau's midpoint scheme): exact
//     in free fall, the position-dependent forces (gravity's torques, the
//     passive curves, the contacts' springs) taken mid-step, and the
//     velocity terms (Coriolis, gyroscopic) at a predicted mid-step velocity:
//     second order in undamped free motion; still first order through the implicit
//     damping, the contacts' compliance and friction, with smaller errors.
enum class Integrator { semi_implicit_euler, midpoint };

// "semi_implicit_euler" or "midpoint", as the case file spells it.
std::string integrator_name(Integrator integrator);

struct SimulationSettings {
    double step_s = 1.0 / 240.0;
    int solver_iterations = 20;
    double max_time_s = 4.0;
    double sample_rate_hz = 100.0;
    bool self_collision = true;
    bool joint_damping = true;
    bool joint_limits = true;
    bool passive_laws = true;
    bool contacts = true;
    // How finely contacts are resolved, as the largest h * rate allowed per
    // (sub)step for every contact that is loaded or about to be reached
    // (rate: the segment's frequency on the contact law, or its slow decay
    // rate when overdamped). 0: the default rule, which substeps impacts and
    // only the contacts that would need more than 4 substeps of h * rate 0.2.
    // With self-collision on, segment pairs that may touch are resolved too.
    // A loaded contact's substep is then r / rate whatever the step, so a
    // step-halving check must halve r as well: so measured, 0.05 against
    // 0.025 leaves the stairwell design's final poses a median 11.7 cm apart
    // (docs/engine.md, "Session 13"), at 4-9 times the cost; with rigid
    // stops, 0.025 against 0.0125 4.6 cm, at 17 times ("Session 14").
    double contact_resolution = 0.0;
    // One contact point per segment pair, the narrowphase's point of the
    // step, instead of Bullet's persistent manifold of up to four points of
    // earlier steps, each solved with the pair's whole spring-damper (so a
    // contact was one to four times as stiff as its law, by how far it had
    // rolled per step). Off by default: every figure of the repository was
    // measured with the manifold's points (docs/engine.md, "One point per
    // pair").
    bool single_point_contacts = false;
    // Hard stops as one-sided rows of the contacts' solve, with the stop
    // law's stiffness, instead of the per-DOF formula with the free-floating
    // inverse inertia (docs/engine.md, "Stops as one-sided rows"). Off by
    // default: every figure of the repository was measured with the formula.
    bool stop_rows = false;
    // Hard stops as rigid, inelastic limits at the ends of the range (rows
    // of the contacts' solve, as stop_rows, which it implies): a DOF that
    // reaches its limit loses its rate into the stop and sinks no further,
    // instead of meeting the stop law's spring. The law's bounce lasts about
    // 1 ms (10,000 N m/deg on a forearm's inertia), which no practical step
    // resolves: every step above some 35 us absorbs a step-dependent share
    // of it (measured: 45.3 J at 1/240 s, 28.3 J at 1/7680 s of the same
    // tumble in the air by 0.5 s, no damping), and that share moved a
    // 10 m/s shove's final pose by 0.88 m between h and h/2. Off by
    // default: every figure of the repository but those of session 14 was
    // measured with the stop law (docs/engine.md, "Rigid stops").
    bool rigid_stops = false;
    // Off the default: every figure of the repository but those of sessions
    // 15 and 16 was measured with semi-implicit Euler.
    Integrator integrator = Integrator::semi_implicit_euler;
    RestCriterion rest;
    // Energy growth beyond this (J, relative to the energy put in) flags the trial unstable.
    double energy_growth_tolerance_J = 5.0;
};

// How the body is obtained: built from anthropometry or read from a file.
struct BodySpec {
    std::string builder = "android";  // "android" or "file"
    double height_m = 1.75;
    double mass_kg = 75.0;
    std::string sex = "male";
    std::string file;                 // for builder == "file", relative to the case file
    // Measured subject data replacing the built or read values, segment by
    // segment (engine/body/segment_overrides.hpp).
    nlohmann::json segment_overrides = nlohmann::json::object();
};

struct Case {
    std::string name;
    std::string description;
    std::string file;                 // where it was read from
    BodySpec body_spec;
    Scene scene;
    InitialConditions initial;
    SimulationSettings settings;
    // Sections reserved for later stages (effects, evidence, unknowns,
    // objective, search, hypotheses), kept as the raw JSON object
    // {"unknowns": [...], ...} holding only the sections the case has. Their
    // readers validate them; the case reader only checks their JSON type.
    nlohmann::json extra = nlohmann::json::object();
    // The whole case JSON after --set overrides, as read: the record of what
    // was run (result files, reports).
    nlohmann::json effective_json = nlohmann::json::object();
};

}  // namespace fallrecon
