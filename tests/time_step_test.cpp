// Tests of the time-step estimates: Rayleigh and Hertz times against hand values, the Hertz
// stability limit against the analytic ratio, and the judgement of user-given steps.
#include "model/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

namespace cylpack {
namespace {

Material glass() {
    Material m;
    m.youngs_modulus = 7.0e10;
    m.poisson_ratio = 0.25;
    m.density = 2500.0;
    return m;
}

Material paper_material() {
    Material m;
    m.youngs_modulus = 1.0e7;
    m.poisson_ratio = 0.3;
    m.density = 2500.0;
    m.sliding_friction = 0.3;
    m.rolling_friction = 0.002;
    m.normal_damping = 0.3;
    m.tangential_damping = 0.3;
    return m;
}

TEST(RayleighTime, GlassSphereHandValue) {
    // G = 7e10 / 2.5 = 2.8e10 Pa; sqrt(2500 / 2.8e10) = 2.988072e-4 s/m; pi * 5e-3 = 1.5707963e-2
    // m; product 4.693623e-6 s; / (0.1631 * 0.25 + 0.8766 = 0.917375) = 5.116394e-6 s.
    EXPECT_NEAR(shear_modulus(glass()), 2.8e10, 1e-3);
    EXPECT_NEAR(rayleigh_time(0.005, glass()), 5.116394e-6, 1e-11);
}

TEST(RayleighTime, SmallestFeatureOfDisksAndRods) {
    const Cylinder disk = equal_volume_cylinder(0.01, 0.15);  // D = 18.82 mm, L = 2.823 mm
    EXPECT_DOUBLE_EQ(smallest_feature_size(disk), 0.5 * disk.length);
    const Cylinder rod = equal_volume_cylinder(0.01, 5.5);
    EXPECT_DOUBLE_EQ(smallest_feature_size(rod), rod.radius);
    // Paper case L/D = 0.15: feature 1.411554 mm, G = 1e7 / 2.6 Pa -> t_R = 1.221557e-4 s.
    EXPECT_NEAR(smallest_feature_size(disk), 1.411554e-3, 1e-9);
    EXPECT_NEAR(rayleigh_time(smallest_feature_size(disk), paper_material()), 1.221557e-4, 1e-9);
}

TEST(HertzTime, CoefficientAndHandValue) {
    // c = (4/5)(5/4)^(2/5) B(2/5, 1/2) (3/4)^(2/5) from the Hertz energy balance.
    const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    EXPECT_NEAR(hertz_contact_time_coefficient,
                0.8 * std::pow(1.25, 0.4) * beta * std::pow(0.75, 0.4), 1e-6);
    // m* = 1e-3 kg, R* = 2.5e-3 m, E* = 5.4945e6 Pa, v = 1 m/s:
    // (1e-6 / (2.5e-3 * 3.01896e13))^(1/5) = 4.21154e-4 s  -> x 2.86827 = 1.207981e-3 s.
    EXPECT_NEAR(hertz_contact_time(1e-3, 2.5e-3, 1e7 / 1.82, 1.0), 1.207981e-3, 1e-8);
    // t_H ~ v^(-1/5).
    EXPECT_NEAR(hertz_contact_time(1e-3, 2.5e-3, 1e7 / 1.82, 32.0), 1.207981e-3 / 2.0, 1e-8);
}

TEST(HertzTime, StabilityLimitIsHalfTheContactTime) {
    // Scaled: omega_max = sqrt(1.5) (5/4)^(1/10), tau_c = (4/5)(5/4)^(2/5) B(2/5, 1/2), so
    // (2 / omega_max) / tau_c = 0.49625, for any m*, R*, E*, v.
    const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    const double ratio =
        (2.0 / (std::sqrt(1.5) * std::pow(1.25, 0.1))) / (0.8 * std::pow(1.25, 0.4) * beta);
    EXPECT_NEAR(ratio, 0.49625, 1e-5);
    for (double v : {0.1, 2.0, 30.0}) {
        EXPECT_NEAR(
            hertz_stability_limit(2e-3, 4e-3, 3e8, v) / hertz_contact_time(2e-3, 4e-3, 3e8, v),
            ratio, 1e-6);
    }
}

TEST(HertzTime, VelocityVerletAtTheRecommendedFractionIsAccurate) {
    // Supports the 0.1 t_H choice: velocity Verlet on an undamped Hertz impact with dt = 0.1 t_H
    // returns the impact speed to within 1 %.
    const double m = 1e-3, effective_rad = 2.5e-3, effective_youngs = 1e7 / 1.82, v0 = 1.0;
    const double dt = hertz_fraction * hertz_contact_time(m, effective_rad, effective_youngs, v0);
    double x = 0.0, v = v0;  // overlap and its rate
    double a = 0.0;
    for (int step = 0; step < 1000 && !(step > 0 && x <= 0.0); ++step) {
        v += 0.5 * dt * a;
        x += dt * v;
        a = -hertz_elastic_force(effective_youngs, effective_rad, x) / m;
        v += 0.5 * dt * a;
    }
    EXPECT_NEAR(-v / v0, 1.0, 0.01);
}

TEST(HertzTime, MaxOverlapMatchesAFineIntegrationOfTheImpact) {
    // Independent of the closed form: integrate m* x'' = -F_Hertz(x) with a fine step from
    // speed v0 and record the deepest x.
    const double m = 1e-3, effective_rad = 2.5e-3, effective_youngs = 1e7 / 1.82, v0 = 6.3;
    const double dt = 1e-4 * hertz_contact_time(m, effective_rad, effective_youngs, v0);
    double x = 0.0, v = v0, a = 0.0, deepest = 0.0;
    for (int step = 0; step < 100000 && v > 0.0; ++step) {
        v += 0.5 * dt * a;
        x += dt * v;
        a = -hertz_elastic_force(effective_youngs, effective_rad, x) / m;
        v += 0.5 * dt * a;
        deepest = std::fmax(deepest, x);
    }
    EXPECT_NEAR(hertz_max_overlap(m, effective_rad, effective_youngs, v0) / deepest, 1.0, 1e-4);
}

TEST(Estimate, PaperDropGoesDeep) {
    // Table 2 at L/D = 1, a 2 m fall: the wall impact overlap is about a fifth of d_p, which is
    // why run.overlap_limit defaults to 0.75 and not to 0.1.
    const Cylinder shape = equal_volume_cylinder(0.01, 1.0);
    const TimeStepEstimate estimate =
        estimate_time_step(shape, paper_material(), std::sqrt(2.0 * 9.81 * 2.0) + 0.1);
    EXPECT_GT(estimate.wall_impact_overlap / 0.01, 0.15);
    EXPECT_LT(estimate.wall_impact_overlap / 0.01, 0.25);
    // Against the wall m* and R* double: 2^(1/5) deeper than particle on particle.
    const double mass = paper_material().density * volume(shape);
    EXPECT_NEAR(
        estimate.wall_impact_overlap / hertz_max_overlap(0.5 * mass, 0.5 * shape.radius,
                                                         effective_youngs_modulus(paper_material()),
                                                         estimate.impact_velocity),
        std::pow(2.0, 0.2), 1e-12);
}

TEST(Estimate, PaperThinDiskCase) {
    const Cylinder disk = equal_volume_cylinder(0.01, 0.15);
    const TimeStepEstimate estimate = estimate_time_step(disk, paper_material(), 2.0);
    EXPECT_NEAR(estimate.rayleigh_time, 1.221557e-4, 1e-9);
    // m = 2500 pi R^2 L = 1.963495e-3 kg (= 2500 pi d_p^3 / 4), m* = m/2, R* = R/2.
    EXPECT_NEAR(estimate.hertz_contact_time, 9.198704e-4, 1e-9);
    EXPECT_NEAR(estimate.hertz_stability_limit, 4.564836e-4, 1e-9);
    EXPECT_DOUBLE_EQ(estimate.critical_time_step, estimate.rayleigh_time);
    EXPECT_NEAR(estimate.recommended_time_step, 0.2 * 1.221557e-4, 1e-10);
}

TEST(Estimate, FastImpactsMakeHertzBinding) {
    // At 1000 m/s the Hertz numbers fall below the Rayleigh time.
    const Cylinder disk = equal_volume_cylinder(0.01, 1.0);
    const TimeStepEstimate estimate = estimate_time_step(disk, paper_material(), 1000.0);
    EXPECT_LT(estimate.hertz_stability_limit, estimate.rayleigh_time);
    EXPECT_DOUBLE_EQ(estimate.critical_time_step, estimate.hertz_stability_limit);
    EXPECT_DOUBLE_EQ(estimate.recommended_time_step, 0.1 * estimate.hertz_contact_time);
}

TEST(Judgement, OkInaccurateUnstable) {
    const Cylinder disk = equal_volume_cylinder(0.01, 0.15);
    const TimeStepEstimate estimate = estimate_time_step(disk, paper_material(), 2.0);

    const TimeStepJudgement ok = judge_time_step(estimate.recommended_time_step, estimate);
    EXPECT_EQ(ok.verdict, TimeStepVerdict::ok);

    const TimeStepJudgement inaccurate = judge_time_step(4.0e-5, estimate);  // 0.33 t_R
    EXPECT_EQ(inaccurate.verdict, TimeStepVerdict::inaccurate);

    const TimeStepJudgement unstable =
        judge_time_step(7.0e-5, estimate);  // 0.57 t_R > 0.5 x critical
    EXPECT_EQ(unstable.verdict, TimeStepVerdict::unstable);
    const std::string reason = unstable.reason;
    EXPECT_NE(reason.find("unstable"), std::string::npos) << reason;
    EXPECT_NE(reason.find("7.000e-05"), std::string::npos) << reason;  // the given step
    EXPECT_NE(reason.find("1.222e-04"), std::string::npos) << reason;  // the Rayleigh time
    EXPECT_NE(reason.find("Rayleigh time"), std::string::npos) << reason;
    EXPECT_LT(std::strlen(unstable.reason), sizeof unstable.reason - 1) << "reason truncated";

    EXPECT_EQ(judge_time_step(0.0, estimate).verdict, TimeStepVerdict::unstable);
    EXPECT_EQ(judge_time_step(-1e-6, estimate).verdict, TimeStepVerdict::unstable);
    EXPECT_EQ(judge_time_step(std::nan(""), estimate).verdict, TimeStepVerdict::unstable);
    EXPECT_EQ(judge_time_step(INFINITY, estimate).verdict, TimeStepVerdict::unstable);
}

}  // namespace
}  // namespace cylpack
