#pragma once
// The statistics the diagnosis names a cause with (docs/diagnose.md):
// an F-test of a candidate's held-out chi-square gain against the noise left
// in its held-out residuals, and Vuong's test of whether two candidates fit
// the held-out data equally well.

#include <vector>

namespace fallrecon::diagnose {

// Regularised incomplete beta function I_x(a, b), 0 <= x <= 1.
double incomplete_beta(double a, double b, double x);

// Upper tail P(F > f) of Fisher's F distribution with (d1, d2) degrees of freedom.
double f_upper_tail(double f, double d1, double d2);

// Two-sided normal tail P(|Z| > |z|).
double normal_two_sided(double z);

// Serially correlated residuals are fewer independent samples: with lag-1
// autocorrelation rho of what is left (an AR(1) reading), n samples weigh
// as n / v, v = (1 + rho) / (1 - rho), and a sum of them varies v times as
// much as for white noise. White noise gives v about 1, a smooth misfit
// (rho near 1) a large v. The naming uses the test on independent samples;
// the corrected one is reported beside it, as a caution: on seed 001's
// polynomial angle histories (34 held-out samples, rho 0.978) it gives
// p 0.45 where the independent test gives p 0, and on the 2 s stairwell
// fall (rho 0.37-0.88) it changes no decision (measured; docs/diagnose.md).
double variance_inflation(double rho);

struct FTest {
    double f = 0.0;        // (gain / k) / max(1, chi2_candidate / n)
    double p_value = 1.0;  // P(F(k, n - k) > f)
    double autocorrelation = 0.0;        // rho of the candidate's held-out residuals
    double variance_inflation = 1.0;     // v
    double effective_samples = 0.0;      // n / v
    double p_value_autocorrelated = 1.0; // P(F(k, n / v - k) > f / v)
};

// gain = chi2_baseline - chi2_candidate on the held-out samples, k the
// candidate's extra parameters, n the held-out samples, rho the lag-1
// autocorrelation of the candidate's held-out residuals. A gain <= 0 gives p = 1.
FTest held_out_f_test(double gain, int k, double chi2_candidate, int n, double rho = 0.0);

// Upper quantile of the chi-square distribution with one degree of freedom: P(X > q) = p.
double chi2_1_quantile(double p);

// Two candidates fit the held-out data alike when the difference of their
// held-out chi2, in units of the better one's chi2 per held-out sample (the
// noise left, from the data), is below the chi2(1) quantile at 1 - alpha:
// less than one fitted parameter's worth of noise tells them apart.
struct TieTest {
    double scaled_difference = 0.0;  // |chi2_a - chi2_b| / (min(chi2_a, chi2_b) / n)
    double threshold = 0.0;
    bool tied = false;
};
TieTest tie_test(double chi2_a, double chi2_b, int n, double alpha);

struct VuongTest {
    double z = 0.0;        // sum(d) / (sqrt(n) sd(d)), d_i = r_a,i^2 - r_b,i^2
    double p_value = 1.0;  // two-sided
};

// Per-sample squared normalised residuals of two candidates on the same held-out samples.
VuongTest vuong_test(const std::vector<double>& r2_a, const std::vector<double>& r2_b);

}  // namespace fallrecon::diagnose
