// Hertz-Mindlin contact law with tangential history, Coulomb limit and rolling friction
// (paper eqs. 2-5 as fixed by DESIGN.md), split into named normal / damping / tangential /
// rolling parts in the manner of LAMMPS GRANULAR, plus the restitution coefficient it implies.
//
// Conventions (geometry ones are in contact/contact_geometry.hpp: overlap > 0, normal n unit
// from i towards j, the force j exerts on i is along -n). Added here, once:
//  - relative_velocity     v_rel = v_i(P_c) - v_j(P_c), world frame, m/s: the velocity of i's
//                          material point at the contact point relative to j's. Both include
//                          omega x (P_c - x) for their own body.
//  - normal_velocity       v_n = n . (v_j(P_c) - v_i(P_c)) = -n . v_rel, m/s: the rate at which
//                          the gap opens, POSITIVE WHEN SEPARATING, negative on approach
//                          (v_n = -d(overlap)/dt). With this sign eq. 3 reads literally as in
//                          DESIGN.md: F_n = (4/3) E* sqrt(R*) overlap^(3/2) - 2 mu_n sqrt(m* k_n')
//                          v_n, and the damping term stiffens the contact on approach.
//  - tangential_velocity   v_t = v_rel - (v_rel . n) n, i relative to j, world frame, m/s.
//  - tangential displacement (history) xi = integral of v_t dt, world frame, m, kept per contact
//                          by the caller, always perpendicular to the current normal.
//  - normal_force          F_n >= 0 is a magnitude, N; its vector on i is -F_n n.
//  - tangential force      F_t is the vector on i, N, perpendicular to n; on j it is -F_t.
//  - relative_angular_velocity omega_rel = omega_i - omega_j, world frame, rad/s.
// All functions are pure: no allocation, no exceptions, no globals (STYLE.md).
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "contact/contact_geometry.hpp"
#include "geometry/vec.hpp"

namespace cylpack {

// One material for all particles and walls (paper Table 2; config keys material.*). SI units.
struct Material {
    double youngs_modulus = 0.0;      // E, Pa
    double poisson_ratio = 0.0;       // nu, -
    double density = 0.0;             // rho, kg/m^3
    double sliding_friction = 0.0;    // mu_s, - (eq. 4)
    double rolling_friction = 0.0;    // mu_r, - (eq. 5 as DESIGN.md writes it: M_r = mu_r F_n r_c)
    double normal_damping = 0.0;      // mu_n, damping ratio, - (eq. 3)
    double tangential_damping = 0.0;  // mu_t, damping ratio, - (eq. 4)
};

// ---------------------------------------------------------------------------------------------
// Effective values (DESIGN.md "Effective values"; paper section 2.2 and ref. [42]).

// E* = E / (2 (1 - nu^2)), Pa: 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j for one material.
CYLPACK_HD double effective_youngs_modulus(const Material& material) {
    const double nu = material.poisson_ratio;
    return material.youngs_modulus / (2.0 * (1.0 - nu * nu));
}

// G* = E / (4 (2 - nu)(1 + nu)), Pa: 1/G* = 2(2-nu_i)(1+nu_i)/E_i + (same for j), one material.
CYLPACK_HD double effective_shear_modulus(const Material& material) {
    const double nu = material.poisson_ratio;
    return material.youngs_modulus / (4.0 * (2.0 - nu) * (1.0 + nu));
}

// R* = R_i R_j / (R_i + R_j), m, from the radii of the circular end faces (paper ref. [42]).
CYLPACK_HD double effective_radius(double face_radius_i, double face_radius_j) {
    return face_radius_i * face_radius_j / (face_radius_i + face_radius_j);
}
// Against a flat wall (infinite radius): R* = R_i.
CYLPACK_HD double effective_radius_wall(double face_radius_i) {
    return face_radius_i;
}

// m* = m_i m_j / (m_i + m_j), kg (paper: 1/m_ij = 1/m_i + 1/m_j).
CYLPACK_HD double effective_mass(double mass_i, double mass_j) {
    return mass_i * mass_j / (mass_i + mass_j);
}
// Against a wall (infinite mass): m* = m_i.
CYLPACK_HD double effective_mass_wall(double mass_i) {
    return mass_i;
}

// ---------------------------------------------------------------------------------------------
// Normal part (eq. 3).

// Hertz elastic force (4/3) E* sqrt(R*) overlap^(3/2), N (paper: k_n = 4 E* sqrt(R*) / 3).
CYLPACK_HD double hertz_elastic_force(double effective_youngs, double effective_rad,
                                      double overlap) {
    if (overlap <= 0.0) return 0.0;
    return (4.0 / 3.0) * effective_youngs * std::sqrt(effective_rad) * overlap * std::sqrt(overlap);
}

// Tangent stiffness of the Hertz law, k_n' = d F_el / d overlap = 2 E* sqrt(R* overlap), N/m.
// DESIGN.md puts this (not the secant 4/3 E* sqrt(R*)) under the damping square root.
CYLPACK_HD double hertz_normal_stiffness(double effective_youngs, double effective_rad,
                                         double overlap) {
    if (overlap <= 0.0) return 0.0;
    return 2.0 * effective_youngs * std::sqrt(effective_rad * overlap);
}

// Viscous normal term -2 mu_n sqrt(m* k_n') v_n, N, along the repulsive direction; v_n > 0 means
// separating (file header), so this term adds repulsion on approach and removes it on rebound.
CYLPACK_HD double normal_damping_force(double normal_damping, double effective_m,
                                       double normal_stiffness, double normal_velocity) {
    return -2.0 * normal_damping * std::sqrt(effective_m * normal_stiffness) * normal_velocity;
}

// Normal force magnitude F_n, N (eq. 3 as DESIGN.md fixes it): elastic + damping, clipped at 0
// so that a fast-separating pair is never pulled together.
CYLPACK_HD double normal_force(double effective_youngs, double effective_rad, double effective_m,
                               double normal_damping, double overlap, double normal_velocity) {
    if (overlap <= 0.0) return 0.0;
    const double stiffness = hertz_normal_stiffness(effective_youngs, effective_rad, overlap);
    const double force =
        hertz_elastic_force(effective_youngs, effective_rad, overlap) +
        normal_damping_force(normal_damping, effective_m, stiffness, normal_velocity);
    return force > 0.0 ? force : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Tangential part (eq. 4).

// Mindlin tangential stiffness k_t = 8 G* sqrt(R* overlap), N/m (DESIGN.md).
CYLPACK_HD double mindlin_tangential_stiffness(double effective_shear, double effective_rad,
                                               double overlap) {
    if (overlap <= 0.0) return 0.0;
    return 8.0 * effective_shear * std::sqrt(effective_rad * overlap);
}

// Tangential dashpot constant 2 mu_t sqrt(m* k_t), kg/s (eq. 4).
CYLPACK_HD double tangential_damping_coefficient(double tangential_damping, double effective_m,
                                                 double tangential_stiffness) {
    return 2.0 * tangential_damping * std::sqrt(effective_m * tangential_stiffness);
}

// The stored tangential displacement brought into the current tangent plane: its normal
// component is removed and the remainder scaled back to the old length, so that a turning
// contact neither loses nor gains stored spring energy (as LAMMPS granular_model.cpp and
// LIGGGHTS tangential_model_history.h do). If xi is (numerically) parallel to the new normal
// there is no tangent direction to keep, and the history is dropped.
CYLPACK_HD Vec3 rotate_tangential_history(Vec3 tangential_displacement, Vec3 normal) {
    const double old_length = norm(tangential_displacement);
    const Vec3 projected = reject(tangential_displacement, normal);
    const double projected_length = norm(projected);
    if (projected_length <= 1e-12 * old_length || projected_length == 0.0) return Vec3{};
    return (old_length / projected_length) * projected;
}

struct TangentialParameters {
    double stiffness = 0.0;            // k_t, N/m
    double damping_coefficient = 0.0;  // 2 mu_t sqrt(m* k_t), kg/s
    double sliding_friction = 0.0;     // mu_s, -
};

struct TangentialForce {
    Vec3 force;         // on i, world, N; perpendicular to the normal
    Vec3 displacement;  // new history xi, world, m; perpendicular to the normal
    bool sliding = false;
};

// One step of the tangential spring-dashpot with Coulomb limit (eq. 4), given the history xi of
// the previous step, the current normal, the tangential velocity v_t (i relative to j, m/s),
// the step dt (s) and the current normal force F_n (N).
//  1. xi is rotated into the current tangent plane (rotate_tangential_history), then
//     xi += v_t dt (v_t projected onto the plane first, in case the caller's was not).
//  2. Trial force F = -k_t xi - c_t v_t: spring plus dashpot, because eq. 4 applies the min()
//     to their sum, so |F_t| <= mu_s F_n always holds.
//  3. Sliding (|F| > mu_s F_n): F_t = mu_s F_n F/|F|, and the history is rescaled to
//     xi = -F_t / k_t, i.e. k_t |xi| = mu_s F_n exactly: the spring alone carries the Coulomb
//     force, as in LIGGGHTS tangential_model_history.h (there the trial force is the spring
//     alone; here it includes the dashpot, see 2). When the contact sticks again the spring
//     starts from the Coulomb force instead of from an ever-growing stretch.
CYLPACK_HD TangentialForce tangential_force(Vec3 old_tangential_displacement, Vec3 normal,
                                            Vec3 tangential_velocity, double dt,
                                            double normal_force_magnitude,
                                            const TangentialParameters& parameters) {
    TangentialForce result;
    if (parameters.stiffness <= 0.0) return result;  // no overlap, no spring, no memory
    const Vec3 in_plane_velocity = reject(tangential_velocity, normal);
    const Vec3 displacement =
        rotate_tangential_history(old_tangential_displacement, normal) + dt * in_plane_velocity;
    const Vec3 trial =
        -parameters.stiffness * displacement - parameters.damping_coefficient * in_plane_velocity;
    const double coulomb_limit = parameters.sliding_friction * normal_force_magnitude;
    const double trial_magnitude = norm(trial);
    if (trial_magnitude > coulomb_limit) {
        result.force = (coulomb_limit / trial_magnitude) * trial;
        result.displacement = -(1.0 / parameters.stiffness) * result.force;
        result.sliding = true;
    } else {
        result.force = trial;
        result.displacement = displacement;
    }
    return result;
}

// ---------------------------------------------------------------------------------------------
// Rolling part (eq. 5).

// Default smoothing rate of the rolling direction, rad/s (see rolling_direction). With the
// paper's case (mu_r = 0.002, F_n up to a few hundred m g at the bed bottom, r_c ~ R ~ 5 mm,
// dt ~ 1e-5 s) one step of full rolling torque changes omega by up to ~1e-2 rad/s, so a
// sign-switching torque would make a resting particle chatter at that amplitude; below this
// rate the torque falls off linearly instead. A particle turning at 1e-2 rad/s carries a
// rotational energy about 1e-8 of m g d_p, far below any settling threshold.
inline constexpr double default_rolling_smoothing_rate = 1e-2;

// Regularised unit vector of the relative rotation, omega_rel / sqrt(|omega_rel|^2 + w_s^2),
// dimensionless: equal to omega_hat for |omega_rel| >> w_s, linear in omega_rel (a viscous
// rolling damper) for |omega_rel| << w_s, zero (never NaN) at omega_rel = 0, and smooth, so the
// torque does not flip sign every step at rest. w_s = 0 gives the bare unit vector (0 at 0).
CYLPACK_HD Vec3 rolling_direction(Vec3 relative_angular_velocity, double smoothing_rate) {
    const double magnitude_squared =
        norm_squared(relative_angular_velocity) + smoothing_rate * smoothing_rate;
    if (magnitude_squared <= 0.0) return Vec3{};
    return (1.0 / std::sqrt(magnitude_squared)) * relative_angular_velocity;
}

// Rolling-friction torque on particle i, N m (eq. 5 as DESIGN.md writes it):
// M_r,i = -mu_r F_n r_c,i omega_hat_rel, with omega_rel = omega_i - omega_j, so it opposes the
// rotation of i relative to j. Particle j receives +mu_r F_n r_c,j omega_hat_rel (call with
// its own arm and negate).
CYLPACK_HD Vec3 rolling_torque(double rolling_friction, double normal_force_magnitude,
                               double contact_arm, Vec3 relative_angular_velocity,
                               double smoothing_rate) {
    return -(rolling_friction * normal_force_magnitude * contact_arm) *
           rolling_direction(relative_angular_velocity, smoothing_rate);
}

// ---------------------------------------------------------------------------------------------
// Composition.

// The kinematic state of one body that the force law needs. World frame, SI units.
struct BodyState {
    Vec3 position;             // centre of mass, m
    Vec3 velocity;             // of the centre of mass, m/s
    Vec3 angular_velocity;     // world frame, rad/s
    double mass = 0.0;         // kg
    double face_radius = 0.0;  // radius of the end faces, m (for R*)
};

// A flat wall that may translate (it does not rotate).
struct WallState {
    Vec3 velocity;  // m/s, world
};

// What the caller keeps per contact between steps (keyed by stable particle ids).
struct ContactHistory {
    Vec3 tangential_displacement;  // xi, world, m
};

struct ContactForce {
    Vec3 force_on_i;         // world, N; the force on j is -force_on_i
    Vec3 torque_on_i;        // about x_i, world, N m: (P_c - x_i) x F_i + rolling
    Vec3 torque_on_j;        // about x_j, world, N m: (P_c - x_j) x (-F_i) + rolling (0 for a wall)
    ContactHistory history;  // to store for the next step
    double normal_force = 0.0;  // F_n >= 0, N
    Vec3 tangential_force;      // on i, world, N
    bool sliding = false;
};

// The common core once the pair has been reduced to effective values and contact-point
// kinematics. arm_i = P_c - x_i, arm_j = P_c - x_j (m); a wall passes has_body_j = false.
CYLPACK_HD ContactForce contact_force_from_kinematics(
    const ContactGeometry& geometry, Vec3 relative_velocity, Vec3 relative_angular_velocity,
    Vec3 arm_i, Vec3 arm_j, bool has_body_j, double effective_rad, double effective_m,
    const Material& material, const ContactHistory& history, double dt,
    double rolling_smoothing_rate) {
    ContactForce result;
    if (!geometry.touching || geometry.overlap <= 0.0)
        return result;  // contact over: history dropped

    const Vec3 n = geometry.normal;
    const double overlap = geometry.overlap;
    const double normal_velocity = -dot(n, relative_velocity);  // gap opening rate, + separating
    const Vec3 tangential_velocity = reject(relative_velocity, n);

    const double effective_youngs = effective_youngs_modulus(material);
    // With a force factor c (contact_geometry.hpp) the elastic force is c F(overlap) and the
    // stiffness along the normal c^2 k_n', which the damping ratio refers to.
    const double factor = geometry.force_factor;
    double fn =
        factor * hertz_elastic_force(effective_youngs, effective_rad, overlap) +
        normal_damping_force(
            material.normal_damping, effective_m,
            factor * factor * hertz_normal_stiffness(effective_youngs, effective_rad, overlap),
            normal_velocity);
    if (!(fn > 0.0)) fn = 0.0;

    TangentialParameters tangential;
    tangential.stiffness =
        mindlin_tangential_stiffness(effective_shear_modulus(material), effective_rad, overlap);
    tangential.damping_coefficient = tangential_damping_coefficient(
        material.tangential_damping, effective_m, tangential.stiffness);
    tangential.sliding_friction = material.sliding_friction;
    const TangentialForce ft = tangential_force(history.tangential_displacement, n,
                                                tangential_velocity, dt, fn, tangential);

    const Vec3 force_on_i = -fn * n + ft.force;
    result.force_on_i = force_on_i;
    result.normal_force = fn;
    result.tangential_force = ft.force;
    result.sliding = ft.sliding;
    result.history.tangential_displacement = ft.displacement;

    // Every force acts at P_c (DESIGN.md "Torques"): this is M_t and the off-centre M_n of eq. 2.
    result.torque_on_i = cross(arm_i, force_on_i) +
                         rolling_torque(material.rolling_friction, fn, norm(arm_i),
                                        relative_angular_velocity, rolling_smoothing_rate);
    if (has_body_j) {
        result.torque_on_j = cross(arm_j, -force_on_i) -
                             rolling_torque(material.rolling_friction, fn, norm(arm_j),
                                            relative_angular_velocity, rolling_smoothing_rate);
    }
    return result;
}

// Force and torques between particles i and j at one contact, for one step dt (s). geometry is
// the narrow-phase result for (i, j); history is what this function returned for the same pair
// at the previous step (zero for a new contact).
CYLPACK_HD ContactForce
contact_force(const ContactGeometry& geometry, const BodyState& body_i, const BodyState& body_j,
              const Material& material, const ContactHistory& history, double dt,
              double rolling_smoothing_rate = default_rolling_smoothing_rate) {
    const Vec3 arm_i = geometry.point - body_i.position;
    const Vec3 arm_j = geometry.point - body_j.position;
    const Vec3 velocity_i = body_i.velocity + cross(body_i.angular_velocity, arm_i);
    const Vec3 velocity_j = body_j.velocity + cross(body_j.angular_velocity, arm_j);
    return contact_force_from_kinematics(
        geometry, velocity_i - velocity_j, body_i.angular_velocity - body_j.angular_velocity, arm_i,
        arm_j, true, effective_radius(body_i.face_radius, body_j.face_radius),
        effective_mass(body_i.mass, body_j.mass), material, history, dt, rolling_smoothing_rate);
}

// Force and torque on particle i from a flat wall (R* = R_i, m* = m_i; geometry normal points
// from the particle into the wall). torque_on_j is zero.
CYLPACK_HD ContactForce
contact_force_wall(const ContactGeometry& geometry, const BodyState& body_i, const WallState& wall,
                   const Material& material, const ContactHistory& history, double dt,
                   double rolling_smoothing_rate = default_rolling_smoothing_rate) {
    const Vec3 arm_i = geometry.point - body_i.position;
    const Vec3 velocity_i = body_i.velocity + cross(body_i.angular_velocity, arm_i);
    return contact_force_from_kinematics(
        geometry, velocity_i - wall.velocity, body_i.angular_velocity, arm_i, Vec3{}, false,
        effective_radius_wall(body_i.face_radius), effective_mass_wall(body_i.mass), material,
        history, dt, rolling_smoothing_rate);
}

// ---------------------------------------------------------------------------------------------
// Restitution coefficient of a head-on collision (DESIGN.md: printed at start).
//
// Along the normal, m* d2(overlap)/dt2 = -max(0, K overlap^(3/2) + 2 mu_n sqrt(m* 1.5 K
// overlap^(1/2)) d(overlap)/dt) with K = (4/3) E* sqrt(R*), since k_n' = 1.5 K overlap^(1/2).
// Scaling overlap = v0 T x and t = T tau with T = (m*/K)^(2/5) v0^(-1/5) gives
//     x'' = -max(0, x^(3/2) + alpha x^(1/4) x'),  x(0) = 0, x'(0) = 1,  alpha = sqrt(6) mu_n,
// free of E*, R*, m* and the impact speed v0: e depends on mu_n alone (the reason Tsuji et al.
// 1992, Powder Technol. 71:239, chose a damping constant proportional to overlap^(1/4)).
// Without the clip, Antypov & Elliott (2011, EPL 94:50004) solved this equation exactly:
//     alpha = sqrt(5) (-ln e) / sqrt(pi^2 + ln^2 e), i.e. e = exp(-pi b / sqrt(1 - b^2)),
//     b = alpha / sqrt(5) = sqrt(6/5) mu_n,
// which is also what LIGGGHTS/EDEM's "-2 sqrt(5/6) beta sqrt(S_n m*)" damping encodes
// (beta = ln e / sqrt(ln^2 e + pi^2), S_n = k_n'). With the clip (our model) the rebound ends
// when the force reaches zero, before the overlap does, and e is larger; that e is computed here
// by integration.

struct DimensionlessCollision {
    double restitution = 1.0;   // e = -x'(end), -
    double contact_time = 0.0;  // tau at which x returns to 0 (free flight after the clip included)
    double max_overlap = 0.0;   // max x
};

// x'' of the scaled equation above for overlap x and rate x' = v (both scaled).
CYLPACK_HD double dimensionless_collision_acceleration(double x, double v, double alpha,
                                                       bool never_attractive) {
    if (x <= 0.0) return 0.0;
    const double force = x * std::sqrt(x) + alpha * std::sqrt(std::sqrt(x)) * v;
    return (never_attractive && force < 0.0) ? 0.0 : -force;
}

// Integrates the scaled equation above with classical RK4, fixed step tau_c0 / steps where
// tau_c0 = 3.218 is the elastic contact time. The x^(1/4) term is not smooth at x = 0, which
// lowers the observed order to about 1.25; 20000 steps give e to ~1e-6 (checked in the tests).
// never_attractive = false drops the clip (the Antypov-Elliott / LIGGGHTS case).
CYLPACK_HD DimensionlessCollision integrate_dimensionless_collision(double normal_damping,
                                                                    bool never_attractive = true,
                                                                    int steps = 20000) {
    const double alpha = std::sqrt(6.0) * normal_damping;
    const double h = 3.2180654597 / steps;
    const auto acceleration = [alpha, never_attractive](double x, double v) {
        return dimensionless_collision_acceleration(x, v, alpha, never_attractive);
    };
    DimensionlessCollision result;
    double x = 0.0, v = 1.0, tau = 0.0;
    const long max_steps = 1000L * steps;  // overdamped impacts end in O(1) tau; this only guards
    for (long k = 0; k < max_steps; ++k) {
        const double a1 = acceleration(x, v);
        const double a2 = acceleration(x + 0.5 * h * v, v + 0.5 * h * a1);
        const double a3 = acceleration(x + 0.5 * h * (v + 0.5 * h * a1), v + 0.5 * h * a2);
        const double a4 = acceleration(x + h * (v + 0.5 * h * a2), v + h * a3);
        const double x_new = x + h * (v + h * (a1 + a2 + a3) / 6.0);
        const double v_new = v + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0;
        if (x_new <= 0.0) {
            // Crossing x = 0 within this step: linear interpolation for the time; the velocity at
            // the crossing differs from v_new by O(h * acceleration), which is ~0 there.
            result.contact_time = tau + h * x / (x - x_new);
            result.restitution = -v_new;
            return result;
        }
        x = x_new;
        v = v_new;
        tau += h;
        if (x > result.max_overlap) result.max_overlap = x;
        if (never_attractive && v < 0.0 && acceleration(x, v) == 0.0) {
            // Force clipped to zero while separating: x^(5/4) + alpha x' < 0 stays true in free
            // flight, so no force acts again; the remaining overlap closes at constant speed.
            result.contact_time = tau + x / -v;
            result.restitution = -v;
            return result;
        }
    }
    result.restitution = 0.0;  // did not separate (not reached for any finite mu_n tried)
    return result;
}

// Restitution coefficient of a head-on collision under this model (clipped, eq. 3), -.
// Independent of impact speed, sizes and moduli; e(0.3) = 0.4231.
CYLPACK_HD double restitution_coefficient(double normal_damping, int steps = 20000) {
    return integrate_dimensionless_collision(normal_damping, true, steps).restitution;
}

// Restitution coefficient the same damping gives if the force may turn attractive (no clip),
// closed form of Antypov & Elliott (2011); this is the value to give LIGGGHTS (limitForce off)
// or EDEM so that their damping constant equals ours. Overdamped (b >= 1): 0.
CYLPACK_HD double restitution_coefficient_unclipped(double normal_damping) {
    const double b = std::sqrt(6.0 / 5.0) * normal_damping;
    if (b >= 1.0) return 0.0;
    return std::exp(-std::numbers::pi * b / std::sqrt(1.0 - b * b));
}

// Inverse of restitution_coefficient: the mu_n that gives restitution e in (0, 1], found by
// bisection (e decreases monotonically with mu_n) to |d mu_n| < 1e-10. NaN outside (0, 1].
// The fixed-step integrator stays converged up to mu_n ~ 64 (e ~ 5e-5), far past any real e.
CYLPACK_HD double normal_damping_for_restitution(double restitution, int steps = 20000) {
    if (!(restitution > 0.0 && restitution <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
    if (restitution == 1.0) return 0.0;
    double low = 0.0, high = 1.0;
    for (int k = 0; k < 30 && restitution_coefficient(high, steps) > restitution; ++k) {
        low = high;
        high *= 2.0;
    }
    while (high - low > 1e-10) {
        const double middle = 0.5 * (low + high);
        if (restitution_coefficient(middle, steps) > restitution)
            low = middle;
        else
            high = middle;
    }
    return 0.5 * (low + high);
}

}  // namespace cylpack
