#pragma once
// How far one fall's end is determined by its start: the same trial simulated
// again with its position moved by 1 nm and its heading by 1e-9 rad, in a few
// sign patterns, and the distance of every segment's final centre of mass from
// the unmoved run's. No evidence could tell these starts apart, yet a fall
// with several hard contacts can end centimetres to metres apart
// (docs/engine.md, "the nudge"): the spread is how far this one answer holds.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/effects.hpp"
#include "fallrecon/simulation.hpp"

namespace fallrecon::app {

struct NudgedRun {
    double dx_m = 0.0, dy_m = 0.0, dheading_rad = 0.0;  // the nudge
    std::string status;
    double end_time_s = 0.0;
    std::vector<double> distance_m;  // per segment: final COM distance from the unmoved run's
};

struct NudgeSpread {
    double position_m = 1e-9;
    double heading_rad = 1e-9;
    std::vector<std::string> segments;
    std::vector<NudgedRun> runs;
    std::vector<double> max_distance_m;  // per segment, over the valid runs (NaN when none is valid)
};

// `count` nudged runs of `trial` (sign patterns of (x, y, heading): + + +,
// - - -, + - +, - + -, then further patterns, as reconstruct's nudges:
// reconstruct::nudge_sign), in parallel, each compared with
// `reference` (the unmoved run of the same trial).
NudgeSpread nudge_spread(const CaseTrial& trial, const SimulationResult& reference, int count);

nlohmann::json nudge_spread_to_json(const NudgeSpread& spread);

}  // namespace fallrecon::app
