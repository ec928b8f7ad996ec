// Local non-viscous damping (Cundall & Strack 1979; P. A. Cundall, "Distinct element models of
// rock and soil structure", in Analytical and Computational Methods in Engineering Rock
// Mechanics, 1987): each component of a body's unbalanced force (or torque) is reduced by a
// fraction alpha of its magnitude against the sign of the matching velocity component,
//   F_k <- F_k - alpha |F_k| sign(v_k),
// as PFC's local damping and Yade's NewtonIntegrator(damping=...) apply it.
//
// Why cylpack has it: a poured bed ends in its lowest elastic mode, the whole column breathing
// vertically (a quarter wave, 14 Hz for a bed as deep as the default's), which the contact
// dashpots damp at only 2.5 % of critical, so that without it waiting for that mode to die out is
// most of a pour's steps and wall time (docs/settling.md). The term vanishes where
// the body is at rest or its force balanced, so it does not move a static equilibrium; the
// engine applies it only once the bed has formed (Simulation, settling.damping_onset).
//
// On a linear spring (F = -k x) it softens the spring by (1 - alpha) while the body moves
// towards equilibrium and stiffens it by (1 + alpha) while it moves away, so each half swing
// shrinks the amplitude by sqrt((1 - alpha) / (1 + alpha)) (tests/local_damping_test.cpp).
#pragma once

#include "geometry/vec.hpp"

namespace cylpack {

// One component: f - alpha |f| sign(v), with sign(0) = 0.
CYLPACK_HD double locally_damped(double force, double velocity, double alpha) {
    const double magnitude = alpha * (force < 0.0 ? -force : force);
    return velocity > 0.0 ? force - magnitude : velocity < 0.0 ? force + magnitude : force;
}

// Force and velocity (or torque and angular velocity) component by component, in the frame
// both are given in (the engine uses the world frame).
CYLPACK_HD Vec3 locally_damped(Vec3 force, Vec3 velocity, double alpha) {
    return {locally_damped(force.x, velocity.x, alpha), locally_damped(force.y, velocity.y, alpha),
            locally_damped(force.z, velocity.z, alpha)};
}

}  // namespace cylpack
