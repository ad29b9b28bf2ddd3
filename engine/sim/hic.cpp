#include "sim/hic.hpp"

#include <algorithm>
#include <cmath>

namespace fallrecon {

double head_injury_criterion(double start_s, const std::vector<double>& t_s, const std::vector<double>& a_g,
                             double window_s) {
    const std::size_t n = std::min(t_s.size(), a_g.size());
    std::vector<double> time(n + 1), integral(n + 1);
    time[0] = start_s;
    integral[0] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        time[i + 1] = t_s[i];
        integral[i + 1] = integral[i] + std::abs(a_g[i]) * (t_s[i] - time[i]);
    }
    double best = 0.0;
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = a + 1; b <= n && time[b] - time[a] <= window_s + 1e-12; ++b) {
            const double dt = time[b] - time[a];
            if (dt <= 0.0) continue;
            const double mean = (integral[b] - integral[a]) / dt;
            // pow is most of this loop's cost, and a resolved fall has ~100
            // samples per 15 ms window. mean^2 sqrt(mean) is within a few
            // ulp of pow(mean, 2.5), so a window it puts clearly below the
            // best cannot be the best, and pow is taken only for the rest:
            // the same value as taking it for every window.
            const double estimate = dt * (mean * mean * std::sqrt(mean));
            if (!(estimate >= best * (1.0 - 1e-12))) continue;
            best = std::max(best, dt * std::pow(mean, 2.5));
        }
    }
    return best;
}

}  // namespace fallrecon
