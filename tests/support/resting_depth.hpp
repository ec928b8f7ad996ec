// The depth at which a cylinder lying on a face or band rests on the floor, for each contact law:
// the point Hertz law (material.flat_smoothing = 0) and the energy-consistent contact's fixed point
// (kappa > 0, contact/smoothed_contact.hpp), derived independently of the engine's code.
#pragma once

namespace cylpack::testing_support {

// Point law: m g = (4/3) E* sqrt(R*) delta^(3/2) with R* = R (DESIGN.md).
double point_law_resting_depth(double weight, double e_star, double radius);

// At rest face down (band down) the floor contact sits on the dome's top (barrel's middle): with
// eps = kappa D / w (w = 2R for the face, L for the band) the smoothed body reaches
// w tan(eps / 2) / 2 beyond the cylinder there, and the extent grows with D at the rate
// s = kappa / (2 (1 + cos eps)), so D = delta + (w / 2) tan(eps / 2) with collide's depth delta,
// and the weight balances c F(D) with c = 1 / (1 - s). Returns delta, the cylinder's own depth
// below the floor (the centre's height is half the length, or the radius, less it); kappa = 0
// gives the point law's.
double resting_depth_of_the_cylinder(double weight, double e_star, double radius, double kappa,
                                     double width);

}  // namespace cylpack::testing_support
