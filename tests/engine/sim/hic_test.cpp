#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/hic.hpp"

namespace fallrecon {
namespace {

TEST(Hic, SquarePulsesGiveTheClosedForm) {
    // 100 g for 10 ms (inside the 15 ms window): HIC = 0.010 * 100^2.5 = 1000.
    std::vector<double> t, a;
    for (int i = 1; i <= 100; ++i) {
        t.push_back(i * 0.001);
        a.push_back(i > 20 && i <= 30 ? 100.0 : 0.0);
    }
    EXPECT_NEAR(head_injury_criterion(0.0, t, a), 1000.0, 1e-9);
    // 50 g for 40 ms: the best window is the longest allowed, 15 ms.
    for (int i = 0; i < 100; ++i) a[i] = (i >= 20 && i < 60) ? 50.0 : 0.0;
    EXPECT_NEAR(head_injury_criterion(0.0, t, a), 0.015 * std::pow(50.0, 2.5), 1e-6);
    EXPECT_EQ(head_injury_criterion(0.0, {}, {}), 0.0);
}

// Every window's (t2 - t1) mean^2.5, the definition without shortcuts.
double hic_by_every_window(double start_s, const std::vector<double>& t, const std::vector<double>& a, double window_s) {
    std::vector<double> time{start_s}, integral{0.0};
    for (std::size_t i = 0; i < t.size(); ++i) {
        integral.push_back(integral.back() + std::abs(a[i]) * (t[i] - time.back()));
        time.push_back(t[i]);
    }
    double best = 0.0;
    for (std::size_t i = 0; i < time.size(); ++i)
        for (std::size_t j = i + 1; j < time.size() && time[j] - time[i] <= window_s + 1e-12; ++j) {
            const double dt = time[j] - time[i];
            if (dt > 0.0) best = std::max(best, dt * std::pow((integral[j] - integral[i]) / dt, 2.5));
        }
    return best;
}

TEST(Hic, SkippingWindowsClearlyBelowTheBestGivesTheSameNumberToTheBit) {
    // Resolved impacts: 0.1 ms samples, pulses of every height on a noisy
    // floor, and windows that tie to rounding (a flat top).
    std::mt19937 random(20261222);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int series = 0; series < 40; ++series) {
        std::vector<double> t, a;
        const double peak = std::pow(10.0, 3.0 * unit(random));
        const int width = 5 + static_cast<int>(300 * unit(random));
        for (int i = 1; i <= 1500; ++i) {
            t.push_back(i * 1e-4);
            const bool in_pulse = i > 400 && i <= 400 + width;
            a.push_back((series % 4 == 0 ? 0.0 : 0.5 * unit(random)) + (in_pulse ? (series % 3 == 0 ? peak : peak * unit(random)) : 0.0));
        }
        EXPECT_EQ(head_injury_criterion(0.0, t, a), hic_by_every_window(0.0, t, a, 0.015)) << "series " << series;
    }
}

}  // namespace
}  // namespace fallrecon
