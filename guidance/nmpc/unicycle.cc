#include "guidance/nmpc/unicycle.h"

#include <cmath>

namespace evacsim::guidance::unicycle {

namespace {

State DynamicsOf(const Knot& z, double c, double s) {
  State f;
  f << z[kV] * c, z[kV] * s, z[kOmega], z[kNx + kA], z[kNx + kAlpha];
  return f;
}

Jacobian JacobianOf(const Knot& z, double c, double s) {
  const double v = z[kV];
  Jacobian j = Jacobian::Zero();
  j(kX, kTheta) = -v * s;
  j(kX, kV) = c;
  j(kY, kTheta) = v * c;
  j(kY, kV) = s;
  j(kTheta, kOmega) = 1.0;
  j(kV, kNx + kA) = 1.0;
  j(kOmega, kNx + kAlpha) = 1.0;
  return j;
}

}  // namespace

State Dynamics(const Knot& z) {
  return DynamicsOf(z, std::cos(z[kTheta]), std::sin(z[kTheta]));
}

Jacobian DynamicsJacobian(const Knot& z) {
  return JacobianOf(z, std::cos(z[kTheta]), std::sin(z[kTheta]));
}

void DynamicsWithJacobian(const Knot& z, State* f, Jacobian* j) {
  const double c = std::cos(z[kTheta]), s = std::sin(z[kTheta]);
  *f = DynamicsOf(z, c, s);
  *j = JacobianOf(z, c, s);
}

KnotMatrix WeightedDynamicsHessian(const Knot& z, const State& mu) {
  const double c = std::cos(z[kTheta]), s = std::sin(z[kTheta]), v = z[kV];
  KnotMatrix h = KnotMatrix::Zero();
  h(kTheta, kTheta) = -v * (mu[kX] * c + mu[kY] * s);
  h(kTheta, kV) = h(kV, kTheta) = -mu[kX] * s + mu[kY] * c;
  return h;
}

State Rk4Step(const State& w, const Control& u0, const Control& u1, double dt) {
  auto f = [](const State& x, const Control& u) {
    Knot z;
    z << x, u;
    return Dynamics(z);
  };
  const Control um = 0.5 * (u0 + u1);
  const State k1 = f(w, u0);
  const State k2 = f(w + 0.5 * dt * k1, um);
  const State k3 = f(w + 0.5 * dt * k2, um);
  const State k4 = f(w + dt * k3, u1);
  return w + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace evacsim::guidance::unicycle
