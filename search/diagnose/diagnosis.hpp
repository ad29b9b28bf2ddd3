#pragma once
// Naming the cause of a departure (docs/diagnose.md):
//
// 1. the baseline: the case's own unknowns fitted to the training part of
//    the data; its residuals (where and when) and the data's
//    inverse-dynamics residuals (what is missing, per DOF);
// 2. candidates (candidates.hpp) from both and from the catalogue;
// 3. each candidate refitted with the unknowns on the training part, scored
//    on the held-out part: held-out gain G = chi2_base - chi2_cand, an
//    F-test of G / k against the candidate's held-out chi2 / n (the noise
//    left, from the data), and BIC = chi2 + p ln n over all the data; with
//    more than refit_top candidates, all are screened and only the best by
//    training chi2 refitted (the ones that then rank first or tie, too);
//    the round's base is refitted from the best candidate's unknowns
//    without its effect (a control) and replaced when that fits better;
// 4. the candidate with the largest held-out gain is named when its F-test
//    p-value is below alpha / M (M candidates in the round, Bonferroni);
//    when another significant candidate fits the held-out samples as well
//    (tie_test: their held-out chi2 differ by less than the chi2(1)
//    quantile at 1 - ambiguity_alpha in units of the noise left) the round
//    is ambiguous and nothing is named;
// 5. greedy forward selection: the next round looks for a second effect
//    against the named one, whose parameters are refitted with each new
//    candidate (from their fitted values) so that the first cannot keep a
//    value that only stood in for the missing second;
// 6. the named parameters' uncertainty: profile intervals
//    (profile_interval.hpp: the parameter held along its range, everything
//    else refitted), and for comparison the curvature of the total chi2
//    along each parameter, the others held (a Wald interval).
// Deterministic: each candidate's refit is sequential and seeded; candidates
// run in parallel but are collected in their fixed order.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/measured_data.hpp"
#include "search/diagnose/candidates.hpp"
#include "search/diagnose/fit.hpp"
#include "search/diagnose/id_residuals.hpp"
#include "search/diagnose/profile_interval.hpp"
#include "search/diagnose/residuals.hpp"
#include "search/diagnose/significance.hpp"

namespace fallrecon::diagnose {

struct DiagnoseOptions {
    SplitOptions split;
    CandidateOptions candidates;
    FitOptions fit;
    double alpha = 0.01;             // family-wise level of the F-test per round
    double ambiguity_alpha = 0.01;   // tie_test level
    // Effects named at most; 2 or more: greedy forward selection. 1 by
    // default: on the 2 s stairwell fall with one spring hidden, a second
    // round named an upper-arm mass scale that was not there (docs/diagnose.md, step 8).
    int max_effects = 1;
    // Staged refits: with more candidates than this in a round, every one is
    // screened (its parameters, the unknowns held) and only this many, the
    // best by training chi2, are refitted, plus any screened-only one that
    // then ranks first by held-out gain or ties with the first; <= 0: all refitted.
    int refit_top = 8;
    // The round's base refitted from the best candidate's unknowns, its
    // effect left out; adopted as the base when its training chi2 is lower.
    bool control_refit = true;
    bool inverse_dynamics = true;    // propose from the inverse-dynamics residuals
    bool uncertainty = true;         // intervals of the named parameters
    bool profile = true;             // profile intervals (else Wald only)
    ProfileOptions profile_options;
    int threads = 1;                 // candidates refitted in parallel; <= 0: all hardware threads
    std::function<void(const std::string&)> progress;  // called from worker threads, serialised
};

struct ParameterEstimate {
    std::string name, unit;
    double value = 0.0;
    double sigma = 0.0;              // NaN when the curvature is not positive
};

struct CandidateResult {
    Candidate candidate;             // in later rounds: with the effects named before (their parameters first)
    std::size_t prior_parameters = 0;  // how many of its parameters are those earlier effects' (refitted with it)
    FitResult fit;
    double train_gain = 0.0;
    double held_out_gain = 0.0;      // chi2 units
    double bic = 0.0, delta_bic = 0.0;  // delta: candidate - round baseline (negative is better)
    FTest test;
    bool significant = false;
};

struct DiagnosisRound {
    std::vector<CandidateResult> ranked;   // by held-out gain, largest first
    double threshold_p = 0.0;              // alpha / M (M: every candidate of the round, refitted or screened only)
    int refit_top = 0;                     // staged: how many were refitted after the screen (0: all were)
    // Control refits of the base from the best candidate's unknowns (diagnosis.cpp, control_refit).
    struct Control {
        std::string from;                  // the candidate whose unknowns it started from
        double chi2_train_before = 0.0, chi2_held_before = 0.0;
        double chi2_train = 0.0, chi2_held = 0.0;
        int simulations = 0;
        bool adopted = false;              // the base the candidates are scored against
    };
    std::vector<Control> controls;
    FitResult base_fit;                    // what the candidates were scored against
    std::optional<std::size_t> named;      // index into ranked
    struct Tie {
        std::string id;
        TieTest test;
        VuongTest vuong;  // for the record
    };
    std::vector<Tie> indistinguishable;    // significant candidates tied with the best
    std::vector<ParameterEstimate> parameters;  // of the named one (Wald)
    std::vector<ProfileInterval> profiles;      // of the named one, per parameter
    // The profile met a lower training chi2 than the named fit: the fit is
    // replaced by that point (the same minimisation, continued) and rescored.
    bool refit_by_profile = false;
    double chi2_train_before_profile = 0.0;
    bool profiles_current = true;  // false: the fit moved again after the last profiles (they are of the point before)
};

struct Diagnosis {
    std::string file;
    std::vector<CaseUnknown> unknowns;
    FitResult baseline;
    int baseline_parameters = 0;
    double baseline_bic = 0.0;
    ResidualSummary baseline_residuals;
    std::optional<IdResiduals> id;
    std::string id_note;
    std::vector<DiagnosisRound> rounds;
    std::vector<std::size_t> named_rounds;  // rounds whose candidate was named, in order
    bool ambiguous = false;
    FitResult final_fit;                    // the baseline, or the last named candidate's fit
    ResidualSummary final_residuals;
    nlohmann::json extended_case;           // the case with the named effects and fitted unknowns
    std::string verdict;
    int simulations = 0;
    SplitOptions split;
    int train_samples = 0, held_samples = 0;
    double alpha = 0.0, ambiguity_alpha = 0.0;
};

// `case_json`: the effective case (after --set); `data` checked against its body and scene.
Diagnosis diagnose(const nlohmann::json& case_json, const std::string& file, const MeasuredData& data,
                   const DiagnoseOptions& options = {});

const CandidateResult* named_cause(const Diagnosis& d, std::size_t index = 0);

nlohmann::json diagnosis_to_json(const Diagnosis& d);

}  // namespace fallrecon::diagnose
