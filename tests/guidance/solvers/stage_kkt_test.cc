// StageKkt vs the dense KKT matrix of NmpcProblem's triplets: Multiply, Solve, inertia (N 40/5/2).
#include "guidance/solvers/stage_kkt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "guidance/nmpc/nmpc_params.h"
#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_result.h"
#include "guidance/nmpc/warm_start.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using unicycle::kNx;
using unicycle::kNz;

// The Newton matrix K of StageKkt's header, in NLP order, from the triplets.
MatrixXd DenseKkt(const NmpcProblem& p, const VectorXd& hessian, const VectorXd& jacobian,
                  const VectorXd& primal, const VectorXd& row) {
  const int n = p.num_variables(), m = p.num_constraints();
  MatrixXd k = MatrixXd::Zero(n + m, n + m);
  for (size_t t = 0; t < p.hessian_rows().size(); ++t) {
    const int r = p.hessian_rows()[t], c = p.hessian_cols()[t];
    k(r, c) += hessian[t];
    if (r != c) k(c, r) += hessian[t];
  }
  for (size_t t = 0; t < p.jacobian_rows().size(); ++t) {
    const int r = n + p.jacobian_rows()[t], c = p.jacobian_cols()[t];
    k(r, c) += jacobian[t];
    k(c, r) += jacobian[t];
  }
  k.diagonal().head(n) += primal;
  k.diagonal().tail(m) += row;
  return k;
}

VectorXd Uniform(int size, double lo, double hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}

// A cold start moved off its rest state: every knot turned, moving and
// steering, so that every Hessian and Jacobian term is non-zero.
VectorXd NearColdStart(const NmpcProblem& p, const NmpcInput& in, std::mt19937& rng) {
  Iterate cold;
  cold.Resize(p);
  ColdStart(p, in.initial, &cold);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VectorXd z = cold.z;
  for (int k = 0; k <= p.steps(); ++k) {
    double* w = z.data() + NmpcProblem::KnotOffset(k);
    w[unicycle::kX] += 0.05 * k + 0.2 * u(rng);
    w[unicycle::kY] += 0.02 * k + 0.2 * u(rng);
    w[unicycle::kTheta] += 0.3 * u(rng);
    w[unicycle::kV] += 0.5 + 0.3 * u(rng);
    w[unicycle::kOmega] += 0.3 * u(rng);
    w[kNx + unicycle::kA] += 0.5 * u(rng);
    w[kNx + unicycle::kAlpha] += 0.5 * u(rng);
  }
  return z;
}

struct Counted {
  Inertia inertia;
  double smallest = 0.0;  // min |lambda| / max |lambda|
};

Counted CountSigns(const MatrixXd& k) {
  const VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(k, Eigen::EigenvaluesOnly).eigenvalues();
  const double big = lambda.cwiseAbs().maxCoeff();
  Counted c;
  c.smallest = lambda.cwiseAbs().minCoeff() / big;
  for (int i = 0; i < int(lambda.size()); ++i) {
    if (lambda[i] > 1e-12 * big) {
      ++c.inertia.positive;
    } else if (lambda[i] < -1e-12 * big) {
      ++c.inertia.negative;
    } else {
      ++c.inertia.zero;
    }
  }
  return c;
}

// How the diagonals are drawn.
enum class Diagonals {
  kConvexified,    // primal >= W's Gershgorin bound: the inertia is (n, m, 0)
  kRegularised,    // the same, with a small -delta_c on the equality rows
  kSmallPositive,  // primal in [1e-3, 1]: the inertia is what it is
  kNegative,       // primal mostly negative: the inertia is wrong
};

const char* Name(Diagonals d) {
  switch (d) {
    case Diagonals::kConvexified: return "convexified";
    case Diagonals::kRegularised: return "regularised";
    case Diagonals::kSmallPositive: return "small positive";
    case Diagonals::kNegative: return "negative";
  }
  return "?";
}

constexpr Diagonals kAllDiagonals[] = {Diagonals::kConvexified, Diagonals::kRegularised,
                                       Diagonals::kSmallPositive, Diagonals::kNegative};

struct Totals {
  int cases = 0, wrong_inertia = 0;
};

// Every switch step in `switch_steps`, every way of drawing the diagonals:
// the assembled matrix against the dense one.
void CheckHorizon(int steps, const std::vector<int>& switch_steps, std::mt19937& rng,
                  Totals* totals) {
  NmpcParams params;
  params.steps = steps;
  NmpcProblem problem(params);
  const int n = problem.num_variables(), m = problem.num_constraints();
  const int m_eq = kNx * (steps + 1);
  ASSERT_EQ(m, m_eq + 2 * steps);
  for (size_t t = 0; t < problem.hessian_rows().size(); ++t) {
    ASSERT_GE(problem.hessian_rows()[t], problem.hessian_cols()[t]) << "not the lower triangle";
  }
  StageKkt kkt(problem);  // one layout, assembled again for every case
  ASSERT_EQ(kkt.size(), n + m);

  const NmpcInput input = test_support::GenericInput();
  for (int s : switch_steps) {
    problem.SetInput(input, s);
    ASSERT_EQ(problem.switch_step(), s);
    for (Diagonals diagonals : kAllDiagonals) {
      const std::string what =
          "steps " + std::to_string(steps) + " switch " + std::to_string(s) + " " + Name(diagonals);
      const VectorXd z = NearColdStart(problem, input, rng);
      VectorXd lambda(m);
      lambda.head(m_eq) = Uniform(m_eq, -1.0, 1.0, rng);
      lambda.tail(m - m_eq) = Uniform(m - m_eq, 0.0, 1.0, rng);
      VectorXd hessian(problem.hessian_rows().size()), jacobian(problem.jacobian_rows().size());
      problem.HessianValues(z.data(), 1.0, lambda.data(), hessian.data());
      problem.JacobianValues(z.data(), jacobian.data());

      // W alone, for its Gershgorin bound.
      const MatrixXd w = DenseKkt(problem, hessian, VectorXd::Zero(jacobian.size()),
                                  VectorXd::Zero(n), VectorXd::Zero(m))
                             .topLeftCorner(n, n);
      const double gershgorin = w.cwiseAbs().rowwise().sum().maxCoeff();
      VectorXd primal, row(m);
      switch (diagonals) {
        case Diagonals::kConvexified:
        case Diagonals::kRegularised:
          primal = Uniform(n, 0.1, 5.0, rng).array() + gershgorin;
          break;
        case Diagonals::kSmallPositive: primal = Uniform(n, 1e-3, 1.0, rng); break;
        case Diagonals::kNegative: primal = Uniform(n, -gershgorin - 1.0, 0.5, rng); break;
      }
      if (diagonals == Diagonals::kRegularised || diagonals == Diagonals::kNegative) {
        row.head(m_eq).setConstant(-std::uniform_real_distribution<double>(1e-9, 1e-7)(rng));
      } else {
        row.head(m_eq).setZero();
      }
      row.tail(m - m_eq) = Uniform(m - m_eq, -1.0, -0.01, rng);

      kkt.Assemble(hessian.data(), jacobian.data(), primal.data(), row.data());
      const MatrixXd k = DenseKkt(problem, hessian, jacobian, primal, row);

      for (int r = 0; r < 2; ++r) {
        const VectorXd x = Uniform(n + m, -1.0, 1.0, rng);
        VectorXd y(n + m);
        kkt.Multiply(x, y);
        EXPECT_LE((y - k * x).norm(), 1e-13 * k.norm() * x.norm()) << what;
      }

      const Counted dense = CountSigns(k);
      ASSERT_EQ(dense.inertia.zero, 0) << what << ": the draw is singular";
      ASSERT_TRUE(kkt.Factor()) << what;
      EXPECT_EQ(kkt.inertia().positive, dense.inertia.positive) << what;
      EXPECT_EQ(kkt.inertia().negative, dense.inertia.negative) << what;
      EXPECT_EQ(kkt.inertia().zero, 0) << what;
      if (diagonals == Diagonals::kConvexified || diagonals == Diagonals::kRegularised) {
        EXPECT_EQ(kkt.inertia().positive, n) << what;
        EXPECT_EQ(kkt.inertia().negative, m) << what;
      }
      if (diagonals == Diagonals::kNegative) {
        EXPECT_LT(kkt.inertia().positive, n) << what;
      }
      if (kkt.inertia().positive != n) ++totals->wrong_inertia;

      const Eigen::PartialPivLU<MatrixXd> lu(k);
      for (int r = 0; r < 2; ++r) {
        const VectorXd rhs = Uniform(n + m, -1.0, 1.0, rng);
        const VectorXd want = lu.solve(rhs);
        VectorXd got = rhs;
        kkt.Solve(got);
        EXPECT_LE((got - want).norm(), 1e-8 * want.norm())
            << what << " (dense min |lambda| / max |lambda| " << dense.smallest << ")";
      }
      ++totals->cases;
    }
  }
}

TEST(StageKktTest, MatchesTheDenseKktMatrixOverFortySteps) {
  std::mt19937 rng(40);
  Totals totals;
  // The switch step before the first knot, inside, at the last knot, past it.
  CheckHorizon(40, {1, 2, 13, 27, 40, 41}, rng, &totals);
  EXPECT_EQ(totals.cases, 24);
  EXPECT_GE(totals.wrong_inertia, 6);
}

TEST(StageKktTest, MatchesTheDenseKktMatrixOverFiveSteps) {
  std::mt19937 rng(5);
  Totals totals;
  CheckHorizon(5, {1, 2, 3, 4, 5, 6}, rng, &totals);
  EXPECT_EQ(totals.cases, 24);
  EXPECT_GE(totals.wrong_inertia, 6);
}

// The shortest horizon NmpcParams allows.
TEST(StageKktTest, MatchesTheDenseKktMatrixOverTwoSteps) {
  std::mt19937 rng(2);
  Totals totals;
  CheckHorizon(2, {1, 2, 3}, rng, &totals);
  EXPECT_EQ(totals.cases, 12);
}

}  // namespace
}  // namespace evacsim::guidance
