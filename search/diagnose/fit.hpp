#pragma once
// Fitting a case to measured data (docs/diagnose.md): the data are split
// into a training part and a held-out part; a fit varies the case's own
// unknowns (its "unknowns" section, as the reconstruction does) and the
// parameters of one candidate effect to minimise the training chi-square,
// with the search's NLopt refinement (search/refine.hpp); the held-out part
// scores it.
//
// Splits:
//  - channels (default): the measured subjects (segments, markers, force
//    channels) in file order alternate between training and held-out, so
//    the held-out channels are other segments' and markers' (scalars are
//    always training data);
//  - blocks: time blocks of block_s alternate, every channel in both parts;
//  - later: training before train_fraction of the record, held out after.
//
// A simulated value the model does not predict at a measured time (the fall
// ended unstable, or before the sample) counts as r^2 = 25, so that no fit
// gains by predicting less. The simulation runs to 50 ms past the data's
// last sample and is sampled at every step (as `fallrecon synth` does).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/body_model.hpp"
#include "fallrecon/measured_data.hpp"
#include "fallrecon/simulation.hpp"
#include "search/diagnose/candidates.hpp"

namespace fallrecon::diagnose {

enum class SplitKind { channels, blocks, later };
const char* to_string(SplitKind kind);
// "channels", "blocks", "later"; throws InputError(source, "", ...) otherwise.
SplitKind parse_split_kind(const std::string& text, const std::string& source);

struct SplitOptions {
    SplitKind kind = SplitKind::channels;
    double block_s = 0.1;
    double train_fraction = 0.6;
};

struct Score {
    bool valid = false;                 // the simulation was not unstable
    std::string status;                 // the engine's status
    double chi2_train = 0.0, chi2_held = 0.0;
    double chi2_train_early = 0.0;      // training samples up to the score's early end
    int n_train = 0, n_held = 0;
    int unpredicted = 0;
    std::vector<double> r2_held;        // per held-out sample, in a fixed order
    // Lag-1 products of the held-out normalised residuals, consecutive
    // samples of a channel (both predicted): sum r_i r_i+1 and sum (r_i^2 + r_i+1^2) / 2.
    double held_lag1_product = 0.0, held_lag1_square = 0.0;
    // Their ratio, clamped to [0, 0.999]: about 0 for white noise, towards 1
    // when what is left is a smooth misfit rather than noise.
    double held_autocorrelation() const;
    double chi2_total() const { return chi2_train + chi2_held; }
    int n_total() const { return n_train + n_held; }
};

class DataScorer {
public:
    DataScorer(const BodyModel& body, const MeasuredData& data, const SplitOptions& options);
    Score score(const BodyModel& body, const SimulationResult& result, bool keep_held_samples = false,
                double early_end_s = -1.0) const;
    double end_time_s() const { return end_time_s_; }
    int train_samples() const { return n_train_; }
    int held_samples() const { return n_held_; }
    const MeasuredData& data() const { return *data_; }

private:
    struct Channel {
        const MeasuredChannel* channel;
        std::vector<double> t, value;
        std::vector<char> held;
    };
    const MeasuredData* data_;
    std::vector<Channel> channels_;
    double end_time_s_ = 0.0;
    int n_train_ = 0, n_held_ = 0;
};

// One of the case's unknowns, as the reconstruction reads them.
struct CaseUnknown {
    std::string name;
    std::string path;   // dotted, as --set takes it
    double min = 0.0, max = 0.0;
    double start = 0.0; // the case's own value, clamped into [min, max] (the midpoint when it has none)
};

// The case's "unknowns" section (empty when it has none); InputError(file, "/unknowns/i/...").
std::vector<CaseUnknown> read_case_unknowns(const nlohmann::json& case_json, const std::string& file);

struct FitSetup {
    nlohmann::json case_json;               // the effective case
    std::string file;
    std::vector<CaseUnknown> unknowns;
    std::vector<nlohmann::json> fixed_effects;  // effects added by earlier rounds, at their fitted values
    double max_time_s = 0.0;                // the simulation's end (data end + 50 ms)
};

// A fit with a candidate first screens the candidate's parameters (the
// unknowns held): a full factorial of screen_levels for one parameter, a
// Sobol design of screen_points_per_parameter x k points for k; the
// objective of a fall is rugged in parameters that change the order of
// contacts (a mass scale of 1.4 fitted better than 1.2 and 1.6 on data made
// with 2.0, measured), so a local method from "no effect" alone can stop
// far from the truth. NLopt then refines everything from the best point.
struct FitOptions {
    int screen_levels = 7;
    int screen_points_per_parameter = 6;
    // Then a local search (subplex) in the candidate's parameters alone from
    // the screen's best, the unknowns still held: this many evaluations per
    // parameter, at least polish_min_evaluations.
    int polish_evaluations_per_parameter = 3;
    int polish_min_evaluations = 5;
    int evaluations_per_parameter = 10;     // NLopt budget: this many per varied value, at least min_evaluations
    int min_evaluations = 12;
    double xtol = 1e-3;                     // normalised
    double initial_step = 0.08;             // normalised (about half the screen's spacing)
};

struct FitResult {
    std::vector<double> unknowns;           // fitted, in setup order
    std::vector<double> parameters;         // the candidate's, fitted
    Score score;                            // at the fit, held-out samples kept
    int simulations = 0;
    std::string nlopt_status = "not run";
    bool screened = false;                  // screen_fit's result: the screen's best point, not refined
};

// The case JSON of a fit's values: unknowns set, fixed effects and the candidate's effect appended.
nlohmann::json fitted_case_json(const FitSetup& setup, const std::vector<double>& unknowns, const Candidate* candidate,
                                const std::vector<double>& parameters);

// Simulates the case of those values (the body of the setup's case given, or rebuilt when an unknown touches it).
SimulationResult simulate_fit(const FitSetup& setup, const nlohmann::json& case_json, BodyModel* simulated_body = nullptr);

// Evaluates one point.
Score evaluate_fit(const FitSetup& setup, const DataScorer& scorer, const std::vector<double>& unknowns,
                   const Candidate* candidate, const std::vector<double>& parameters, bool keep_held_samples,
                   double early_end_s = -1.0);

// The first stage of fit(): the candidate's parameters screened and then
// polished locally, the unknowns held at `unknown_start`; the result is the
// best point met (or the start), scored with its held-out samples
// (`screened` set). With no candidate or no parameters: the start,
// unscored, no simulation.
FitResult screen_fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate,
                     const std::vector<double>& unknown_start, const FitOptions& options);

// The second stage: NLopt over the unknowns and the parameters from a
// screen_fit result, then the fitted point scored.
FitResult refine_fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate, const FitResult& from,
                     const FitOptions& options);

// Minimises the training chi-square over the unknowns (from `unknown_start`)
// and the candidate's parameters (from their starts); candidate null: the
// unknowns only (the baseline). With nothing to vary, one evaluation.
// refine_fit(screen_fit(...)).
FitResult fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate,
              const std::vector<double>& unknown_start, const FitOptions& options);

}  // namespace fallrecon::diagnose
