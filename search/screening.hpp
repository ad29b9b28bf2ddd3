#pragma once
// Screening a design's results: main effects per factor, the paper's rule for
// dropping factors that barely matter, and narrowing the ranges around the
// best trial for the next stage.
//
// Main effect of factor j at level l: the mean objective over the valid
// trials (status "ok") whose factor j sits at level l (full factorial) or in
// bin l of Factor::levels equal bins (LHS, Sobol). Its range: the largest
// minus the smallest level mean. Its relative range:
//     relative_range = range / overall_mean,
// overall_mean being the mean objective of all valid trials. Pascoletti et
// al. (2019) dropped omega because "the objective function variation is
// below 2%" across its range; we read that as relative_range < 0.02. The
// objective is a sum of distances, so overall_mean > 0 whenever any trial
// missed the target; when it is 0, relative_range is 0 if range is 0, else +inf.
//
// A main effect is a mean over every other factor's levels, so a factor
// whose effect changes sign with another's (or that moves a chaotic outcome
// by metres either way) can have a main effect near 0 and still decide the
// fall: measured, the stairwell's heading at 1.2 % of the mean while a
// 0.050 m fit needed it (docs/reconstruct.md, "Session 16"). A full
// factorial also gives each factor's elementary effects (Morris's
// mu*): the mean |change of the objective| between neighbouring levels of
// that factor with every other factor held, which counts such an effect
// whole. The drop rule needs both to be small.

#include <limits>
#include <string>
#include <vector>

#include "design.hpp"
#include "trial_outcome.hpp"

namespace fallrecon::search {

struct LevelEffect {
    int level = 0;
    double value = 0.0;           // the level's value, or the bin centre
    double mean_objective = 0.0;  // NaN when no valid trial sits there
    int trials = 0;               // valid trials at this level
};

struct MainEffect {
    std::string name;
    std::vector<LevelEffect> levels;
    double range = 0.0;
    double relative_range = 0.0;
    int best_level = -1;          // lowest mean objective
    double best_value = 0.0;
    // Full factorial: mean |objective difference| over the pairs of valid
    // trials one level apart in this factor and equal in every other
    // (NaN for LHS/Sobol, or without such a pair), and it over overall_mean.
    double elementary_effect = std::numeric_limits<double>::quiet_NaN();
    double relative_elementary_effect = std::numeric_limits<double>::quiet_NaN();
    int elementary_pairs = 0;
};

struct Screening {
    int valid_trials = 0;
    double overall_mean = 0.0;
    std::vector<MainEffect> effects;  // ranked: largest range first (ties: design factor order)
};

Screening main_effects(const Design& design, const std::vector<TrialRecord>& records);

struct DropDecision {
    std::vector<Factor> kept;          // design factor order
    std::vector<FixedFactor> dropped;  // held at their best level
};

// Drops every factor with relative_range < threshold (the paper's rule)
// whose relative elementary effect, where the design has one, is below the
// threshold too; held at its best level. Always keeps the top-ranked
// factor, so that a stage has something left to vary. A factor without any
// valid trial is kept.
DropDecision drop_small_effects(const Design& design, const Screening& screening, double threshold);

// New ranges centred on the best trial's values: best +- steps grid steps
// (grid step = (max - min) / (levels - 1) for a full factorial, the bin
// width (max - min) / levels otherwise), clipped to the bounds of the factor
// of the same name in `original` (the first stage's ranges; a factor not in
// it is clipped to its own range). Levels are kept.
std::vector<Factor> narrow_around(const Design& design, const TrialPoint& best, int steps,
                                  const std::vector<Factor>& original);

}  // namespace fallrecon::search
