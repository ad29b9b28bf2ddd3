#pragma once
// Candidate causes of a departure (docs/diagnose.md): effects of the
// catalogue (docs/effects.md) at the places the residuals point to, each
// with the parameters a refit varies and a function that writes the effect
// JSON for given parameter values.
//
// Where they come from:
//  - the departure windows of the baseline's residuals: the segments that
//    depart first get a push shortly before their first window, directed
//    along the measured-minus-model displacement there;
//  - the inverse-dynamics residuals (when given): the joint DOFs missing a
//    torque outside contact get a Kelvin-Voigt spring and a torque pulse over
//    the window;
//  - the catalogue at every plausible location: a spring at each knee, ankle
//    and hip DOF 0, the compliance and friction of every surface the
//    baseline touches, a mass error of every segment and of every limb (the
//    segments distal to a joint, one scale), an initial spin.
// Every candidate's start values mean "no effect", so a refit starts from
// the baseline.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/body_model.hpp"
#include "fallrecon/case.hpp"
#include "fallrecon/simulation.hpp"
#include "search/diagnose/id_residuals.hpp"
#include "search/diagnose/residuals.hpp"

namespace fallrecon::diagnose {

struct CandidateParameter {
    std::string name;          // as in the effect JSON where it is one value there ("stiffness_Nm_per_deg")
    std::string unit;
    double min = 0.0, max = 0.0;
    double start = 0.0;        // the no-effect value (or the departure's estimate, for a push time)
};

struct Candidate {
    std::string id;            // "segment_inertia:left_upper_arm"
    std::string type;          // the effect type
    std::string location;      // segment, joint or "joint+joint" (limb_inertia), "joint/dof" or surface
    std::string origin;        // why it was proposed
    std::vector<CandidateParameter> parameters;
    // > 0: the fit first matches only the training samples up to this time
    // (a push's first 0.25 s), where the chi2 is smooth in its time, then
    // all of them. After contacts begin, a push 1 ms earlier or later changes
    // which contacts happen: the whole record's chi2 jumps between 0.97 and
    // 24.7 times the noise's within 2 ms of the true time (measured).
    double focus_end_s = -1.0;
    // The effect objects for parameter values (one per parameter, in order):
    // an array of one effect, two for a push between steps (below), or one
    // segment_inertia per segment of a limb (limb_inertia).
    std::function<nlohmann::json(const std::vector<double>&)> make_effect;
};

struct CandidateOptions {
    std::vector<std::string> types;      // effect types to propose; empty = every type the diagnosis proposes
    std::vector<std::string> locations;  // only these segments / joints / surfaces; empty = all plausible
    // Exactly these candidates, "type:location" (e.g. "push:head", "joint_kelvin_voigt:left_knee/flexion"),
    // instead of the proposal; a push's time still comes from the departure windows.
    std::vector<std::string> only;
    int push_segments = 3;               // segments departing first that get a push
    int id_dofs = 4;                     // inverse-dynamics DOFs that get a spring and a pulse
    double push_impulse_max_Ns = 60.0;   // per horizontal component
    double stiffness_max_Nm_per_deg = 15.0;
    double mass_scale_min = 0.4, mass_scale_max = 2.5;
    double spin_max_deg_s = 90.0;
    double torque_max_Nm = 150.0;
    // The case's step. An instantaneous push acts at the first step at or
    // after its time, so the fit would see a chi2 constant between steps;
    // a push candidate at time t is therefore two pushes at the steps that
    // bracket t, the impulse split linearly between them (continuous in t).
    double step_s = 1.0 / 240.0;
};

// The types propose_candidates knows, in catalogue order.
const std::vector<std::string>& proposed_types();

// The segments distal to `joint`: its child and all the child's
// descendants in the body's joint tree, in the order of body.segments.
// Throws std::invalid_argument for a joint the body lacks.
std::vector<std::string> distal_segments(const BodyModel& body, const std::string& joint);

// Whether `limb_inertia` is proposed at `joint`: its distal subtree has at
// least 2 segments (one is `segment_inertia`) and not the root.
bool is_limb_joint(const BodyModel& body, const std::string& joint);

// `baseline`: the baseline fit's simulation; `residuals`: its residuals
// (windows); `id`: inverse-dynamics residuals of the data, or null.
// Deterministic order: by the order of the catalogue, then location.
std::vector<Candidate> propose_candidates(const BodyModel& body, const Scene& scene, const MeasuredData& data,
                                          const SimulationResult& baseline, const ResidualSummary& residuals,
                                          const IdResiduals* id, double data_end_s, const CandidateOptions& options = {});

// A candidate for one effect type at one location, with the default
// parameter ranges (used by tests and by --candidate). Throws
// std::invalid_argument for a type or location that does not fit the body.
Candidate make_candidate(const std::string& type, const std::string& location, const BodyModel& body,
                         const Scene& scene, double data_end_s, const CandidateOptions& options = {},
                         double event_time_s = -1.0);

}  // namespace fallrecon::diagnose
