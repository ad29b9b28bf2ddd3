#pragma once
// How much a fit owes to the numerics: the same condition simulated again
// with a finer resolution (half the step, twice the solver iterations). A
// multi-contact fall can end in postures tens of centimetres apart for a
// change of step (docs/engine.md, "Convergence"), so a best fit, or a
// hypothesis' verdict, that moves by more than the tolerance under these
// variants is a result of the model's resolution and the report must say so.
//
// Further variants keep the resolution and move every unknown by one part in
// 1e9 of its range, in a few sign patterns: a difference no evidence could
// ever resolve. Falls with several contacts amplify even that: on the
// stairwell design a nudge of 1e-9 moves the final pose by a median 3.6 cm
// (P90 0.79 m; docs/engine.md, "Convergence"), so the nudge measures how far
// the model itself determines the fit at all, and a verdict that flips under
// one of them is decided by noise.

#include <string>
#include <utility>
#include <vector>

#include "fallrecon/case.hpp"
#include "search/reconstruct/reconstruction_spec.hpp"
#include "search/trial_outcome.hpp"

namespace fallrecon::reconstruct {

// One unknown's move under a nudge: +offset, or -offset where that would
// leave [min, max] (offset may be negative).
struct UnknownNudge {
    std::string path;
    double offset = 0.0;
    double min = 0.0;
    double max = 0.0;
};

struct NumericalVariant {
    std::string name;  // "half step", "twice the solver iterations", "resolved contacts", "nudged unknowns 1"
    std::string path;  // case path it sets, e.g. "simulation.step_s"; "unknowns" for a nudge
    double value = 0.0;  // the value it sets; for a nudge, the fraction of each range
    std::vector<UnknownNudge> nudges;  // non-empty: the variant moves the unknowns instead of setting `path`
    // Further case values it sets with `path`: the half step of a case that
    // sets a contact resolution halves that too (a loaded contact's substep
    // is r / rate whatever the step, docs/engine.md "Session 13").
    std::vector<std::pair<std::string, double>> also;
};

// Small enough to be no physical difference (1 nm on a 1 m range), large
// enough to survive rounding of any value the case can hold.
constexpr double kNudgeFraction = 1e-9;

struct NumericalCheck {
    NumericalVariant variant;
    search::TrialOutcome outcome;
    double change = 0.0;  // objective under the variant minus the fit's own (valid outcomes only)
};

// The variants of a case run at step `step_s` with `iterations` solver
// iterations and contact resolution `contact_resolution` (0: the engine's
// default rule): half the step (and half the resolution, when set), twice
// the iterations, and the contacts resolved (to h * rate 0.05, or to half
// the case's own resolution when it sets one at most that). On the
// stairwell design with the stop law the final poses still move by a
// median 11.7 cm between (h, 0.05) and (h/2, 0.025) (docs/engine.md,
// "Session 13"); with rigid stops by 7.4 cm ("Session 14").
std::vector<NumericalVariant> resolution_variants(double step_s, int iterations, double contact_resolution = 0.0);
constexpr double kResolvedContacts = 0.05;

// The fit again with the other contact-point model: one point per segment
// pair when the case keeps Bullet's manifold points (the default), the
// manifold's points when it sets simulation.single_point_contacts. The
// manifold makes a contact one to four times as stiff as its law
// (docs/engine.md section 5, "One point per pair"), so a verdict that the
// point count decides is not the evidence's.
NumericalVariant contact_points_variant(bool single_point_contacts);

// The fit again with the other hard-stop model: the stops as rigid,
// inelastic limits when the case keeps the stop law (by the per-DOF
// formula, the default, or as rows with simulation.stop_rows), the law when
// it sets simulation.rigid_stops. The law's bounce is far shorter than any
// step, so how much of a fall's energy its stops take depends on the step
// (docs/engine.md section 3, "Rigid stops"), and a verdict that the stop
// model decides is not the evidence's.
NumericalVariant stop_model_variant(bool stop_rows, bool rigid_stops);

// The fit again with the other integrator: midpoint steps when the case
// keeps Bullet's semi-implicit Euler (the default), Euler when it sets
// simulation.integrator "midpoint". Their errors at 1/240 s are 6 (a
// topple) to 34 (a tumble in the air) times apart in the tests
// (docs/engine.md section 11), so a verdict that the integrator decides is not the
// evidence's. The value is the integrator's index in its enum (the case
// schema's closed set of names).
NumericalVariant integrator_variant(Integrator integrator);

// Every unknown moved by `fraction` of its range (unknowns with min == max stay).
NumericalVariant nudge_variant(const std::vector<Unknown>& unknowns, double fraction = kNudgeFraction);

// The sign (+1 or -1) of coordinate j in nudge k (0-based): all +, all -,
// alternating from +, alternating from -, then further patterns.
double nudge_sign(int k, std::size_t j);

// `count` nudges named "nudged unknowns 1".."count", each unknown j moved by
// +-fraction of its range with signs that differ between the nudges: all +,
// all -, alternating from +, alternating from -, then further patterns. One
// nudge samples the model's noise once; a few show its spread.
std::vector<NumericalVariant> nudge_variants(const std::vector<Unknown>& unknowns, int count,
                                             double fraction = kNudgeFraction);
constexpr int kDefaultNudges = 4;

// `point` with the variant's value set as one more (fixed) value, so that the
// evaluator applies it like any unknown and a cache keyed by the point's
// values never mistakes it for the point itself; for a nudge, `point` with its
// unknowns moved.
search::TrialPoint with_variant(const search::TrialPoint& point, const NumericalVariant& variant);

// Each variant of `point`, whose own objective is `objective`. Failed
// evaluations (exceptions) become a "failed" outcome.
std::vector<NumericalCheck> check_numerics(const search::TrialPoint& point, double objective,
                                           const std::vector<NumericalVariant>& variants,
                                           const search::TrialEvaluator& evaluator);

// The largest |change| over the valid checks; +inf when a check is not valid
// (the variant went unstable, failed or hit the time limit), 0 when there are none.
double largest_change(const std::vector<NumericalCheck>& checks);

}  // namespace fallrecon::reconstruct
