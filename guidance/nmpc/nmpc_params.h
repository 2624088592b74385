// Parameters of the viewpoint-constrained NMPC. The defaults are the paper's
// where it gives them; the rest are chosen and justified in the README.
#pragma once

namespace evacsim::guidance {

// Admissible sets W and U. Position and heading are free; the ellipse
// constraints bound the position. The speed limits suit a small indoor
// guiding UAV that must outpace a walking person (1 m/s) without rushing.
struct UnicycleBounds {
  double v_min = 0.0;      // m/s; no reversing: the UAV faces where it flies
  double v_max = 2.0;      // m/s
  double omega_max = 1.5;  // rad/s
  double a_max = 1.5;      // m/s^2
  double alpha_max = 3.0;  // rad/s^2
};

struct NmpcParams {
  int steps = 40;                   // N: collocation intervals in the horizon
  double horizon_s = 5.0;           // the horizon spans N steps of horizon_s / N
  double beta = 4.0;                // sigmoid steepness (Eq. 2)
  double c = 4.0;                   // sigmoid offset (Eq. 2)
  double gamma = 0.95;              // T_k = 1 - gamma^k (Eq. 4)
  double viewpoint_distance = 2.0;  // r (Eq. 1), metres ahead of the human
  double control_weight = 0.1;      // g (Eq. 7a)
  // Ours (StageCostInput::personal_space): the guide keeps this far from the
  // person, a little beyond the person's 1 m stop distance; 0 turns it off.
  double personal_space = 1.3;         // m
  double personal_space_weight = 4.0;  // per m^4
  UnicycleBounds bounds;

  double step_s() const { return horizon_s / steps; }
  // Throws std::invalid_argument naming the first offending parameter.
  void Validate() const;
};

}  // namespace evacsim::guidance
