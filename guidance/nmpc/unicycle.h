// Second-order unicycle: state w = [x y theta v omega], control u = [a alpha],
// dw/dt = f(w, u) = [v cos(theta), v sin(theta), omega, a, alpha].
#pragma once

#include <Eigen/Core>

namespace evacsim::guidance::unicycle {

constexpr int kNx = 5;
constexpr int kNu = 2;
constexpr int kNz = kNx + kNu;  // one knot: [w; u]

enum StateIndex { kX = 0, kY, kTheta, kV, kOmega };
enum ControlIndex { kA = 0, kAlpha };

using State = Eigen::Matrix<double, kNx, 1>;
using Control = Eigen::Matrix<double, kNu, 1>;
using Knot = Eigen::Matrix<double, kNz, 1>;
using Jacobian = Eigen::Matrix<double, kNx, kNz>;
using KnotMatrix = Eigen::Matrix<double, kNz, kNz>;

State Dynamics(const Knot& z);
// d f / d [w; u].
Jacobian DynamicsJacobian(const Knot& z);
// Both, with one sine and cosine (the collocation evaluates them together at
// every knot and midpoint).
void DynamicsWithJacobian(const Knot& z, State* f, Jacobian* j);
// sum_i mu_i * d^2 f_i / d[w; u]^2. Only the (theta, v) block is non-zero.
KnotMatrix WeightedDynamicsHessian(const Knot& z, const State& mu);

// One classical RK4 step of length dt with the control linear in time from
// u0 (at the start) to u1 (at the end): the first-order hold of collocation.
State Rk4Step(const State& w, const Control& u0, const Control& u1, double dt);

}  // namespace evacsim::guidance::unicycle
