#pragma once
// Profile intervals of a named cause's parameters (docs/diagnose.md,
// "Uncertainty").
//
// The curvature of the chi-square at the fit (a Wald interval) is local and
// holds the other values fixed: on a fall, where a stiffer knee can be traded
// for a different heading or push, it gave +-0.016 N m/deg around a fitted
// 10.0 with the truth at 4 (measured, README). The profile instead fixes the
// parameter at values along its whole range and refits everything else (the
// case's unknowns and the effect's other parameters) to the training
// chi-square, warm-started from the neighbouring value. The 95 % interval is
// every scanned value whose profile lies within Delta = 3.84 s of the lowest
// profile met, s the training chi-square per degree of freedom there (at
// least 1, so that a model that still misfits gets a wider interval). It is
// reported as its envelope and, conservatively, as the nearest scanned
// values outside it, with a flag when outside values lie between inside ones
// (a rugged profile), the number of local minima, and when it reaches a
// bound. Each profile value is a local refit: where the fall is chaotic in
// the unknowns, a refit may miss the best unknowns at that value, so the
// profile is an upper bound and the interval is conditional on the refits
// (reported with the scale and the local minima; docs/diagnose.md).
//
// The profile is the fit's own minimisation continued along one coordinate:
// when it meets a lower training chi-square than the fit, the fit had
// stopped in a local minimum, and `best` holds the better values.

#include <vector>

#include "search/diagnose/candidates.hpp"
#include "search/diagnose/fit.hpp"

namespace fallrecon::diagnose {

struct ProfileOptions {
    int grid_intervals = 12;            // uniform values over the parameter's range
    int evaluations_per_free_value = 4; // NLopt budget at each profile value (at least min_evaluations)
    int min_evaluations = 8;
    double initial_step = 0.04;         // normalised, for the refit of the free values
    int bisections = 2;                 // at each end of the interval
};

struct ProfilePoint {
    double value = 0.0;
    double chi2_train = 0.0;            // +inf when no valid refit
    std::vector<double> unknowns;       // refitted
    std::vector<double> parameters;     // the candidate's, this one at `value`
};

struct ProfileInterval {
    std::size_t parameter = 0;          // index into the candidate's parameters
    double estimate = 0.0;              // the fit's value
    double delta_chi2 = 0.0;            // 3.84 * scale
    double scale = 1.0;
    double lower = 0.0, upper = 0.0;    // envelope of the scanned values within delta of the lowest profile
    // The nearest scanned values outside the envelope (or the range's bounds):
    // the interval's true ends lie between these and lower/upper, so
    // [outer_lower, outer_upper] is the conservative interval (ci95).
    double outer_lower = 0.0, outer_upper = 0.0;
    int local_minima = 0;               // scanned values lower than both neighbours (rugged when > 1)
    bool lower_at_bound = false, upper_at_bound = false;
    bool contiguous = true;             // no scanned value outside the interval lies inside the envelope
    ProfilePoint best;                  // the lowest training chi-square met (the fit's point or better)
    bool improved_fit = false;          // best is lower than the fit's own
    std::vector<ProfilePoint> points;   // by value
    int simulations = 0;
};

// `fit`: the named candidate's fit (its unknowns and parameters);
// `parameters_in_model`: unknowns + effect parameters (+ earlier rounds'),
// for the degrees of freedom of the scale.
ProfileInterval profile_interval(const FitSetup& setup, const DataScorer& scorer, const Candidate& candidate,
                                 const FitResult& fit, std::size_t parameter, int parameters_in_model,
                                 const ProfileOptions& options = {});

}  // namespace fallrecon::diagnose
