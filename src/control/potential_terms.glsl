// docs/model.md's scalar terms, written once in the subset that C++ and GLSL 4.50 share, so
// the controller and the renderer's heat-map shader evaluate the same formulas.
// Compiled as C++ by terms.hpp (real = double) and as GLSL by the renderer (real =
// float). The includer defines `real`, `FORMATION_FN` (`inline` in C++, empty in GLSL)
// and `CLEARANCE_EPSILON` (kClearanceEpsilon, m), and provides max and pow.
// Keep it to scalars, `if`, `return` and arithmetic: no vectors, no library calls.

// beta (1/s - 1/rho0) / s^2: the magnitude of eq 0.11 and 0.14 without rho_g^sigma,
// for clearance s (m), clamped at CLEARANCE_EPSILON.
FORMATION_FN real barrier(real beta, real s, real rho0) {
  real se = max(s, CLEARANCE_EPSILON);
  return beta * (1.0 / se - 1.0 / rho0) / (se * se);
}

// Its potential, 0.5 beta (1/s - 1/rho0)^2 within rho0 and 0 beyond (eq 0.10, 0.13).
FORMATION_FN real barrier_potential(real beta, real s, real rho0) {
  if (s > rho0) return real(0);
  real se = max(s, CLEARANCE_EPSILON);
  real w = 1.0 / se - 1.0 / rho0;
  return 0.5 * beta * w * w;
}

// 0.5 k d^2 for a squared distance d2 (m^2): robot attraction (k = alpha) and the
// leader's goal attraction (k = goal_gain).
FORMATION_FN real attraction_potential(real k, real d2) {
  return 0.5 * k * d2;
}

// rho_g^sigma, the factor eq 0.13 puts on an obstacle's barrier (rho_g: the distance
// to the goal, m). sigma = 0 gives 1 even at the goal.
FORMATION_FN real goal_factor(real rho_g, real sigma) {
  if (sigma == real(0)) return real(1);
  return pow(rho_g, sigma);
}

// An obstacle's potential at clearance s and distance rho_g to the goal.
FORMATION_FN real obstacle_potential(real beta, real s, real rho0, real rho_g, real sigma) {
  return barrier_potential(beta, s, rho0) * goal_factor(rho_g, sigma);
}
