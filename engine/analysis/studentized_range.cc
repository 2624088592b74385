// Method (as in Copenhaver & Holland 1988, written anew): the range R of k
// standard normals has
//   P(R <= w) = k * Int phi(z) [Phi(z) - Phi(z - w)]^(k-1) dz,
// and Q = R / s, so P(Q <= q) = Int f_df(s) P(R <= q s) ds with f_df the density
// of s = sqrt(chi^2_df / df). Both integrals are adaptive Gauss-Kronrod over
// panels cut where the integrands change: the chi peak (width 1/sqrt(2 df), so
// narrow for large df) and the places where P(R <= q s) rises.
#include "engine/analysis/studentized_range.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/log1p.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace evacsim::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// phi(z) < 1e-16 beyond it, so the range integrands vanish there.
constexpr double kZLimit = 8.5;
// The chi kernel has fallen by e^-42 (about 6e-19) at the ends of the outer range.
constexpr double kKernelDrop = 42;

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}
double NormalSf(double x) {
  return 0.5 * std::erfc(x / std::sqrt(2.0));
}
double NormalPdf(double x) {
  return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
}

// Integral of f over [a, b] to within max(abs_tol, rel_tol * |result|), bisecting
// where the Gauss-Kronrod error estimate is larger.
template <class F>
double Adaptive(const F& f, double a, double b, double abs_tol, double rel_tol, int depth) {
  // Boost 1.74 reports the error on [-1, 1] whatever [a, b] is, so map to [-1, 1] here.
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double error = 0;
  const double r =
      half * boost::math::quadrature::gauss_kronrod<double, 31>::integrate(
                 [&](double x) { return f(mid + half * x); }, -1.0, 1.0, 0, 0.0, &error);
  if (depth == 0 || half * error <= std::max(abs_tol, rel_tol * std::abs(r))) return r;
  return Adaptive(f, a, mid, abs_tol / 2, rel_tol, depth - 1) +
         Adaptive(f, mid, b, abs_tol / 2, rel_tol, depth - 1);
}

// The sum of the adaptive integrals over the panels between consecutive cuts.
template <class F>
double OverPanels(const F& f, std::vector<double> cuts, double abs_tol, double rel_tol) {
  std::sort(cuts.begin(), cuts.end());
  double sum = 0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i + 1] > cuts[i]) sum += Adaptive(f, cuts[i], cuts[i + 1], abs_tol, rel_tol, 12);
  }
  return sum;
}

// Cuts from a to b, at most `step` apart.
std::vector<double> EvenCuts(double a, double b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step)));
  std::vector<double> cuts;
  for (int i = 0; i <= n; ++i) cuts.push_back(a + (b - a) * i / n);
  return cuts;
}

struct Tails {
  double lower;  // P(R <= w)
  double upper;  // P(R > w)
};

// The range distribution of k standard normals. The smaller tail is integrated
// directly and the other is its complement, so both keep their accuracy; `split`
// is about the median of R.
Tails RangeTails(double w, int k, double split) {
  if (!(w > 0)) return {0, 1};
  if (w == kInf) return {1, 0};
  const double m = k - 1;
  if (w < split) {
    const auto integrand = [&](double z) {
      // Phi(z) - Phi(z - w) from whichever tails are small, to keep its digits.
      const double d = z > w / 2 ? NormalSf(z - w) - NormalSf(z) : NormalCdf(z) - NormalCdf(z - w);
      return k * NormalPdf(z) * std::pow(d, m);
    };
    const double p = OverPanels(integrand, EvenCuts(-kZLimit, kZLimit, 2), 1e-19, 1e-12);
    return {p, 1 - p};
  }
  // 1 = k Int phi Phi^(k-1), so P(R > w) = k Int phi [Phi^(k-1) - (Phi(z) - Phi(z-w))^(k-1)],
  // and the bracket is Phi^(k-1) (1 - (1 - r)^(k-1)) with r = Phi(z-w) / Phi(z).
  const auto integrand = [&](double z) {
    const double phi_z = NormalCdf(z);
    const double r = NormalCdf(z - w) / phi_z;
    return k * std::exp(-0.5 * z * z + m * std::log(phi_z)) / std::sqrt(2 * M_PI) *
           -std::expm1(m * std::log1p(-r));
  };
  // The integrand is below k^2 phi(z) Phi(z - w) <= k^2 e^(-w^2/4) e^(-(z - w/2)^2), while
  // P(R > w) >= e^(-w^2/4) / w, so it is negligible beyond kZLimit of w / 2.
  const double lo = std::max(-kZLimit, w / 2 - kZLimit);
  const double q = OverPanels(integrand, EvenCuts(lo, w / 2 + kZLimit, 2), 1e-19, 1e-12);
  return {1 - q, q};
}

// The density of x, where s = sqrt(chi^2_df / df) = 1 + sigma x and sigma = 1 / sqrt(2 df)
// is the width of the chi peak. In x, rather than in s (quantized at 1e-16 near 1), the
// integrand stays smooth however large df is. Boost's chi-squared pdf is noisy at the
// 1e-11 level for large df, which stalls adaptive quadrature, so for large df the
// density is written about s = 1: with a = df / 2 and u = s^2 - 1,
//   log f(s) = log(2 sqrt(a / 2 pi) / s) - stirling(a) + a (log(1 + u) - u).
double ChiDensity(double x, double sigma, double df) {
  const double a = df / 2;
  const double s = 1 + sigma * x;
  if (a < 100) {
    return sigma * std::exp(std::log(2.0) + a * std::log(a) - std::lgamma(a) +
                            (df - 1) * std::log1p(sigma * x) - a * s * s);
  }
  const double stirling = 1 / (12 * a) - 1 / (360 * a * a * a) + 1 / (1260 * std::pow(a, 5));
  const double u = sigma * x * (2 + sigma * x);
  return std::exp(a * boost::math::log1pmx(u) - stirling) / (std::sqrt(2 * M_PI) * s);
}

// About the median of the range of k standard normals: twice the median of their maximum.
double RangeMedian(int k) {
  return 2 * boost::math::quantile(boost::math::normal(), std::pow(0.5, 1.0 / k));
}

// Int f_df(s) P(R <= q s) ds (upper = false) or Int f_df(s) P(R > q s) ds (upper = true).
double Mixture(double q, int k, double df, bool upper) {
  const double split = RangeMedian(k);
  const auto tail = [&](double w) {
    const Tails t = RangeTails(w, k, split);
    return upper ? t.upper : t.lower;
  };
  if (df == kInf) return tail(q);
  // In x (see ChiDensity) the kernel (df - 1) log s - df s^2 / 2 has its mode at
  // x_mode and curvature at most -1/2, so it has fallen by kKernelDrop within
  // `reach` of x_mode on either side.
  const double sigma = 1 / std::sqrt(2 * df);
  const double x_mode = -1 / (df * sigma * (1 + std::sqrt(1 - 1 / df)));  // s = sqrt(1 - 1/df)
  const double reach = 2 * std::sqrt(kKernelDrop);
  // P(R > q s) falls fast in s, so for a large q the upper tail's mass lies left of
  // the chi peak, where the kernel has fallen further: that tail starts at s = 0.
  const double lo = upper ? -1 / sigma : std::max(-1 / sigma, x_mode - reach);  // s >= 0
  const double hi = x_mode + reach;
  std::vector<double> cuts = {lo, hi};
  for (int j = -12; j <= 12; j += 2) cuts.push_back(x_mode + j);
  for (int w = 1; w <= 16; ++w) cuts.push_back((w / q - 1) / sigma);  // where P(R <= q s) moves
  cuts.erase(std::remove_if(cuts.begin(), cuts.end(), [&](double x) { return x < lo || x > hi; }),
             cuts.end());
  const auto integrand = [&](double x) {
    const double density = ChiDensity(x, sigma, df);
    return density == 0 ? 0.0 : density * tail(q * (1 + sigma * x));
  };
  return std::min(1.0, OverPanels(integrand, cuts, 1e-18, 1e-10));
}

void CheckArguments(double q, int k, double df) {
  if (k < 2) {
    throw std::invalid_argument(
        "studentized range: k (the number of groups) must be at least 2 (got " + std::to_string(k) +
        ")");
  }
  if (!(df >= 1)) {
    throw std::invalid_argument("studentized range: df must be at least 1 (got " +
                                std::to_string(df) + ")");
  }
  if (std::isnan(q)) throw std::invalid_argument("studentized range: q is NaN");
}

}  // namespace

double StudentizedRangeCdf(double q, int k, double df) {
  CheckArguments(q, k, df);
  if (!(q > 0)) return 0;
  if (q == kInf) return 1;
  return Mixture(q, k, df, false);
}

double StudentizedRangeSf(double q, int k, double df) {
  CheckArguments(q, k, df);
  if (!(q > 0)) return 1;
  if (q == kInf) return 0;
  return Mixture(q, k, df, true);
}

double StudentizedRangeQuantile(double p, int k, double df) {
  if (!(p >= 0 && p <= 1)) {
    throw std::invalid_argument("studentized range quantile: p must be in [0, 1] (got " +
                                std::to_string(p) + ")");
  }
  CheckArguments(0, k, df);
  if (p == 0) return 0;
  if (p == 1) return kInf;
  // Brackets from Student's t: one pair gives the k = 2 quantile, a lower bound;
  // Bonferroni over the k(k-1)/2 pairs gives an upper bound.
  const double alpha = 1 - p;
  const double pairs = 0.5 * k * (k - 1);
  const auto t_upper = [&](double tail) {
    return df == kInf
               ? boost::math::quantile(boost::math::complement(boost::math::normal(), tail))
               : boost::math::quantile(boost::math::complement(boost::math::students_t(df), tail));
  };
  const double a = std::sqrt(2.0) * t_upper(alpha / 2);
  if (k == 2) return a;
  const double b = std::sqrt(2.0) * t_upper(alpha / (2 * pairs));
  const auto f = [&](double q) {
    return p > 0.5 ? alpha - StudentizedRangeSf(q, k, df) : StudentizedRangeCdf(q, k, df) - p;
  };
  const double fa = f(a), fb = f(b);
  if (fa >= 0) return a;
  if (fb <= 0) return b;
  boost::uintmax_t iterations = 60;
  const auto root = boost::math::tools::toms748_solve(
      f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(36), iterations);
  return 0.5 * (root.first + root.second);
}

}  // namespace evacsim::engine
