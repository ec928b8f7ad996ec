// Time-step estimates for the Hertz-Mindlin model: Rayleigh time, Hertz contact time, the
// explicit-integration stability limit of a Hertz contact, a recommended step and a judgement
// of a user-given one (DESIGN.md "Time step": printed at start, overridable, refused if unstable).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "geometry/cylinder.hpp"
#include "model/hertz_mindlin.hpp"

namespace cylpack {

// Shear modulus G = E / (2 (1 + nu)), Pa (of the material, not the contact's G*).
CYLPACK_HD double shear_modulus(const Material& material) {
    return material.youngs_modulus / (2.0 * (1.0 + material.poisson_ratio));
}

// The length over which a Rayleigh wave must cross the body, m: for a cylinder the smaller of
// the radius and the half-length, so that thin disks (L/D = 0.1) and thin rods are both covered
// by their thinnest dimension.
CYLPACK_HD double smallest_feature_size(Cylinder cylinder) {
    return std::min(cylinder.radius, 0.5 * cylinder.length);
}

// Rayleigh time t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), s: the time a Rayleigh surface
// wave needs to cross a feature of size r (Li, Xu & Thornton 2005, Powder Technol. 160;
// the same expression as LIGGGHTS fix check/timestep/gran).
CYLPACK_HD double rayleigh_time(double feature_size, const Material& material) {
    return std::numbers::pi * feature_size * std::sqrt(material.density / shear_modulus(material)) /
           (0.1631 * material.poisson_ratio + 0.8766);
}

// Coefficient of the Hertz contact time: t_c = c (m*^2 / (R* E*^2 v))^(1/5) with
// c = (4/5)(5/4)^(2/5) B(2/5, 1/2) (3/4)^(2/5) = 2.86827, from integrating the energy balance
// of an undamped Hertz impact (the same as t_c = 2.94 delta_max / v in Johnson 1985, Contact
// Mechanics, sec. 11.4, with E* as in hertz_mindlin.hpp). LIGGGHTS rounds it to 2.87.
inline constexpr double hertz_contact_time_coefficient = 2.8682657;

// Duration of an undamped Hertz impact at relative normal speed v (m/s), s.
CYLPACK_HD double hertz_contact_time(double effective_m, double effective_rad,
                                     double effective_youngs, double impact_velocity) {
    return hertz_contact_time_coefficient *
           std::pow(effective_m * effective_m /
                        (effective_rad * effective_youngs * effective_youngs * impact_velocity),
                    0.2);
}

// Deepest overlap of an undamped Hertz impact at relative normal speed v (m/s), m:
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), from the energy balance
// 0.5 m* v^2 = (8/15) E* sqrt(R*) delta^(5/2). Damping makes a real impact shallower.
CYLPACK_HD double hertz_max_overlap(double effective_m, double effective_rad,
                                    double effective_youngs, double impact_velocity) {
    return std::pow(15.0 * effective_m * impact_velocity * impact_velocity /
                        (16.0 * effective_youngs * std::sqrt(effective_rad)),
                    0.4);
}

// Largest step for which a leapfrog / velocity-Verlet step of a Hertz contact stays stable at
// the deepest point of an impact at speed v: 2 / omega_max = 2 sqrt(m* / k_n'(delta_max)), s.
// It equals 0.4962 x the Hertz contact time.
CYLPACK_HD double hertz_stability_limit(double effective_m, double effective_rad,
                                        double effective_youngs, double impact_velocity) {
    const double max_overlap =
        hertz_max_overlap(effective_m, effective_rad, effective_youngs, impact_velocity);
    return 2.0 * std::sqrt(effective_m /
                           hertz_normal_stiffness(effective_youngs, effective_rad, max_overlap));
}

// Fractions, chosen from common practice:
//  - 0.2 t_R: EDEM's guidance is 20-40 % of the Rayleigh time, the low end for dense packings
//    with many simultaneous contacts (a pour ends as one); LIGGGHTS' examples check at 10-20 %.
//    The upper end was measured and refused (docs/time_step.md): at 0.4 t_R a few disks at the
//    floor of an L/D = 0.25 bed kept moving at 1-3 cm/s from t = 2.5 s to the 10 s limit, so that
//    it never settled, where the same state resumed at 0.2 t_R settled within 0.12 s.
//  - 0.1 t_H: ten steps per contact at the fastest expected impact, the value used in the
//    LIGGGHTS fix check/timestep/gran examples; the energy error of velocity Verlet on a Hertz
//    impact is then below about a per cent.
//  - unstable above 0.5 x critical, where critical = min(t_R, hertz_stability_limit): the
//    factor 0.5 allows for the stiffness of several contacts adding on one particle (omega
//    grows like sqrt(number of contacts); 0.5 covers four at once) and for damping.
inline constexpr double rayleigh_fraction = 0.2;
inline constexpr double hertz_fraction = 0.1;
inline constexpr double unstable_fraction_of_critical = 0.5;

struct TimeStepEstimate {
    double feature_size = 0.0;           // m
    double impact_velocity = 0.0;        // m/s used for the Hertz numbers
    double rayleigh_time = 0.0;          // s
    double hertz_contact_time = 0.0;     // s
    double hertz_stability_limit = 0.0;  // s
    double critical_time_step = 0.0;     // min(rayleigh_time, hertz_stability_limit), s
    double recommended_time_step = 0.0;  // min(0.2 rayleigh_time, 0.1 hertz_contact_time), s
    double wall_impact_overlap =
        0.0;  // undamped Hertz overlap against the wall at impact_velocity, m
};

// Estimates for a pair of the smallest particles (all particles of one shape: pass that shape)
// hitting each other at impact_velocity (m/s; e.g. the largest insertion speed plus sqrt(2 g H)
// for a pour from height H). Particle-particle is the binding case: against a wall m* and R*
// double, which lengthens t_H by 2^(1/5).
CYLPACK_HD TimeStepEstimate estimate_time_step(Cylinder smallest, const Material& material,
                                               double impact_velocity) {
    TimeStepEstimate estimate;
    estimate.feature_size = smallest_feature_size(smallest);
    estimate.impact_velocity = impact_velocity;
    estimate.rayleigh_time = rayleigh_time(estimate.feature_size, material);
    const double mass = material.density * volume(smallest);
    const double effective_m = effective_mass(mass, mass);
    const double effective_rad = effective_radius(smallest.radius, smallest.radius);
    const double effective_youngs = effective_youngs_modulus(material);
    estimate.hertz_contact_time =
        hertz_contact_time(effective_m, effective_rad, effective_youngs, impact_velocity);
    estimate.hertz_stability_limit =
        hertz_stability_limit(effective_m, effective_rad, effective_youngs, impact_velocity);
    estimate.critical_time_step = std::min(estimate.rayleigh_time, estimate.hertz_stability_limit);
    // Against the wall m* = m and R* = R: 2^(1/5) deeper than particle on particle.
    estimate.wall_impact_overlap =
        hertz_max_overlap(mass, smallest.radius, effective_youngs, impact_velocity);
    estimate.recommended_time_step = std::min(rayleigh_fraction * estimate.rayleigh_time,
                                              hertz_fraction * estimate.hertz_contact_time);
    return estimate;
}

enum class TimeStepVerdict { ok, inaccurate, unstable };

// The verdict and a one-line explanation with the numbers (a fixed buffer: no allocation).
struct TimeStepJudgement {
    TimeStepVerdict verdict = TimeStepVerdict::ok;
    char reason[384] = {};
};

// Judges a user-given step dt (s): unstable (to be refused) if dt <= 0, not finite, or above
// 0.5 x critical; inaccurate (to be warned about) above the recommended step; ok otherwise.
// Host only (snprintf).
inline TimeStepJudgement judge_time_step(double dt, const TimeStepEstimate& estimate) {
    TimeStepJudgement judgement;
    const double unstable_limit = unstable_fraction_of_critical * estimate.critical_time_step;
    const char* binding = estimate.rayleigh_time <= estimate.hertz_stability_limit
                              ? "Rayleigh time"
                              : "Hertz stability limit";
    if (!(dt > 0.0) || !std::isfinite(dt)) {
        judgement.verdict = TimeStepVerdict::unstable;
        std::snprintf(judgement.reason, sizeof judgement.reason,
                      "time step %.3e s is not a positive finite number", dt);
    } else if (dt > unstable_limit) {
        judgement.verdict = TimeStepVerdict::unstable;
        std::snprintf(judgement.reason, sizeof judgement.reason,
                      "time step %.3e s is unstable: it exceeds %.2f x the critical step %.3e s "
                      "set by the %s (Rayleigh time %.3e s "
                      "for feature %.3e m, Hertz stability limit %.3e s and contact time %.3e s at "
                      "%.3g m/s); "
                      "recommended %.3e s",
                      dt, unstable_fraction_of_critical, estimate.critical_time_step, binding,
                      estimate.rayleigh_time, estimate.feature_size, estimate.hertz_stability_limit,
                      estimate.hertz_contact_time, estimate.impact_velocity,
                      estimate.recommended_time_step);
    } else if (dt > estimate.recommended_time_step) {
        judgement.verdict = TimeStepVerdict::inaccurate;
        std::snprintf(judgement.reason, sizeof judgement.reason,
                      "time step %.3e s is above the recommended %.3e s (%.2f x Rayleigh time %.3e "
                      "s, %.2f x Hertz "
                      "contact time %.3e s at %.3g m/s) but below the stability bound %.3e s",
                      dt, estimate.recommended_time_step, rayleigh_fraction, estimate.rayleigh_time,
                      hertz_fraction, estimate.hertz_contact_time, estimate.impact_velocity,
                      unstable_limit);
    } else {
        std::snprintf(judgement.reason, sizeof judgement.reason,
                      "time step %.3e s is within the recommended %.3e s (%.2f x Rayleigh time "
                      "%.3e s, %.2f x Hertz "
                      "contact time %.3e s at %.3g m/s)",
                      dt, estimate.recommended_time_step, rayleigh_fraction, estimate.rayleigh_time,
                      hertz_fraction, estimate.hertz_contact_time, estimate.impact_velocity);
    }
    return judgement;
}

}  // namespace cylpack
