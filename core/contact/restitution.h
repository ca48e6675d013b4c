// Normal damping from a coefficient of restitution.
#pragma once

namespace caldem {

// Damping ratio of a linear spring-dashpot whose restitution is e:
// zeta = -ln e / sqrt(ln^2 e + pi^2); ge2022 eq. 8 writes the same dashpot as
// beta = sqrt(4 m k / (1 + (pi / ln e)^2)) = 2 zeta sqrt(m k).
double linear_damping_ratio(double restitution);

// Damping prefactor eta for Hertz contacts with the dashpot of Tsuji et al.
// (1992), F_d = -eta sqrt(m* k_n) v_n with the tangent stiffness
// k_n = 2 E* sqrt(R* delta). With this form the restitution depends on eta only,
// not on the impact speed (Antypov and Elliott 2011). EDEM's closed form,
// eta = 2 sqrt(5/6) zeta, is an approximation; caldem instead solves the
// dimensionless impact  X'' = -X^(3/2) - sqrt(3/2) eta X^(1/4) X',  X(0) = 0,
// X'(0) = 1, with the force clipped at zero (no tension), and inverts
// e(eta) by bisection, so the rebound has the restitution the user set.
double hertz_damping_prefactor(double restitution);

// Restitution that the dimensionless impact above gives for a prefactor eta.
double hertz_restitution_for_prefactor(double eta);

}  // namespace caldem
