#pragma once
// fallrecon bench sweep: the wall time of a whole full-factorial sweep over a
// case's unknowns (issue 5, "Speed": the 625-run 5^4 sweep of the stairwell
// case, omega held), on one thread and on several, alternating, with the
// parallel speed-up and a check that every run gives the same trials to the
// last bit.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace fallrecon::app {

struct BenchSweepOptions {
    std::string case_file;           // "": cases/stairwell/stairwell.json
    std::vector<std::string> overrides;
    std::vector<std::string> hold;   // unknowns held at their range's midpoint
    int levels = 5;
    int repeats = 3;                 // runs per thread count
    int threads = 0;                 // the parallel runs' threads; 0: all cores
    std::string out;
    bool quiet = false;
};

CLI::App* add_bench_sweep_command(CLI::App& bench, BenchSweepOptions& options);
int run_bench_sweep(const BenchSweepOptions& options);

}  // namespace fallrecon::app
