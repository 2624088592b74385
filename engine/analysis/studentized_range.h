// The studentized range distribution: Q = (max - min of k standard normals) / s,
// with df s^2 ~ chi^2(df) independent of them. Tukey's HSD takes its p-values
// and critical values from it; no Debian library has it, so it is computed here
// by quadrature (see the .cc for the method).
#pragma once

namespace evacsim::engine {

// P(Q <= q) for k >= 2 groups and df >= 1 (any real df; +infinity gives the range
// of k standard normals). 0 for q <= 0. Absolute error below 1e-12.
// Throws std::invalid_argument naming the bad argument (k < 2, df < 1, NaN).
double StudentizedRangeCdf(double q, int k, double df);

// P(Q > q), computed directly rather than as 1 - CDF, so that small p-values
// keep their relative accuracy (better than 1e-10 where checked, down to p = 1e-98).
double StudentizedRangeSf(double q, int k, double df);

// The q with P(Q <= q) = p, by root-finding on the CDF (or on the SF for p > 1/2);
// relative error about 1e-10. 0 for p = 0 and +infinity for p = 1. Throws
// std::invalid_argument as the CDF does, and for p outside [0, 1].
double StudentizedRangeQuantile(double p, int k, double df);

}  // namespace evacsim::engine
