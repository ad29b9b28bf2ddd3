#include "simulation_nudge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "search/reconstruct/numerical_check.hpp"

namespace fallrecon::app {

NudgeSpread nudge_spread(const CaseTrial& trial, const SimulationResult& reference, int count) {
    NudgeSpread spread;
    spread.segments = reference.segment_names;
    spread.runs.resize(static_cast<std::size_t>(std::max(0, count)));
    tbb::parallel_for(0, count, [&](int k) {
        NudgedRun& run = spread.runs[static_cast<std::size_t>(k)];
        run.dx_m = reconstruct::nudge_sign(k, 0) * spread.position_m;
        run.dy_m = reconstruct::nudge_sign(k, 1) * spread.position_m;
        run.dheading_rad = reconstruct::nudge_sign(k, 2) * spread.heading_rad;
        InitialConditions initial = trial.initial;
        initial.x_m += run.dx_m;
        initial.y_m += run.dy_m;
        initial.heading_rad += run.dheading_rad;
        const SimulationResult r = simulate(trial.body, trial.scene, initial, trial.settings);
        run.status = to_string(r.status);
        run.end_time_s = r.end_time_s;
        for (std::size_t s = 0; s < reference.final_segments.size(); ++s)
            run.distance_m.push_back((r.final_segments[s].com_m - reference.final_segments[s].com_m).norm());
    });
    spread.max_distance_m.assign(spread.segments.size(), std::numeric_limits<double>::quiet_NaN());
    for (const NudgedRun& run : spread.runs) {
        if (run.status == "unstable") continue;
        for (std::size_t s = 0; s < run.distance_m.size(); ++s)
            if (std::isfinite(run.distance_m[s]))
                spread.max_distance_m[s] =
                    std::isnan(spread.max_distance_m[s]) ? run.distance_m[s] : std::max(spread.max_distance_m[s], run.distance_m[s]);
    }
    return spread;
}

nlohmann::json nudge_spread_to_json(const NudgeSpread& spread) {
    auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json runs = nlohmann::json::array();
    for (const NudgedRun& run : spread.runs) {
        nlohmann::json distance = nlohmann::json::object();
        for (std::size_t s = 0; s < run.distance_m.size(); ++s) distance[spread.segments[s]] = number(run.distance_m[s]);
        runs.push_back({{"dx_m", run.dx_m},
                        {"dy_m", run.dy_m},
                        {"dheading_rad", run.dheading_rad},
                        {"status", run.status},
                        {"end_time_s", run.end_time_s},
                        {"distance_m", distance}});
    }
    nlohmann::json max_distance = nlohmann::json::object();
    for (std::size_t s = 0; s < spread.segments.size(); ++s) max_distance[spread.segments[s]] = number(spread.max_distance_m[s]);
    return {{"format", "fallrecon-nudge"},
            {"what", "the trial again with x and y moved by position_m and the heading by heading_rad (signs per "
                     "run); distance_m: each segment's final COM from the unmoved run's (3D, m)"},
            {"position_m", spread.position_m},
            {"heading_rad", spread.heading_rad},
            {"count", spread.runs.size()},
            {"runs", runs},
            {"max_distance_m", max_distance}};
}

}  // namespace fallrecon::app
