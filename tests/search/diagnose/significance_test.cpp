// The statistics the diagnosis names a cause with, against values known in
// closed form.

#include <cmath>

#include <gtest/gtest.h>

#include "search/diagnose/significance.hpp"

namespace fallrecon::diagnose {
namespace {

TEST(Significance, IncompleteBetaMatchesClosedForms) {
    // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b.
    EXPECT_NEAR(incomplete_beta(1, 1, 0.3), 0.3, 1e-12);
    EXPECT_NEAR(incomplete_beta(2.5, 1, 0.4), std::pow(0.4, 2.5), 1e-12);
    EXPECT_NEAR(incomplete_beta(1, 3, 0.2), 1 - std::pow(0.8, 3), 1e-12);
    EXPECT_NEAR(incomplete_beta(4, 7, 0.35) + incomplete_beta(7, 4, 0.65), 1.0, 1e-12);
}

TEST(Significance, FTailMatchesTheExponentialLimit) {
    // F(2, d2) with d2 -> infinity: 2F ~ chi2(2), so P(F > f) -> exp(-f).
    EXPECT_NEAR(f_upper_tail(3.0, 2, 1e7), std::exp(-3.0), 1e-5);
    // F(1, d2) with d2 -> infinity: P(F > z^2) -> P(|Z| > z).
    EXPECT_NEAR(f_upper_tail(1.96 * 1.96, 1, 1e7), 0.05, 1e-4);
    EXPECT_DOUBLE_EQ(f_upper_tail(0.0, 3, 100), 1.0);
}

TEST(Significance, HeldOutFTestIsOneWithoutGain) {
    EXPECT_DOUBLE_EQ(held_out_f_test(-5.0, 2, 1000.0, 1000).p_value, 1.0);
    const FTest t = held_out_f_test(40.0, 2, 1000.0, 1000);  // F = 20
    EXPECT_NEAR(t.f, 20.0, 1e-12);
    EXPECT_LT(t.p_value, 1e-8);
    EXPECT_GT(t.p_value, 0.0);
    // Held-out residuals far inside their sigma do not shrink the denominator below the noise's.
    EXPECT_NEAR(held_out_f_test(40.0, 2, 1.0, 1000).f, 20.0, 1e-12);
}

TEST(Significance, AutocorrelatedResidualsWeighAsFewerSamples) {
    EXPECT_DOUBLE_EQ(variance_inflation(0.0), 1.0);
    EXPECT_DOUBLE_EQ(variance_inflation(0.5), 3.0);
    EXPECT_DOUBLE_EQ(variance_inflation(-0.3), 1.0);  // anticorrelation is not credited
    EXPECT_NEAR(variance_inflation(1.0), 1999.0, 1e-9);  // clamped at rho 0.999
    const FTest white = held_out_f_test(40.0, 2, 1000.0, 1000, 0.0);
    EXPECT_DOUBLE_EQ(white.p_value_autocorrelated, white.p_value);
    EXPECT_DOUBLE_EQ(white.effective_samples, 1000.0);
    // rho 0.9: v = 19, 1000 samples weigh as 52.6 and F = 20 reads as 1.05.
    const FTest smooth = held_out_f_test(40.0, 2, 1000.0, 1000, 0.9);
    EXPECT_DOUBLE_EQ(smooth.p_value, white.p_value);  // the naming's test is unchanged
    EXPECT_NEAR(smooth.effective_samples, 1000.0 / 19.0, 1e-9);
    EXPECT_NEAR(smooth.p_value_autocorrelated, f_upper_tail(20.0 / 19.0, 2, 1000.0 / 19.0 - 2), 1e-12);
    EXPECT_GT(smooth.p_value_autocorrelated, 0.3);
}

TEST(Significance, Chi2QuantileAndTie) {
    EXPECT_NEAR(chi2_1_quantile(0.05), 1.959964 * 1.959964, 1e-4);
    EXPECT_NEAR(chi2_1_quantile(0.01), 6.6349, 1e-3);
    EXPECT_TRUE(tie_test(1000.0, 1003.0, 1000, 0.01).tied);    // 3 noise units apart
    EXPECT_FALSE(tie_test(1000.0, 1010.0, 1000, 0.01).tied);   // 10
}

TEST(Significance, VuongSeesAConsistentDifference) {
    std::vector<double> a, b;
    for (int i = 0; i < 400; ++i) {
        a.push_back(1.0 + 0.5 * std::sin(i));
        b.push_back(a.back() + 0.2 + 0.1 * std::cos(3.0 * i));
    }
    const VuongTest v = vuong_test(a, b);
    EXPECT_LT(v.z, -10.0);  // a fits better
    EXPECT_LT(v.p_value, 1e-10);
    EXPECT_DOUBLE_EQ(vuong_test(a, a).p_value, 1.0);
}

}  // namespace
}  // namespace fallrecon::diagnose
