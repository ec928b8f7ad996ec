// The warm start of the energy-consistent contact (warm_smoothed_contact,
// contact/smoothed_contact.hpp) against the full search of the same contact at the same poses
// (smoothed_collide_with_axes, itself checked against independent references in
// smoothed_contact_test.cpp and the narrow-phase reference tests): on pairs of every family moved
// step by step, and on a pour through the engine. Where the warm start accepts, it must give the
// full search's fixed point to the solver's tolerance; where its certificate cannot hold, it must
// decline.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "contact/smoothed_contact.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "support/pair_families.hpp"
#include "support/pour.hpp"

namespace cylpack {
namespace {

using testing::all_pair_families;
using testing::family_name;
using testing::generate_pairs;
using testing::make_pour;

// Expects the warm result to equal the full one, within the solver's tolerance.
void expect_same_contact(const ContactGeometry& warm, const ContactGeometry& full, double size,
                         const std::string& where) {
    ASSERT_TRUE(full.touching) << where
                               << ": the warm start accepted a pair the full search "
                                  "finds apart";
    EXPECT_NEAR(warm.overlap, full.overlap, 1e-9 * full.overlap + 1e-14 * size) << where;
    EXPECT_LE(std::acos(std::fmin(1.0, dot(warm.normal, full.normal))), 1e-6) << where;
    EXPECT_LE(norm(warm.point - full.point), 1e-6 * size) << where;
    EXPECT_NEAR(warm.force_factor, full.force_factor, 1e-6) << where;
}

// Pairs of every family moved step by step: j moves by step_fraction of the pair's overlap and
// turns by `turn` rad per step, 30 steps. Where the warm start accepts, it must give the full
// search's contact. Beside it runs the same warm start told that nothing moved (motion 0): the
// steps where that one accepts a depth the full search does not give are counted (blind_wrong),
// to show that the motion bound is what declines them.
struct Agreement {
    int touching_steps = 0, accepted = 0, blind_wrong = 0;
};

Agreement moving_pairs(double step_fraction, double turn) {
    Agreement total;
    for (const auto family : all_pair_families) {
        for (const testing::GeneratedPair& g : generate_pairs(family, 40, 7)) {
            const Cylinder ci = g.pair.cylinder_i, cj = g.pair.cylinder_j;
            const double size = ci.radius + cj.radius + ci.length + cj.length;
            std::mt19937_64 rng(g.index + 101);
            std::normal_distribution<double> normal;
            const Vec3 drift = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
            const Vec3 spin = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
            const double step = step_fraction * g.shift;
            Vec3 xj = g.pair.pose_j.position;
            Quat qj = g.pair.pose_j.orientation;
            const Vec3 xi = g.pair.pose_i.position;
            const Vec3 ai = normalized(axis(g.pair.pose_i));
            ContactGeometry last, blind_last;
            WarmStart warm, blind_warm;
            Vec3 last_xj = xj, last_aj = normalized(axis(Pose{xj, qj}));
            for (int k = 0; k < 30; ++k) {
                xj = xj + step * drift;
                qj = normalized(quat_from_axis_angle(spin, turn) * qj);
                const Vec3 aj = normalized(axis(Pose{xj, qj}));
                const double motion =
                    support_motion_bound(bounding_radius(cj), xj - last_xj, last_aj, aj);
                SeparationHint cold;
                WarmStart full_warm;
                const ContactGeometry full =
                    smoothed_collide_with_axes(ci, xi, ai, cj, xj, aj, cold, 1.0, &full_warm);
                ContactGeometry result;
                if (last.touching && warm_smoothed_contact(ci, xi, ai, cj, xj, aj, last, warm,
                                                           motion, 1.0, result)) {
                    expect_same_contact(result, full, size,
                                        std::string(family_name(family)) + " pair " +
                                            std::to_string(g.index) + " step " + std::to_string(k));
                    ++total.accepted;
                } else {
                    result = full;
                    warm = full_warm;
                }
                ContactGeometry blind;
                if (blind_last.touching && warm_smoothed_contact(ci, xi, ai, cj, xj, aj, blind_last,
                                                                 blind_warm, 0.0, 1.0, blind)) {
                    if (!full.touching ||
                        std::fabs(blind.overlap - full.overlap) > 1e-6 * full.overlap)
                        ++total.blind_wrong;
                } else {
                    blind = full;
                    blind_warm = full_warm;
                }
                total.touching_steps += full.touching ? 1 : 0;
                last = result;
                blind_last = blind;
                last_xj = xj;
                last_aj = aj;
            }
        }
    }
    return total;
}

TEST(WarmStart, AgreesWithTheFullSearchOnMovingPairsOfEveryFamily) {
    // Per step 1 % of the overlap and 1e-5 rad: a pair in a forming bed (some steps the
    // certificate holds, some it does not).
    const Agreement total = moving_pairs(0.01, 1e-5);
    // The certificate holds for a good part of the steps (else the warm start would be untested).
    EXPECT_GT(total.accepted, total.touching_steps / 4)
        << total.accepted << " of " << total.touching_steps;
}

TEST(WarmStart, TheMotionBoundIsWhatKeepsItRight) {
    // Per step 5 % of the overlap and 0.01 rad: within 30 steps some pairs' lowest minimum moves to
    // another basin. The warm start still agrees with the full search at every step it accepts
    // (moving_pairs checks it), and the same warm start without the motion bound accepts depths
    // the full search does not give (4 of ~6,100 touching steps when this was written): the bound,
    // not luck, declines them.
    const Agreement total = moving_pairs(0.05, 0.01);
    EXPECT_GT(total.blind_wrong, 0);
    EXPECT_GT(total.accepted, 0);
}

TEST(WarmStart, DeclinesWhereTheMotionUsesUpTheCertificate) {
    // Pairs of random and rim-on-rim poses at rest: the full search's certificate is collide's
    // level (twice the exact depth for kappa = 1, smoothed_collide_with_axes); a motion bound that
    // reaches from the contact's depth to it leaves nothing to prove with, one of a tenth of that
    // leaves room.
    int checked = 0;
    std::vector<testing::GeneratedPair> pairs = generate_pairs(testing::PairFamily::generic, 60, 3);
    for (const auto& g : generate_pairs(testing::PairFamily::edge_on_edge, 60, 3))
        pairs.push_back(g);
    for (const testing::GeneratedPair& g : pairs) {
        const Cylinder ci = g.pair.cylinder_i, cj = g.pair.cylinder_j;
        const Vec3 xi = g.pair.pose_i.position, xj = g.pair.pose_j.position;
        const Vec3 ai = normalized(axis(g.pair.pose_i)), aj = normalized(axis(g.pair.pose_j));
        SeparationHint hint;
        WarmStart warm;
        const ContactGeometry full =
            smoothed_collide_with_axes(ci, xi, ai, cj, xj, aj, hint, 1.0, &warm);
        if (!full.touching || !(warm.level > full.overlap)) continue;
        const double room = warm.level - full.overlap;
        ContactGeometry result;
        WarmStart used = warm;
        EXPECT_FALSE(
            warm_smoothed_contact(ci, xi, ai, cj, xj, aj, full, used, 1.01 * room, 1.0, result));
        EXPECT_EQ(used.level, warm.level);  // declined: left as it was
        ASSERT_TRUE(
            warm_smoothed_contact(ci, xi, ai, cj, xj, aj, full, used, 0.1 * room, 1.0, result));
        EXPECT_DOUBLE_EQ(used.level, warm.level - 0.1 * room);
        expect_same_contact(result, full, ci.radius + cj.radius + ci.length + cj.length,
                            std::string(family_name(g.family)) + " " + std::to_string(g.index));
        WarmStart none;  // a full search that found another basin leaves no certificate
        EXPECT_FALSE(warm_smoothed_contact(ci, xi, ai, cj, xj, aj, full, none, 0.0, 1.0, result));
        ++checked;
    }
    EXPECT_GT(checked, 10);
}

// 150 cylinders of L/D 1 poured into a 50 mm box from 0.25 m; at t = 0.3 s the bed is forming.
Config forming_bed() {
    Config config;
    config.particles.count = 150;
    config.box.width_x = 0.05;
    config.box.width_y = 0.05;
    config.box.height = 0.25;
    return config;
}

TEST(WarmStart, EveryContactOfAPourIsTheFullSearchsAtItsPoses) {
    // forming_bed(): while the bed forms, after each
    // step every pair contact the engine holds (most of them warm-started) equals the full search
    // at the poses of that step, and contacts.csv's label is collide's there.
    const Config config = forming_bed();
    Simulation s = make_pour(config, 2);
    while (s.time() < 0.3) s.step();
    const PeriodicBox box = s.settings().box;
    s.reset_timings();
    int compared = 0;
    for (int k = 0; k < 40; ++k) {
        s.step();
        for (const PairContact& c : s.pair_contacts()) {
            const Vec3 x_i = s.positions()[c.i];
            const Vec3 x_j = x_i + box.minimum_image(s.positions()[c.j] - x_i);
            const Cylinder ci{s.radii()[c.i], s.lengths()[c.i]};
            const Cylinder cj{s.radii()[c.j], s.lengths()[c.j]};
            const Vec3 a_i = normalized(axis(Pose{x_i, s.orientations()[c.i]}));
            const Vec3 a_j = normalized(axis(Pose{x_j, s.orientations()[c.j]}));
            SeparationHint cold;
            const ContactGeometry full =
                smoothed_collide_with_axes(ci, x_i, a_i, cj, x_j, a_j, cold, 1.0);
            expect_same_contact(c.geometry, full, ci.radius + cj.radius + ci.length + cj.length,
                                "step " + std::to_string(k) + " pair " + std::to_string(c.i) + "-" +
                                    std::to_string(c.j));
            EXPECT_EQ(s.scenario_of(c), full.scenario);
            ++compared;
        }
    }
    EXPECT_GT(compared, 1000);
    EXPECT_GT(s.timings().warm_starts, s.timings().touching_pairs / 4)
        << s.timings().warm_starts << " of " << s.timings().touching_pairs;
}

TEST(WarmStart, AResumeWhereContactsHoldCertificatesGivesTheSameBits) {
    // The warm start's state (each contact's level and zones) travels in the checkpoint: a forming
    // bed stopped where most contacts hold a certificate and resumed from the checkpoint's bytes,
    // on another thread count, goes on to the same bits as the uninterrupted run.
    const Config config = forming_bed();
    Simulation whole = make_pour(config, 2);
    while (whole.time() < 0.3) whole.step();
    int certified = 0;
    for (const PairContact& c : whole.pair_contacts()) certified += std::isfinite(c.warm.level);
    ASSERT_GT(certified, static_cast<int>(whole.pair_contacts().size()) / 4)
        << certified << " of " << whole.pair_contacts().size();
    const std::string bytes = io::serialize_checkpoint({to_toml(config), 1.0, whole.state()});
    Simulation resumed(testing::pour_settings(config, 1));
    resumed.restore(io::parse_checkpoint(bytes, "memory").state);
    for (int k = 0; k < 200; ++k) {
        whole.step();
        resumed.step();
    }
    EXPECT_GT(resumed.timings().warm_starts, 0);
    EXPECT_EQ(io::packing_csv(whole), io::packing_csv(resumed));
    EXPECT_EQ(io::contacts_csv(whole), io::contacts_csv(resumed));
}

}  // namespace
}  // namespace cylpack
