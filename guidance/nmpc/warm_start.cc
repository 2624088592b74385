#include "guidance/nmpc/warm_start.h"

#include <algorithm>
#include <cmath>

namespace evacsim::guidance {

using unicycle::Control;
using unicycle::Knot;
using unicycle::kNu;
using unicycle::kNx;
using unicycle::kNz;
using unicycle::State;

void ColdStart(const NmpcProblem& problem, const State& initial, Iterate* out) {
  out->z.setZero();
  for (int k = 0; k <= problem.steps(); ++k) {
    auto w = out->z.segment<kNx>(NmpcProblem::KnotOffset(k));
    w = initial;
    if (k > 0) w[unicycle::kV] = w[unicycle::kOmega] = 0.0;
  }
  out->lambda.setZero();
  out->z_lower.setZero();
  out->z_upper.setZero();
  out->has_duals = false;
}

namespace {

// Linear interpolation of `count` blocks of `width` numbers, block i of dst
// taken at fractional block position i + shift, clamped to the last block.
void ShiftBlocks(const double* src, double* dst, int count, int width, double shift) {
  for (int i = 0; i < count; ++i) {
    const double t = std::min(i + shift, static_cast<double>(count - 1));
    const int j = std::min(static_cast<int>(t), count - 1);
    const int j1 = std::min(j + 1, count - 1);
    const double s = t - j;
    for (int c = 0; c < width; ++c) {
      dst[i * width + c] = (1.0 - s) * src[j * width + c] + s * src[j1 * width + c];
    }
  }
}

}  // namespace

void ShiftIterate(const NmpcProblem& problem, const Iterate& from, double dt, const State& initial,
                  Iterate* out) {
  const int n = problem.steps();
  const double h = problem.params().step_s();
  const double shift = dt / h;
  const double* z = from.z.data();
  for (int k = 0; k <= n; ++k) {
    const double t = k + shift;
    Knot next;
    if (t >= n) {
      // Past the horizon: fly on from the last knot holding its control.
      State w = problem.StateAt(z, n);
      const Control u = problem.ControlAt(z, n);
      w = unicycle::Rk4Step(w, u, u, (t - n) * h);
      next << w, u;
    } else {
      const int j = static_cast<int>(t);
      const double s = t - j;
      Knot z0 = Eigen::Map<const Knot>(z + NmpcProblem::KnotOffset(j));
      Knot z1 = Eigen::Map<const Knot>(z + NmpcProblem::KnotOffset(j + 1));
      // Cubic Hermite on the states with the dynamics as end slopes, the
      // interpolant the collocation itself assumes.
      const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
      const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
      next.head<kNx>() = h00 * z0.head<kNx>() + h10 * h * unicycle::Dynamics(z0) +
                         h01 * z1.head<kNx>() + h11 * h * unicycle::Dynamics(z1);
      next.tail<kNu>() = (1 - s) * z0.tail<kNu>() + s * z1.tail<kNu>();
    }
    out->z.segment<kNz>(NmpcProblem::KnotOffset(k)) = next;
  }
  out->z.head<kNx>() = initial;
  // The bounds must hold in a warm start.
  const UnicycleBounds& b = problem.params().bounds;
  for (int k = 0; k <= n; ++k) {
    double* w = out->z.data() + NmpcProblem::KnotOffset(k);
    if (k > 0) {
      w[unicycle::kV] = std::clamp(w[unicycle::kV], b.v_min, b.v_max);
      w[unicycle::kOmega] = std::clamp(w[unicycle::kOmega], -b.omega_max, b.omega_max);
    }
    w[kNx + unicycle::kA] = std::clamp(w[kNx + unicycle::kA], -b.a_max, b.a_max);
    w[kNx + unicycle::kAlpha] = std::clamp(w[kNx + unicycle::kAlpha], -b.alpha_max, b.alpha_max);
  }

  out->has_duals = from.has_duals;
  if (!from.has_duals) return;
  // Equality rows: N + 1 blocks of 5 (the initial condition, then the defect
  // of each interval). Ellipse rows: N knots, then N midpoints.
  ShiftBlocks(from.lambda.data(), out->lambda.data(), n + 1, kNx, shift);
  const int knot_rows = problem.KnotEllipseRow(1);
  ShiftBlocks(from.lambda.data() + knot_rows, out->lambda.data() + knot_rows, n, 1, shift);
  const int mid_rows = problem.MidpointEllipseRow(0);
  ShiftBlocks(from.lambda.data() + mid_rows, out->lambda.data() + mid_rows, n, 1, shift);
  ShiftBlocks(from.z_lower.data(), out->z_lower.data(), n + 1, kNz, shift);
  ShiftBlocks(from.z_upper.data(), out->z_upper.data(), n + 1, kNz, shift);
}

}  // namespace evacsim::guidance
