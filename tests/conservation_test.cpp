// Physics safety net of the whole step loop: a colliding cluster conserves linear and angular
// momentum to round-off (rolling friction, by design, does not conserve the angular one), and
// oblique band-band impacts of crossed rods obey Coulomb's law in gross sliding and leave it at
// the incidence the Maw-Barber-Fawcett analysis of the Hertz-Mindlin law predicts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"
#include "model/time_step.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double unit_roundoff = 0.5 * std::numeric_limits<double>::epsilon();  // 2^-53

// The paper's material (Table 2) in free space: no gravity, no floor, no local damping (it
// damps each body on its own, so it conserves nothing), one thread, a periodic box of 0.4 m
// whose boundaries lie 0.2 m (20 d_p) from everything the tests move.
SimulationSettings free_space_settings() {
    const Config config;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.gravity = {};
    settings.floor = false;
    settings.local_damping = 0.0;
    settings.threads = 1;
    settings.box.low = {0.0, 0.0, 0.0};
    settings.box.high = {0.4, 0.4, 0.4};
    return settings;
}

constexpr Vec3 box_centre{0.2, 0.2, 0.2};

// ---- Momentum of a colliding cluster --------------------------------------------------------
// Every contact force acts on i and, reversed, on j at one shared contact point (DESIGN.md
// "Torques"), so the pair's forces cancel and so do their moments about any fixed point O:
// (x_i - O) x F + (P - x_i) x F - (x_j - O) x F - (P - x_j) x F = 0. Velocity Verlet kicks
// every body with the forces of one instant and drifts x by dt v, which leaves (x - O) x m v
// unchanged; NO_SQUISH keeps the world-frame spin L (the engine's angular_momenta()) fixed
// between kicks. So P = sum m v and L_O = sum (x - O) x m v + L_spin are conserved by the
// scheme itself, exactly but for rounding, whatever the contact point, the dashpots and the
// Coulomb cap, as long as the two bodies share the point.

struct ClusterMomenta {
    Vec3 linear;           // sum m v, kg m/s
    Vec3 angular;          // sum (x - O) x m v + L_spin about the fixed point O, kg m^2/s
    double linear_scale;   // sum m |v|, kg m/s
    double angular_scale;  // sum |x - O| m |v| + |L_spin|, kg m^2/s
};

ClusterMomenta momenta(const Simulation& simulation, Vec3 origin) {
    ClusterMomenta result{};
    for (std::size_t p = 0; p < simulation.size(); ++p) {
        const Vec3 momentum = simulation.inertias()[p].mass * simulation.velocities()[p];
        const Vec3 arm = simulation.positions()[p] - origin;
        const Vec3 spin = simulation.angular_momenta()[p];
        result.linear += momentum;
        result.angular += cross(arm, momentum) + spin;
        result.linear_scale += norm(momentum);
        result.angular_scale += norm(arm) * norm(momentum) + norm(spin);
    }
    return result;
}

// 32 cylinders of L/D 0.25, 0.5, 1, 2 and 4 (equal volume, d_p = 10 mm) with random axes,
// centres at random in a ball of 25 mm about the box centre, each accepted where it overlaps no
// placed one by more than 20 um, so that some start slightly overlapping; random velocities up
// to 0.2 m/s plus a converging part up to 0.2 m/s, random spins up to 20 rad/s. The step is the
// recommended one for the thinnest disk at 1 m/s.
Simulation colliding_cluster(SimulationSettings settings) {
    const double aspect_ratios[] = {0.25, 0.5, 1.0, 2.0, 4.0};
    const Cylinder thinnest = equal_volume_cylinder(0.01, 0.25);
    settings.time_step = estimate_time_step(thinnest, settings.material, 1.0).recommended_time_step;
    Simulation simulation(settings);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const auto in_unit_ball = [&] {
        for (;;) {
            const Vec3 v{unit(rng), unit(rng), unit(rng)};
            if (norm_squared(v) <= 1.0) return v;
        }
    };
    const double ball_radius = 0.025;
    std::vector<std::pair<Cylinder, Pose>> placed;
    for (int attempt = 0; placed.size() < 32 && attempt < 100000; ++attempt) {
        const Cylinder shape = equal_volume_cylinder(0.01, aspect_ratios[placed.size() % 5]);
        const Pose pose{box_centre + ball_radius * in_unit_ball(),
                        quat_from_z_to(normalized(in_unit_ball()))};
        const bool fits = std::all_of(placed.begin(), placed.end(), [&](const auto& other) {
            const ContactGeometry contact = collide(shape, pose, other.first, other.second);
            return !contact.touching || contact.overlap < 2e-5;
        });
        if (!fits) continue;
        placed.emplace_back(shape, pose);
        const Vec3 converging = -(0.2 / ball_radius) * (pose.position - box_centre);
        simulation.add_particle(shape, pose, 0.2 * in_unit_ball() + converging,
                                20.0 * in_unit_ball());
    }
    EXPECT_EQ(simulation.size(), 32u);
    return simulation;
}

struct MomentumRun {
    double linear_drift = 0.0;       // max over the steps of |P - P_0|, kg m/s
    double angular_drift = 0.0;      // max over the steps of |L_O - L_O,0|, kg m^2/s
    double linear_scale = 0.0;       // max over the steps of sum m |v|
    double angular_scale = 0.0;      // max over the steps of sum |x - O| m |v| + |L_spin|
    double largest_position = 0.0;   // max |x| (absolute coordinates, what x is rounded to), m
    double linear_exchanged = 0.0;   // sum over bodies of |m v_end - m v_0|, kg m/s
    double angular_exchanged = 0.0;  // sum over bodies of |L_spin,end - L_spin,0|, kg m^2/s
    std::size_t touched_pairs = 0;   // distinct pairs that touched
    std::int64_t contact_steps = 0;  // contacts summed over the steps
    std::int64_t sticking_contact_steps = 0;  // of which below the Coulomb limit
    double largest_displacement = 0.0;        // of a body from the box centre, m
};

// Steps the cluster; after each step (full-step velocities and spins) compares the momenta with
// the initial ones about O = box_centre. per_step, if set, runs after every step.
template <typename PerStep>
MomentumRun run_cluster(Simulation& simulation, int steps, PerStep per_step) {
    const ClusterMomenta initial = momenta(simulation, box_centre);
    std::vector<Vec3> initial_momentum, initial_spin;
    for (std::size_t p = 0; p < simulation.size(); ++p) {
        initial_momentum.push_back(simulation.inertias()[p].mass * simulation.velocities()[p]);
        initial_spin.push_back(simulation.angular_momenta()[p]);
    }
    MomentumRun run;
    run.linear_scale = initial.linear_scale;
    run.angular_scale = initial.angular_scale;
    std::set<std::pair<int, int>> pairs;
    for (int k = 0; k < steps; ++k) {
        simulation.step();
        per_step();
        const ClusterMomenta now = momenta(simulation, box_centre);
        run.linear_scale = std::max(run.linear_scale, now.linear_scale);
        run.angular_scale = std::max(run.angular_scale, now.angular_scale);
        run.linear_drift = std::max(run.linear_drift, norm(now.linear - initial.linear));
        run.angular_drift = std::max(run.angular_drift, norm(now.angular - initial.angular));
        for (const PairContact& c : simulation.pair_contacts()) {
            pairs.insert({c.i, c.j});
            ++run.contact_steps;
            if (!c.force.sliding) ++run.sticking_contact_steps;
        }
        for (const Vec3& x : simulation.positions()) {
            run.largest_position = std::max(run.largest_position, norm(x));
            run.largest_displacement = std::max(run.largest_displacement, norm(x - box_centre));
        }
    }
    for (std::size_t p = 0; p < simulation.size(); ++p) {
        run.linear_exchanged +=
            norm(simulation.inertias()[p].mass * simulation.velocities()[p] - initial_momentum[p]);
        run.angular_exchanged += norm(simulation.angular_momenta()[p] - initial_spin[p]);
    }
    run.touched_pairs = pairs.size();
    return run;
}

// Round-off bounds, relative to the scales, for `steps` steps. Each step rounds every velocity
// component twice (the two kicks, |error| <= u |v| each, u = 2^-53), so |dP| <= 2 sqrt(3) u
// sum m |v| per step; the kicks also round (x - O) x m dv and L_spin + (dt/2) tau, which is
// <= 2 sqrt(3) u of the angular scale, and the drift rounds every coordinate of x + dt v to
// u |x| in absolute coordinates, which changes (x - O) x m v by up to sqrt(3) u |x| m |v|. The
// drift's rounding is the same at every step of a body in free flight (the same bits of dt v are
// lost each time), so it adds up linearly rather than as a random walk: it is what makes the
// measured angular drift grow steadily (1e-13 of the scale after 4000 steps). Sums of a few
// contact forces per body round at u |f| dt, far below u m |v|. These are worst cases: measured
// 2.7e-16 (linear) and 1.2e-13 (angular) against bounds of 1.5e-12 and 1.4e-11.
double linear_roundoff_bound(int steps) {
    return 2.0 * std::sqrt(3.0) * unit_roundoff * steps;
}
double angular_roundoff_bound(int steps, const MomentumRun& run) {
    return std::sqrt(3.0) * unit_roundoff * steps *
           (2.0 + run.largest_position * run.linear_scale / run.angular_scale);
}

// The truth used: Newton's third law with a shared point of application, which makes P and L_O
// invariants of the discrete scheme (above). Tolerance: the round-off bounds above, about 1e-12
// and 1e-11 of the scales. The bodies exchange more than their whole momentum over ~4400
// (undamped) and ~23000 (damped) contact-steps, so a pair error shows far above them: with the
// force on j made 1e-9 larger than on i the linear drift is 2e-10 (130 x its bound), and with
// j's torque taken about a point 1 nm from i's the angular drift is 6e-9 (400 x its bound).
TEST(ConservationMomentum, CollidingClusterConservesLinearAndAngularMomentum) {
    const int steps = 4000;
    for (const bool damped : {false, true}) {
        SCOPED_TRACE(damped ? "dashpots on (mu_n = mu_t = 0.3)" : "dashpots off");
        SimulationSettings settings = free_space_settings();
        settings.material.rolling_friction = 0.0;  // see the next test
        if (!damped) settings.material.normal_damping = settings.material.tangential_damping = 0.0;
        Simulation simulation = colliding_cluster(settings);
        const MomentumRun run = run_cluster(simulation, steps, [] {});

        // Not a trivial pass: many pairs collide, both below and at the Coulomb limit, and the
        // bodies trade momentum and spin of the order of what they carry.
        EXPECT_GT(run.touched_pairs, 50u);
        EXPECT_GT(run.sticking_contact_steps, 100);
        EXPECT_GT(run.contact_steps - run.sticking_contact_steps, 1000);
        EXPECT_GT(run.linear_exchanged, 0.5 * run.linear_scale);
        EXPECT_GT(run.angular_exchanged, 0.03 * run.angular_scale);
        // Far from the periodic boundaries: no body was wrapped.
        EXPECT_LT(run.largest_displacement, 0.15);

        EXPECT_LT(run.linear_drift, linear_roundoff_bound(steps) * run.linear_scale);
        EXPECT_LT(run.angular_drift, angular_roundoff_bound(steps, run) * run.angular_scale);
    }
}

// Rolling friction (DESIGN.md eq. 5) is NOT a pair of moments that cancel, so it does not
// conserve angular momentum, by design: it applies M_r = -mu_r F_n r_c omega_hat_rel to i and
// the opposite direction to j, each with its own arm r_c = |P_c - x|, so the pair's net moment
// is N = -mu_r F_n (r_c,i - r_c,j) omega_hat_rel, nonzero whenever the two centres lie at
// different distances from the contact point (a disk's rim on a rod's band, say). It models the
// contact's resistance to rolling, not a force pair. Linear momentum, untouched by a pure moment,
// is still conserved. The truths used: the round-off bound above for P; for L_O, the balance
// that only N is left once the force pairs cancel: dL_O = the sum over the steps of (dt/2)
// (N(t) + N(t + dt)), the trapezoid the two kicks make, with N from eq. 5 evaluated on the
// engine's contacts (its F_n, P_c and centres) and the angular velocities the contact law saw
// (the half-step ones, omega(L - (dt/2) tau), rigid_body.hpp). DESIGN.md's bare unit vector
// omega_hat is used; the engine's smoothing of it (w_s = 1e-2 rad/s) matters only for pairs
// turning together to within a few w_s, and these turn at rad/s. Tolerance 1e-3 of |dL_O|;
// measured, with the paper's mu_r = 0.002: |dL_O| = 4.1e-5 of the angular scale (3e6 x the
// round-off bound), equal to the prediction to 2e-7. Doubling the rolling torque on i alone, or
// giving j the arm of i (which would conserve L_O), fails it.
TEST(ConservationMomentum, RollingFrictionChangesAngularMomentumByItsUnequalArms) {
    const int steps = 4000;
    const SimulationSettings settings = free_space_settings();  // Table 2: mu_r = 0.002, dashpots
    ASSERT_GT(settings.material.rolling_friction, 0.0);
    Simulation simulation = colliding_cluster(settings);
    const double rolling_friction = settings.material.rolling_friction;
    const double dt = simulation.settings().time_step;
    // The angular velocity the contact law used: the initial one before the first step, the
    // half-step one after each step (L(t + dt) less the second half kick).
    bool stepped = false;
    const auto contact_law_angular_velocity = [&](int p) {
        if (!stepped) return simulation.angular_velocities()[p];
        const Vec3 half_step =
            simulation.angular_momenta()[p] - (0.5 * dt) * simulation.torques()[p];
        return angular_velocity_world(simulation.orientations()[p], half_step,
                                      simulation.inertias()[p]);
    };
    const auto net_rolling_moment = [&] {  // N m, summed over this step's contacts
        Vec3 sum;
        for (const PairContact& c : simulation.pair_contacts()) {
            const double arm_i = norm(c.geometry.point - simulation.positions()[c.i]);
            const double arm_j = norm(c.geometry.point - simulation.positions()[c.j]);
            const Vec3 relative =
                contact_law_angular_velocity(c.i) - contact_law_angular_velocity(c.j);
            if (norm(relative) > 0.0)
                sum += -(rolling_friction * c.force.normal_force * (arm_i - arm_j)) *
                       normalized(relative);
        }
        return sum;
    };
    simulation.compute_forces();  // the first kick's forces, which step() then uses
    const ClusterMomenta initial = momenta(simulation, box_centre);
    Vec3 predicted_change, previous = net_rolling_moment();
    stepped = true;
    const MomentumRun run = run_cluster(simulation, steps, [&] {
        const Vec3 now = net_rolling_moment();
        predicted_change += (0.5 * dt) * (previous + now);
        previous = now;
    });
    const Vec3 change = momenta(simulation, box_centre).angular - initial.angular;
    const double roundoff = angular_roundoff_bound(steps, run) * run.angular_scale;

    EXPECT_LT(run.linear_drift, linear_roundoff_bound(steps) * run.linear_scale);
    EXPECT_GT(norm(change), 1e3 * roundoff) << "rolling friction left L_O unchanged";
    EXPECT_LT(norm(change - predicted_change), 1e-3 * norm(predicted_change) + roundoff)
        << "L_O changed by " << norm(change) << ", eq. 5's unequal arms predict "
        << norm(predicted_change);
}

// ---- Oblique impacts of crossed rods --------------------------------------------------------
// Two equal rods, axes along x (i) and y (j), j above i by 2R plus a 0.1 um gap, meet band to
// band at the crossing of their axes: the normal is z, the contact point lies between the
// centres, and each arm r = P - x is +-R z (to O(overlap)). They approach at v_n = 0.01 m/s with
// a relative tangential velocity v_t = v_n tan(theta) along t = (1, 1, 0)/sqrt(2); no spin, no
// gravity, no floor, no dashpots (the theory is elastic) unless stated. Slow impacts keep the
// geometry fixed while they last: the overlap stays below 0.5 % of R, the axes tilt by at most
// about 1e-3 rad, the bodies slide past each other by at most 0.4 mm over bands 16-33 mm long,
// and the contact stays band-band-skewed (checked).
//
// Effective masses. The normal force has no moment about either centre (r x n = 0), so the
// normal motion has the pair's effective mass m* = m/2. A tangential impulse J_t t changes the
// relative tangential velocity of the contact point by J_t / m_t with
//     1/m_t = 1/m_i + 1/m_j + (r_i x t) . I_i^-1 (r_i x t) + (r_j x t) . I_j^-1 (r_j x t),
// I^-1 = (1 - a a)/I_perp + a a / I_axial about the centre, I_perp = m (3R^2 + L^2)/12,
// I_axial = m R^2/2 (DESIGN.md). For the crossed pair t feeds one rod's spin and the other's
// tumble in each tangent direction, so 1/m_t = 4/m + 12/(m (3 + (L/R)^2)) along any t.
//
// Compliance ratio. DESIGN.md's stiffnesses give k_t / k_n' = 8 G* sqrt(R* delta) / (2 E*
// sqrt(R* delta)) = 4 G*/E* = kappa = 2 (1 - nu)/(2 - nu), with G* = E/(4 (2 - nu)(1 + nu)) and
// E* = E/(2 (1 - nu^2)): Mindlin's ratio, independent of the overlap.
//
// Maw-Barber-Fawcett parameters (N. Maw, J. R. Barber, J. N. Fawcett, "The oblique impact of
// elastic spheres", Wear 38 (1976) 101-114, and "The role of elastic tangential compliance in
// oblique impact", J. Lubr. Technol. 103 (1981) 74-80; also C. Thornton, S. J. Cummins,
// P. W. Cleary, Powder Technol. 210 (2011) 189-197): the incidence Psi = kappa tan(theta)/mu
// and the inertia parameter chi = kappa m* / (2 m_t). For a sphere on a half-space, m* = m and
// m/m_t = 1 + 1/K^2, so chi = (1 - nu)/(2 - nu) (1 + 1/K^2), MBF's own chi.
//
// While the contact slides, m_t dv_t = -mu F_n dt and m* dv_n = -F_n dt (v_n > 0 approaching),
// so v_t = v_t0 - mu (m*/m_t)(v_n0 - v_n), down to v_t0 - 2 mu (m*/m_t) v_n0 at separation (e = 1).
// It keeps sliding while the spring's trial force grows at least as fast as the limit
// mu F_n. MBF's linear theory has an incremental spring, dF_t = k_t du, so the condition is
// kappa v_t >= mu v_n. DESIGN.md's spring is F_t = k_t(delta) xi, with xi = mu F_n / k_t while
// sliding; then dF_t = k_t v_t dt + xi dk_t, and since k_t ~ sqrt(delta) and F_n = (2/3) k_n'
// delta, xi dk_t = F_t d(delta)/(2 delta) = (1/3) mu dF_n: the condition becomes
// kappa v_t >= (2/3) mu v_n. Both read kappa v_t >= c mu v_n, c = 1 (MBF) or 2/3 (this law).
// Along the impact kappa v_t - c mu v_n falls monotonically when 2 chi > c, to its minimum at
// separation, where it is kappa v_t0 - 4 chi mu v_n0 + c mu v_n0. So the contact slides
// throughout the impact if and only if
//     Psi >= Psi* = 4 chi - c      (2 chi > c; otherwise Psi >= c, the start of the impact).
// With c = 1 this is MBF's limit of gross slip throughout the impact, 4 chi - 1; the engine's law
// has c = 2/3 (an engine with k_t constant, a linear spring, would give c = 1). Below Psi* the
// contact sticks near the end of the impact and |J_t| < mu J_n.

const Vec3 impact_normal{0.0, 0.0, 1.0};
const Vec3 impact_tangent = normalized(Vec3{1.0, 1.0, 0.0});
constexpr double impact_normal_speed = 0.01;  // m/s

struct CrossedRods {
    double aspect_ratio = 6.0;  // L/D, equal volume at d_p = 10 mm
    double sliding_friction = 0.3;
    bool damped = false;  // the paper's dashpots (mu_n = mu_t = 0.3), else none
    // material.flat_smoothing. MBF's analysis (b) needs the Hertz-Mindlin stiffness ratio, which is
    // the point law's (0); the default contact (1) treats crossed bands as barrels whose normal
    // stiffness is c^2 k_n'(D) against Mindlin's k_t(D).
    double kappa = 0.0;
};

struct ObliqueImpact {
    double normal_impulse = 0.0;              // J . n on j, from j's change of momentum, N s
    double tangential_impulse = 0.0;          // |J - (J . n) n|, N s
    double tangential_velocity_change = 0.0;  // of the contact point, i relative to j, along t
    bool sliding_throughout = true;           // at the Coulomb limit at every contact step
    bool band_band_throughout = true;
    int contact_steps = 0;
    double largest_axis_tilt = 0.0;  // rad, of either axis out of the tangent plane
};

// Mass (kg) and inverse inertia tensor (about the centre, world frame) of a rod of this shape
// and axis, from DESIGN.md's formulas rather than the engine's inertia.
struct RodInertia {
    double mass;
    double perpendicular;  // I_perp, kg m^2
    double axial;          // I_axial, kg m^2
    Vec3 axis;
    Vec3 inverse_times(Vec3 w) const {
        return (1.0 / perpendicular) * w +
               (dot(axis, w) * (1.0 / axial - 1.0 / perpendicular)) * axis;
    }
};

RodInertia rod_inertia(Cylinder rod, double density, Vec3 axis) {
    const double mass = density * pi * rod.radius * rod.radius * rod.length;
    return {mass, mass * (3.0 * rod.radius * rod.radius + rod.length * rod.length) / 12.0,
            0.5 * mass * rod.radius * rod.radius, axis};
}

// kappa = k_t / k_n' (derivation above).
double compliance_ratio(const Material& material) {
    const double nu = material.poisson_ratio;
    return 2.0 * (1.0 - nu) / (2.0 - nu);
}

// The crossed pair's effective masses, kg: normal m* and tangential m_t (derivation above).
struct ImpactMasses {
    double normal = 0.0;
    double tangential = 0.0;
};

ImpactMasses crossed_rods_masses(const CrossedRods& pair, double density) {
    const Cylinder rod = equal_volume_cylinder(0.01, pair.aspect_ratio);
    const RodInertia i = rod_inertia(rod, density, {1.0, 0.0, 0.0});
    const RodInertia j = rod_inertia(rod, density, {0.0, 1.0, 0.0});
    const Vec3 arm_i = rod.radius * impact_normal, arm_j = -arm_i;
    const Vec3 turn_i = cross(arm_i, impact_tangent), turn_j = cross(arm_j, impact_tangent);
    const double inverse_tangential = 1.0 / i.mass + 1.0 / j.mass +
                                      dot(turn_i, i.inverse_times(turn_i)) +
                                      dot(turn_j, j.inverse_times(turn_j));
    return {i.mass * j.mass / (i.mass + j.mass), 1.0 / inverse_tangential};
}

// chi = kappa m* / (2 m_t).
double crossed_rods_chi(const CrossedRods& pair, const Material& material) {
    const ImpactMasses masses = crossed_rods_masses(pair, material.density);
    return 0.5 * compliance_ratio(material) * masses.normal / masses.tangential;
}

SimulationSettings crossed_rods_settings(const CrossedRods& pair) {
    SimulationSettings settings = free_space_settings();
    settings.material.rolling_friction = 0.0;
    settings.material.sliding_friction = pair.sliding_friction;
    settings.flat_smoothing = pair.kappa;
    if (!pair.damped) settings.material.normal_damping = settings.material.tangential_damping = 0.0;
    return settings;
}

// The impact at incidence theta (rad): 400 steps per Hertz contact time.
ObliqueImpact crossed_rods_impact(const CrossedRods& pair, double incidence) {
    const Cylinder rod = equal_volume_cylinder(0.01, pair.aspect_ratio);
    SimulationSettings settings = crossed_rods_settings(pair);
    const Material& material = settings.material;
    const double mass = material.density * volume(rod);
    settings.time_step =
        hertz_contact_time(0.5 * mass, 0.5 * rod.radius, effective_youngs_modulus(material),
                           impact_normal_speed) /
        400.0;
    Simulation simulation(settings);
    const Vec3 approach = 0.5 * impact_normal_speed * impact_normal +
                          0.5 * impact_normal_speed * std::tan(incidence) * impact_tangent;
    const Vec3 x_j = box_centre + (2.0 * rod.radius + 1e-7) * impact_normal;
    simulation.add_particle(rod, {box_centre, quat_from_z_to({1.0, 0.0, 0.0})}, approach);
    simulation.add_particle(rod, {x_j, quat_from_z_to({0.0, 1.0, 0.0})}, -approach);

    // Velocity of the contact point, i relative to j, along t. The point between the centres
    // stands in for the contact point: moving it along the tangent plane changes omega x r only
    // along the normal, since both spins lie in the tangent plane.
    const auto tangential_velocity = [&] {
        const Vec3 xi = simulation.positions()[0], xj = simulation.positions()[1];
        const Vec3 point = 0.5 * (xi + xj);
        const Vec3 vi =
            simulation.velocities()[0] + cross(simulation.angular_velocities()[0], point - xi);
        const Vec3 vj =
            simulation.velocities()[1] + cross(simulation.angular_velocities()[1], point - xj);
        return dot(vi - vj, impact_tangent);
    };
    ObliqueImpact impact;
    const double tangential_velocity_before = tangential_velocity();
    const Vec3 momentum_before = simulation.inertias()[1].mass * simulation.velocities()[1];
    for (int k = 0; k < 10000; ++k) {
        simulation.step();
        if (simulation.pair_contacts().empty()) {
            if (impact.contact_steps > 0) break;  // separated
            continue;                             // closing the gap
        }
        ++impact.contact_steps;
        const PairContact& contact = simulation.pair_contacts()[0];
        impact.sliding_throughout = impact.sliding_throughout && contact.force.sliding;
        impact.band_band_throughout =
            impact.band_band_throughout && contact.geometry.scenario == Scenario::band_band_skewed;
        for (const Quat& q : simulation.orientations())
            impact.largest_axis_tilt = std::max(
                impact.largest_axis_tilt, std::fabs(std::asin(dot(body_z(q), impact_normal))));
    }
    EXPECT_TRUE(simulation.pair_contacts().empty()) << "the rods did not separate";
    const Vec3 impulse =
        simulation.inertias()[1].mass * simulation.velocities()[1] - momentum_before;
    impact.normal_impulse = dot(impulse, impact_normal);
    impact.tangential_impulse = norm(reject(impulse, impact_normal));
    impact.tangential_velocity_change = tangential_velocity_before - tangential_velocity();
    return impact;
}

// (a) Gross sliding. The truth used: Coulomb's law, |F_t| = mu F_n at every instant of a
// sliding contact, hence |J_t| = mu J_n for the impulses over the whole impact (the tangential
// force keeps its direction: t stays the slip direction). With dashpots too, since the limit
// caps the sum of spring and dashpot (eq. 4). And rigid-body mechanics: the contact point's
// tangential velocity changes by mu J_n / m_t, with m_t from DESIGN.md's inertia (above).
// Tolerance 1 % on both. Measured: |J_t| / (mu J_n) = 0.99984-0.99991, the deficit being the
// axes' tilt (1-3e-4 rad) turning part of the normal force into the fixed frame's tangent plane;
// the velocity change within 0.4 % (the contact point drifting along the bands gives the
// normal force a small arm; largest at 85 degrees). Incidences of 75 and 85 degrees are past the
// transition (44.5 and 63 degrees for mu = 0.3 and 0.6, next test).
// Coulomb's law holds for either normal law: checked with both (the barrels' stiffer law halves
// the contact's duration).
TEST(ObliqueImpact, GrossSlidingImpulsesObeyCoulombsLaw) {
    for (const double kappa : {0.0, 1.0})
        for (const double friction : {0.3, 0.6})
            for (const bool damped : {false, true})
                for (const double degrees : {75.0, 85.0}) {
                    SCOPED_TRACE(testing::Message()
                                 << "kappa " << kappa << " mu " << friction
                                 << (damped ? " damped" : "") << " at " << degrees << " degrees");
                    const CrossedRods pair{6.0, friction, damped, kappa};
                    const ObliqueImpact impact = crossed_rods_impact(pair, degrees * pi / 180.0);
                    ASSERT_GT(impact.contact_steps, kappa == 0.0 ? 300 : 150);
                    EXPECT_TRUE(impact.band_band_throughout);
                    EXPECT_LT(impact.largest_axis_tilt, 1e-3);
                    ASSERT_GT(impact.normal_impulse, 0.0);
                    EXPECT_NEAR(impact.tangential_impulse / impact.normal_impulse, friction,
                                0.01 * friction);
                    const ImpactMasses masses =
                        crossed_rods_masses(pair, crossed_rods_settings(pair).material.density);
                    const double expected = friction * impact.normal_impulse / masses.tangential;
                    EXPECT_NEAR(impact.tangential_velocity_change, expected, 0.01 * expected);
                }
}

// (b) The end of gross sliding. The truth used: the MBF analysis above for DESIGN.md's spring,
// Psi* = 4 chi - 2/3, from Coulomb's law, the Hertz-Mindlin stiffness ratio and the pair's
// effective masses with rotation; the engine's run only supplies the measured transition, the
// largest incidence at which some contact step is below the Coulomb limit (bisection to
// 1e-5 rad on the ContactForce::sliding flag). Tolerance 0.5 % in Psi (tan theta*). Sources of
// the difference: the contact point drifting along the bands (the normal force gains an arm of
// ~0.1 mm, coupling normal and tangential motion by up to ~0.3 % at L/D = 2), arms shortened by
// the overlap (delta_max / R = 2.7e-3 and 4.2e-3), the axes' tilt, and the 400 steps per contact.
// Measured: L/D = 6, mu = 0.3: theta* = 44.448 deg against 44.469 predicted (Psi 2.6927 vs
// 2.6947, -0.07 %); L/D = 2, mu = 0.6: 66.411 vs 66.440 deg (Psi 3.1432 vs 3.1476, -0.14 %).
// MBF's incremental spring (c = 1) would put it at 40.70 and 64.00 deg, 12 % and 11 % lower in
// Psi; a tangential mass without rotation (chi = kappa/2) at 19.7 and 35.5 deg. The impulses
// show the same transition: at 0.9 tan theta* the contact sticks near separation and |J_t| falls
// to 0.98 mu J_n (measured 0.981-0.984), while just above it |J_t| = mu J_n.
TEST(ObliqueImpact, EndOfGrossSlidingMatchesMawBarberFawcett) {
    for (const CrossedRods pair : {CrossedRods{6.0, 0.3, false}, CrossedRods{2.0, 0.6, false}}) {
        SCOPED_TRACE(testing::Message()
                     << "L/D " << pair.aspect_ratio << " mu " << pair.sliding_friction);
        const Material material = crossed_rods_settings(pair).material;
        const double kappa = compliance_ratio(material);
        const double chi = crossed_rods_chi(pair, material);
        ASSERT_GT(2.0 * chi, 2.0 / 3.0);  // the binding moment is the separation
        const double predicted_psi = 4.0 * chi - 2.0 / 3.0;
        const double predicted_tangent = predicted_psi * pair.sliding_friction / kappa;

        double sticks = std::atan(0.5 * predicted_tangent);
        double slides = std::atan(2.0 * predicted_tangent);
        ASSERT_FALSE(crossed_rods_impact(pair, sticks).sliding_throughout);
        ASSERT_TRUE(crossed_rods_impact(pair, slides).sliding_throughout);
        while (slides - sticks > 1e-5) {
            const double middle = 0.5 * (sticks + slides);
            (crossed_rods_impact(pair, middle).sliding_throughout ? slides : sticks) = middle;
        }
        const double measured_tangent = std::tan(0.5 * (sticks + slides));
        EXPECT_NEAR(measured_tangent, predicted_tangent, 0.005 * predicted_tangent)
            << "theta* measured " << std::atan(measured_tangent) * 180.0 / pi << " deg, predicted "
            << std::atan(predicted_tangent) * 180.0 / pi << " deg";

        const ObliqueImpact below = crossed_rods_impact(pair, std::atan(0.9 * measured_tangent));
        const ObliqueImpact above = crossed_rods_impact(pair, std::atan(1.02 * measured_tangent));
        EXPECT_TRUE(below.band_band_throughout && above.band_band_throughout);
        EXPECT_LT(below.tangential_impulse / below.normal_impulse, 0.99 * pair.sliding_friction);
        EXPECT_NEAR(above.tangential_impulse / above.normal_impulse, pair.sliding_friction,
                    0.002 * pair.sliding_friction);
    }
}

}  // namespace
}  // namespace cylpack
