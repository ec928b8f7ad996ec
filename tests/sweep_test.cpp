// Tests of `cylpack sweep`: planning (lists, seeds, names, core split, sweep file errors), case
// inspection for resume, aggregation against hand computation, and a tiny end-to-end sweep.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "io/csv.hpp"
#include "support/command.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_results.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cylpack::sweep;
using ::cylpack::testing::read_text;
using ::cylpack::testing::run_captured;
using ::cylpack::testing::write_text;

fs::path fresh_directory(const std::string& name) {
    const fs::path directory = fs::temp_directory_path() / ("cylpack_sweep_test_" + name);
    fs::remove_all(directory);
    fs::create_directories(directory);
    return directory;
}

// All the messages of a SweepError thrown by f, joined; empty when nothing was thrown.
template <class F>
std::string sweep_error_of(F&& f) {
    try {
        f();
    } catch (const SweepError& e) {
        return e.what();
    }
    return "";
}

// ---------------------------------------------------------------------------------------------
// Planning

TEST(SweepPlan, DefaultListIsThePapers) {
    ASSERT_EQ(paper_aspect_ratios.size(), 22u);
    EXPECT_EQ(paper_aspect_ratios.front(), 0.15);
    EXPECT_EQ(paper_aspect_ratios.back(), 5.5);
    EXPECT_TRUE(std::is_sorted(paper_aspect_ratios.begin(), paper_aspect_ratios.end()));
    const SweepSettings settings;
    EXPECT_EQ(settings.aspect_ratios.size(), 22u);
}

TEST(SweepPlan, AspectRatioListParses) {
    EXPECT_EQ(parse_aspect_ratio_list("0.15,0.25, 1 ,5.5", "--aspect-ratios"),
              (std::vector<double>{0.15, 0.25, 1.0, 5.5}));
    EXPECT_EQ(parse_aspect_ratio_list("2", "--aspect-ratios"), std::vector<double>{2.0});
}

TEST(SweepPlan, AspectRatioListErrorsNameTheItem) {
    const std::string e =
        sweep_error_of([] { parse_aspect_ratio_list("0.5,abc,,-1,0.5", "--aspect-ratios"); });
    EXPECT_NE(e.find("'abc' is not a number"), std::string::npos) << e;
    EXPECT_NE(e.find("an empty item"), std::string::npos) << e;
    EXPECT_NE(e.find("-1: an aspect ratio must be a positive number"), std::string::npos) << e;
    EXPECT_NE(e.find("0.5 is listed twice"), std::string::npos) << e;
    EXPECT_NE(e.find("--aspect-ratios"), std::string::npos) << e;
}

TEST(SweepPlan, SeedsAreDeterministicAndDistinct) {
    EXPECT_EQ(replica_seed(7, 0), 7);  // replica 0 reproduces `pour --seed 7`
    std::set<std::int64_t> seeds;
    for (int k = 0; k < 50; ++k) {
        const std::int64_t s = replica_seed(7, k);
        EXPECT_EQ(s, replica_seed(7, k));
        EXPECT_GE(s, 0);
        EXPECT_LT(s, std::int64_t{1} << 31);
        seeds.insert(s);
    }
    EXPECT_EQ(seeds.size(), 50u);
    EXPECT_NE(replica_seed(7, 1), replica_seed(8, 1));
    // Pinned, so that a change of the derivation (which would orphan finished sweeps) is seen.
    const std::int64_t pinned = replica_seed(1, 1);
    EXPECT_EQ(pinned, 1962848292) << "replica seed derivation changed: " << pinned;
}

TEST(SweepPlan, CaseNames) {
    EXPECT_EQ(case_name(0.15, 0), "ar0.15");
    EXPECT_EQ(case_name(1.0, 0), "ar1.0");
    EXPECT_EQ(case_name(5.0, 0), "ar5.0");
    EXPECT_EQ(case_name(0.875, 2), "ar0.875_r2");
    EXPECT_EQ(format_aspect_ratio(0.375), "0.375");
}

TEST(SweepPlan, CoreSplit) {
    // Defaults: cases first, never more than the cores.
    auto s = split_cores(16, 22, std::nullopt, std::nullopt);
    EXPECT_EQ(s.jobs, 16);
    EXPECT_EQ(s.threads, 1);
    s = split_cores(16, 3, std::nullopt, std::nullopt);
    EXPECT_EQ(s.jobs, 3);
    EXPECT_EQ(s.threads, 5);
    EXPECT_LE(s.jobs * s.threads, 16);
    s = split_cores(2, 0, std::nullopt, std::nullopt);
    EXPECT_EQ(s.jobs, 1);
    EXPECT_EQ(s.threads, 2);
    // One given: the other fills the cores.
    s = split_cores(8, 22, 2, std::nullopt);
    EXPECT_EQ(s.threads, 4);
    s = split_cores(8, 22, std::nullopt, 3);
    EXPECT_EQ(s.jobs, 2);
    s = split_cores(8, 1, std::nullopt, 2);
    EXPECT_EQ(s.jobs, 1);
    // Both given: taken as asked, flagged when oversubscribed.
    s = split_cores(2, 22, 2, 2);
    EXPECT_EQ(s.jobs * s.threads, 4);
    EXPECT_TRUE(s.oversubscribed);
    EXPECT_FALSE(split_cores(4, 22, 2, 2).oversubscribed);
}

TEST(SweepPlan, CasesCarrySeedsNamesAndOverrides) {
    SweepSettings settings;
    settings.aspect_ratios = {0.5, 2.0};
    settings.replicas = 2;
    settings.base_seed = 11;
    settings.overrides = {{"particles.count=100", "--set particles.count=100"}};
    const SweepPlan plan = plan_sweep(settings);
    ASSERT_EQ(plan.cases.size(), 4u);
    EXPECT_EQ(plan.cases[0].name, "ar0.5");
    EXPECT_EQ(plan.cases[1].name, "ar0.5_r1");
    EXPECT_EQ(plan.cases[2].name, "ar2.0");
    EXPECT_EQ(plan.cases[0].seed, 11);
    EXPECT_EQ(plan.cases[1].seed, replica_seed(11, 1));
    EXPECT_EQ(plan.cases[3].seed, plan.cases[1].seed);  // same replica, same seed at every L/D
    for (const auto& c : plan.cases) {
        EXPECT_EQ(c.config.particles.count, 100);
        EXPECT_EQ(c.config.particles.aspect_ratio, c.aspect_ratio);
        EXPECT_EQ(c.config.run.seed, c.seed);
        EXPECT_GT(c.time_step, 0.0);
        EXPECT_EQ(c.overrides.front(), "particles.count=100");
    }
    // Thinner disks need a smaller step, so cost more per particle.
    EXPECT_GT(plan.cases[0].cost, plan.cases[2].cost);
}

// One replica planned alone is the case a sweep with that many replicas plans for it.
TEST(SweepPlan, OneReplicaAloneIsTheSweepsCase) {
    SweepSettings settings;
    settings.aspect_ratios = {0.5, 2.0};
    settings.base_seed = 11;
    settings.overrides = {{"particles.count=100", "--set particles.count=100"}};
    const SweepCase alone = plan_replica(settings, 2.0, 3);
    settings.replicas = 4;
    const SweepPlan plan = plan_sweep(settings);
    const SweepCase& in_sweep = plan.cases.at(7);
    EXPECT_EQ(alone.name, "ar2.0_r3");
    EXPECT_EQ(alone.name, in_sweep.name);
    EXPECT_EQ(alone.replica, 3);
    EXPECT_EQ(alone.seed, replica_seed(11, 3));
    EXPECT_EQ(alone.seed, in_sweep.seed);
    EXPECT_EQ(alone.overrides, in_sweep.overrides);
    EXPECT_EQ(cylpack::to_toml(alone.config), cylpack::to_toml(in_sweep.config));
    EXPECT_EQ(alone.time_step, in_sweep.time_step);
}

TEST(SweepPlan, ReservedAndInvalidOverridesAreRefusedWithTheirOrigin) {
    SweepSettings settings;
    settings.aspect_ratios = {1.0};
    settings.overrides = {{"run.seed=3", "s.toml:9:1"}, {"particles.aspect_ratio=2", "--set x"}};
    std::string e = sweep_error_of([&] { plan_sweep(settings); });
    EXPECT_NE(e.find("s.toml:9:1: run.seed is set by the sweep"), std::string::npos) << e;
    EXPECT_NE(e.find("--aspect-ratios"), std::string::npos) << e;

    settings.overrides = {{"particles.count=-5", "s.toml:4:3"}};
    e = sweep_error_of([&] { plan_sweep(settings); });
    EXPECT_NE(e.find("s.toml:4:3 (set particles.count=-5)"), std::string::npos) << e;

    settings.overrides = {};
    settings.aspect_ratios = {0.01};
    settings.aspect_ratios_origin = "--aspect-ratios";
    e = sweep_error_of([&] { plan_sweep(settings); });
    EXPECT_NE(e.find("--aspect-ratios: L/D 0.01"), std::string::npos) << e;
}

TEST(SweepFile, ParsesEveryKey) {
    const SweepFile f = parse_sweep_file(R"([sweep]
base = "case.toml"
aspect_ratios = [0.5, 1, 2.5]
replicas = 3
seed = 4
jobs = 2
threads = 1
out = "runs/x"
report = false
[set]
particles.count = 500
box.width_x = 0.1
output.vtk_frames = false
)",
                                         "s.toml", "/cases");
    ASSERT_TRUE(f.base);
    EXPECT_EQ(f.base->value, fs::path("/cases/case.toml"));
    ASSERT_TRUE(f.aspect_ratios);
    EXPECT_EQ(f.aspect_ratios->value, (std::vector<double>{0.5, 1.0, 2.5}));
    EXPECT_EQ(f.replicas->value, 3);
    EXPECT_EQ(f.seed->value, 4);
    EXPECT_EQ(f.jobs->value, 2);
    EXPECT_EQ(f.threads->value, 1);
    EXPECT_EQ(f.out->value, "runs/x");
    EXPECT_FALSE(f.report->value);
    ASSERT_EQ(f.overrides.size(), 3u);
    EXPECT_EQ(f.overrides[0].value, "particles.count=500");
    EXPECT_EQ(f.overrides[0].origin, "s.toml:11:19");
    EXPECT_EQ(f.overrides[1].value, "box.width_x=0.1");
    EXPECT_EQ(f.overrides[2].value, "output.vtk_frames=false");
}

// A directory opens as an empty stream, which parsed as the default sweep (the paper's 22 L/D).
TEST(SweepFile, DirectoryIsNotASweepFile) {
    const fs::path directory = fresh_directory("sweep_file_is_a_directory");
    const std::string error = sweep_error_of([&] { load_sweep_file(directory); });
    EXPECT_NE(error.find(directory.string() + ": is a directory, not a sweep file"),
              std::string::npos)
        << error;
}

TEST(SweepFile, ErrorsNameFileLineAndKey) {
    const std::string e = sweep_error_of([] {
        parse_sweep_file(R"([sweep]
replica = 3
aspect_ratios = [0.5, "x", 0.5, -2]
jobs = 0
seed = "one"
[sets]
a = 1
)",
                         "s.toml", ".");
    });
    EXPECT_NE(e.find("s.toml:2:1: unknown key 'sweep.replica'; did you mean 'sweep.replicas'?"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("s.toml:3:23: sweep.aspect_ratios: expected a number, got a string"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("0.5 is listed twice"), std::string::npos) << e;
    EXPECT_NE(e.find("-2: an aspect ratio must be a positive number"), std::string::npos) << e;
    EXPECT_NE(e.find("s.toml:4:1: sweep.jobs = 0: must be >= 1"), std::string::npos) << e;
    EXPECT_NE(e.find("s.toml:5:1: sweep.seed: expected an integer, got a string"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("s.toml:6:2: unknown table 'sets'"), std::string::npos) << e;
    EXPECT_NE(
        sweep_error_of([] { parse_sweep_file("[sweep\n", "bad.toml", "."); }).find("bad.toml:1:"),
        std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Resume: what a case directory holds

cylpack::Config small_config() {
    cylpack::Config c;
    c.particles.count = 60;
    return c;
}

TEST(SweepResume, CaseStatesFromTheFiles) {
    const fs::path d = fresh_directory("states");
    const cylpack::Config planned = small_config();
    EXPECT_EQ(inspect_case(d / "absent", planned).state, CaseState::fresh);
    write_text(d / "checkpoint.bin", "x");
    EXPECT_EQ(inspect_case(d, planned).state, CaseState::resume);
    write_text(d / "summary.json", "{\"settle_reason\": \"sett");  // half a file: not complete
    EXPECT_EQ(inspect_case(d, planned).state, CaseState::resume);
    write_text(d / "summary.json", R"({"settle_reason": "time limit", "steps": 10})");
    EXPECT_EQ(inspect_case(d, planned).state, CaseState::analyze);
    EXPECT_EQ(inspect_case(d, planned).settle_reason, "time limit");
    write_text(d / "analysis.json", R"({"packing": {"packing_density": 0.6}})");
    EXPECT_EQ(inspect_case(d, planned).state, CaseState::done);
    write_text(d / "summary.json", R"({"settle_reason": "error", "error": "NaN", "steps": 3})");
    const CaseInspection failed = inspect_case(d, planned);
    EXPECT_EQ(failed.state, CaseState::failed);
    EXPECT_EQ(failed.detail, "NaN");
}

TEST(SweepResume, RecordedCoreSecondsFromTheSummary) {
    const fs::path d = fresh_directory("core_seconds");
    const cylpack::Config planned = small_config();
    write_text(d / "summary.json", R"({"settle_reason": "settled", "steps": 10, "wall_time": 12.5,
        "threads": 2, "wall_time_covers_every_session": true})");
    EXPECT_DOUBLE_EQ(inspect_case(d, planned).core_seconds, 25.0);
    // A resumed run whose earlier sessions' time was lost gives no rate.
    write_text(d / "summary.json", R"({"settle_reason": "settled", "steps": 10, "wall_time": 12.5,
        "threads": 2, "wall_time_covers_every_session": false})");
    EXPECT_EQ(inspect_case(d, planned).core_seconds, 0.0);
}

// The ETA by hand: seconds per unit of cost times the cost left, over the jobs.
TEST(SweepResume, EtaPrefersThisRunsFreshCasesThenAnyThenEarlierOnes) {
    EtaCase fresh_here{2.0, false, true, true, 10.0, 0.0};    // 5 s per unit of cost
    EtaCase resumed_here{1.0, false, true, false, 1.0, 0.0};  // 1 s per unit
    EtaCase earlier{2.0, false, false, false, 0.0, 8.0};      // 8 core-s: 2 s per unit at 2 threads
    EtaCase left{4.0, true, false, false, 0.0, 0.0};
    EXPECT_DOUBLE_EQ(estimate_seconds_left({fresh_here, resumed_here, earlier, left}, 2, 1),
                     5.0 * 4.0 / 2.0);
    EXPECT_DOUBLE_EQ(estimate_seconds_left({resumed_here, earlier, left}, 2, 1), 1.0 * 4.0 / 2.0);
    EXPECT_DOUBLE_EQ(estimate_seconds_left({earlier, left}, 2, 2), 8.0 / 2.0 / 2.0 * 4.0 / 2.0);
    EXPECT_TRUE(std::isnan(estimate_seconds_left({left}, 1, 1)));
    EXPECT_EQ(estimate_seconds_left({earlier}, 1, 1), 0.0);
}

TEST(SweepResume, AnotherConfigIsReported) {
    const fs::path d = fresh_directory("mismatch");
    cylpack::Config there = small_config();
    there.run.max_time = 99.0;  // a pacing key: ignored
    there.run.threads = 7;      // ignored
    there.output.directory = "elsewhere";
    write_text(d / "config.toml", cylpack::to_toml(there));
    EXPECT_TRUE(inspect_case(d, small_config()).config_differences.empty());
    there.particles.count = 61;
    write_text(d / "config.toml", cylpack::to_toml(there));
    const auto differences = inspect_case(d, small_config()).config_differences;
    ASSERT_EQ(differences.size(), 1u);
    EXPECT_EQ(differences[0], "particles.count: 61 there, 60 in the sweep");
}

// ---------------------------------------------------------------------------------------------
// Aggregation

TEST(SweepAggregate, FlattensNumbersOnly) {
    const auto json = nlohmann::ordered_json::parse(R"({
        "units": {"length": "m"}, "run": {"directory": "x", "particle_count": 5},
        "packing": {"packing_density": 0.6, "ok": true},
        "coordination": {"mean": 6.5, "count_by_coordination": [1, 2]},
        "excluded_volume_ratio": {"spherocylinder_7c_total_length": null},
        "orientation": {"slab": {"chi": 0.3, "chi_form": "oblate"}},
        "stacks": [{"delta_cr_over_R": 0.05, "stack_count": 2}, {"delta_cr_over_R": 0.1, "stack_count": 4}]
    })");
    const auto flat = flatten_scalars(json);
    const std::vector<std::pair<std::string, double>> expected{
        {"run.particle_count", 5},
        {"packing.packing_density", 0.6},
        {"packing.ok", 1},
        {"coordination.mean", 6.5},
        {"orientation.slab.chi", 0.3},
        {"stacks.delta_cr_0.05R.stack_count", 2},
        {"stacks.delta_cr_0.1R.stack_count", 4}};
    EXPECT_EQ(flat, expected);
}

TEST(SweepAggregate, SpreadByHand) {
    const Spread s = spread({1.0, 2.0, 4.0});
    EXPECT_EQ(s.n, 3);
    EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3.0);
    // sum of squares about 7/3: (16 + 1 + 25)/9 = 42/9; / (n - 1) = 21/9
    EXPECT_DOUBLE_EQ(s.standard_deviation, std::sqrt(21.0 / 9.0));
    const Spread one = spread({5.0, std::nan("")});
    EXPECT_EQ(one.n, 1);
    EXPECT_EQ(one.mean, 5.0);
    EXPECT_TRUE(std::isnan(one.standard_deviation));
}

// Fake finished cases: two replicas at L/D 0.5, one at 2.0.
void write_fake_case(const fs::path& d, double density, double cn, double stacks,
                     const std::string& reason, double wall) {
    fs::create_directories(d);
    write_text(d / "analysis.json",
               "{\"units\": {\"length\": \"m\"}, \"packing\": {\"packing_density\": " +
                   std::to_string(density) + ", \"porosity\": " + std::to_string(1 - density) +
                   "}, \"coordination\": {\"mean\": " + std::to_string(cn) +
                   "}, \"stacks\": [{\"delta_cr_over_R\": 0.1, \"stack_count\": " +
                   std::to_string(stacks) + "}]}");
    write_text(d / "summary.json",
               "{\"settle_reason\": \"" + reason +
                   "\", \"steps\": 100, \"wall_time\": " + std::to_string(wall) +
                   ", \"source_revision\": \"abc123" + reason.substr(0, 1) + "\"}");
}

double field(const cylpack::io::CsvTable& table, std::size_t row, const std::string& column) {
    for (std::size_t k = 0; k < table.header.fields.size(); ++k)
        if (table.header.fields[k] == column) {
            const std::string& text = table.rows.at(row).fields.at(k);
            return text.empty() ? std::nan("") : std::stod(text);
        }
    ADD_FAILURE() << "no column " << column;
    return std::nan("");
}

TEST(SweepAggregate, MeanAndSpreadPerAspectRatio) {
    const fs::path d = fresh_directory("aggregate");
    write_fake_case(d / "ar0.5", 0.60, 6.0, 3, "settled", 10);
    write_fake_case(d / "ar0.5_r1", 0.64, 7.0, 5, "time limit", 20);
    write_fake_case(d / "ar2.0", 0.55, 8.0, 0, "settled", 30);
    std::vector<CaseScalars> cases{read_case_scalars(d / "ar2.0", 2.0, 0, 1),
                                   read_case_scalars(d / "ar0.5", 0.5, 0, 1),
                                   read_case_scalars(d / "ar0.5_r1", 0.5, 1, 99)};
    const auto table = cylpack::io::parse_csv(sweep_csv(cases));
    ASSERT_EQ(table.rows.size(), 2u);
    EXPECT_EQ(field(table, 0, "aspect_ratio"), 0.5);  // ascending L/D
    EXPECT_EQ(field(table, 0, "cases"), 2);
    EXPECT_EQ(field(table, 0, "settled"), 1);
    EXPECT_NEAR(field(table, 0, "packing.packing_density.mean"), 0.62, 1e-12);
    // std of {0.60, 0.64} with n - 1: |0.64 - 0.60| / sqrt(2)
    EXPECT_NEAR(field(table, 0, "packing.packing_density.std"), 0.04 / std::sqrt(2.0), 1e-12);
    EXPECT_EQ(field(table, 0, "packing.packing_density.n"), 2);
    EXPECT_NEAR(field(table, 0, "coordination.mean.mean"), 6.5, 1e-12);
    EXPECT_NEAR(field(table, 0, "stacks.delta_cr_0.1R.stack_count.mean"), 4.0, 1e-12);
    EXPECT_NEAR(field(table, 0, "pour.wall_time.mean"), 15.0, 1e-12);
    EXPECT_NEAR(field(table, 0, "pour.settled.mean"), 0.5, 1e-12);
    EXPECT_EQ(field(table, 1, "aspect_ratio"), 2.0);
    EXPECT_NEAR(field(table, 1, "packing.porosity.mean"), 0.45, 1e-12);
    EXPECT_TRUE(std::isnan(field(table, 1, "packing.porosity.std")));  // n = 1
    EXPECT_EQ(field(table, 1, "packing.porosity.n"), 1);

    const auto per_case = cylpack::io::parse_csv(sweep_cases_csv(cases));
    ASSERT_EQ(per_case.rows.size(), 3u);
    EXPECT_EQ(per_case.rows[0].fields[0], "ar0.5");
    EXPECT_EQ(per_case.rows[1].fields[0], "ar0.5_r1");
    EXPECT_EQ(per_case.rows[1].fields[3], "99");
    EXPECT_EQ(per_case.header.fields[5], "source_revision");
    EXPECT_EQ(per_case.rows[1].fields[5], "abc123t");  // the summary's, per case ("time limit")
    EXPECT_EQ(per_case.rows[2].fields[5], "abc123s");
    EXPECT_EQ(per_case.rows[2].fields[0], "ar2.0");
}

// A failed case is listed in both tables (it was only in sweep.json): in sweep_cases.csv with its
// state and failure and no numbers, in sweep.csv as counted under `failed` at its L/D, with a row
// of its own where it is the only case, and never in the means, which stay the done cases' own
// (the hand-written 0.60 at L/D 0.5).
TEST(SweepAggregate, FailedCasesAreListedWithTheirState) {
    const fs::path d = fresh_directory("aggregate_failed");
    write_fake_case(d / "ar0.5", 0.60, 6.0, 3, "settled", 10);
    fs::create_directories(d / "ar0.5_r1");
    write_text(
        d / "ar0.5_r1" / "summary.json",
        R"({"settle_reason": "error", "error": "NaN", "steps": 3, "source_revision": "r1"})");
    fs::create_directories(d / "ar2.0");  // a pour that ended without summary.json
    std::vector<CaseScalars> cases{
        read_case_scalars(d / "ar0.5", 0.5, 0, 1),
        failed_case_scalars(d / "ar0.5_r1", 0.5, 1, 7, "NaN"),
        failed_case_scalars(d / "ar2.0", 2.0, 0, 1, "pour: exit status 1")};
    const auto table = cylpack::io::parse_csv(sweep_csv(cases));
    ASSERT_EQ(table.rows.size(), 2u);
    EXPECT_EQ(field(table, 0, "aspect_ratio"), 0.5);
    EXPECT_EQ(field(table, 0, "cases"), 1);
    EXPECT_EQ(field(table, 0, "failed"), 1);
    EXPECT_NEAR(field(table, 0, "packing.packing_density.mean"), 0.60, 1e-12);
    EXPECT_EQ(field(table, 0, "packing.packing_density.n"), 1);
    EXPECT_EQ(field(table, 1, "aspect_ratio"), 2.0);
    EXPECT_EQ(field(table, 1, "cases"), 0);
    EXPECT_EQ(field(table, 1, "failed"), 1);
    EXPECT_TRUE(std::isnan(field(table, 1, "packing.packing_density.mean")));

    const auto per_case = cylpack::io::parse_csv(sweep_cases_csv(cases));
    ASSERT_EQ(per_case.rows.size(), 3u);
    const auto text = [&](std::size_t row, const std::string& column) {
        for (std::size_t k = 0; k < per_case.header.fields.size(); ++k)
            if (per_case.header.fields[k] == column) return per_case.rows.at(row).fields.at(k);
        ADD_FAILURE() << "no column " << column;
        return std::string();
    };
    EXPECT_EQ(text(0, "name"), "ar0.5");
    EXPECT_EQ(text(0, "state"), "done");
    EXPECT_EQ(text(1, "name"), "ar0.5_r1");
    EXPECT_EQ(text(1, "state"), "failed");
    EXPECT_EQ(text(1, "failure"), "NaN");
    EXPECT_EQ(text(1, "settle_reason"), "error");
    EXPECT_EQ(text(1, "source_revision"), "r1");
    EXPECT_EQ(text(1, "seed"), "7");
    EXPECT_EQ(text(1, "packing.packing_density"), "");
    EXPECT_EQ(text(2, "name"), "ar2.0");
    EXPECT_EQ(text(2, "state"), "failed");
    EXPECT_EQ(text(2, "failure"), "pour: exit status 1");
}

// ---------------------------------------------------------------------------------------------
// End to end: two aspect ratios of 60 cylinders for 0.35 s of simulated time each

const std::string tiny_sets =
    "--set particles.count=60 --set box.width_x=0.035 --set box.width_y=0.035 "
    "--set box.height=0.25 --set run.max_time=0.35 --set output.vtk_frames=false "
    "--set run.checkpoint_interval=0.1 ";

cylpack::testing::CommandResult sweep(const fs::path& out, const std::string& extra) {
    return run_captured(
        CYLPACK_BINARY,
        "sweep --aspect-ratios 0.5,1 " + tiny_sets + "--out '" + out.string() + "' " + extra,
        out.string() + "_capture");
}

TEST(SweepCommand, TinySweepRunsResumesAndReports) {
    const fs::path root = fresh_directory("e2e");
    const fs::path out = root / "sweep";
    auto first = sweep(out, "");
    ASSERT_EQ(first.status, 0) << first.out << first.err;
    for (const char* name : {"ar0.5", "ar1.0"}) {
        for (const char* file : {"summary.json", "analysis.json", "rdf.csv", "sweep_child.log"})
            EXPECT_TRUE(fs::exists(out / name / file)) << name << "/" << file;
        // The analysis child keeps to the case's threads (OMP_NUM_THREADS), as its pour does
        // (--threads, which the pour's log states).
        const std::string log = read_text(out / name / "sweep_child.log");
        const std::size_t inserted = log.find("inserted ");
        ASSERT_NE(inserted, std::string::npos) << log;
        // "1 thread", "2 threads".
        const std::size_t threads_at = log.find(" thread", inserted);
        ASSERT_NE(threads_at, std::string::npos) << log;
        const std::size_t number_at = log.rfind(' ', threads_at - 1) + 1;
        const std::string threads = log.substr(number_at, threads_at - number_at);
        const std::string word = threads == "1" ? " thread\n" : " threads\n";
        EXPECT_NE(log.find(" s, " + threads + word), std::string::npos) << threads << "\n" << log;
    }
    const auto table = cylpack::io::parse_csv(read_text(out / "sweep.csv"));
    ASSERT_EQ(table.rows.size(), 2u);
    EXPECT_EQ(field(table, 0, "aspect_ratio"), 0.5);
    EXPECT_EQ(field(table, 1, "aspect_ratio"), 1.0);
    for (std::size_t r = 0; r < 2; ++r) {
        const double density = field(table, r, "packing.packing_density.mean");
        EXPECT_GT(density, 0.3);
        EXPECT_LT(density, 0.8);
        EXPECT_GT(field(table, r, "coordination.mean.mean"), 0.0);
    }
    const auto manifest = nlohmann::json::parse(read_text(out / "sweep.json"));
    ASSERT_EQ(manifest["cases"].size(), 2u);
    EXPECT_EQ(manifest["cases"][0]["state"], "done");
    EXPECT_NE(first.out.find("[2 done | 0 running | 0 left | 0 failed]"), std::string::npos)
        << first.out;

    // The report, when matplotlib is there (Debian's python3-matplotlib).
    const bool have_matplotlib =
        std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
    if (have_matplotlib) {
        for (const char* figure :
             {"fig04a_packing_density.png", "fig04b_porosity_sphericity.png",
              "fig05_excluded_volume.png", "fig06_coordination.png", "fig07_contact_scenarios.png",
              "fig08_rdf.png", "fig09_theta_z.png", "fig10_chi.png", "fig12_stacks_vs_ld.png",
              "fig14_force_pdf.png", "index.html"})
            EXPECT_TRUE(fs::exists(out / "report" / figure)) << figure << "\n" << first.out;
    } else {
        // Only the figure checks are skipped (GTEST_SKIP would skip the resume checks below).
        std::cout << "figure checks skipped: /usr/bin/python3 cannot import matplotlib "
                     "(Debian's python3-matplotlib)"
                  << std::endl;
    }

    // Run again: nothing reruns; the finished cases' files are untouched.
    const auto summary_time = fs::last_write_time(out / "ar0.5" / "summary.json");
    const auto analysis_time = fs::last_write_time(out / "ar1.0" / "analysis.json");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto second = sweep(out, "--no-report");
    ASSERT_EQ(second.status, 0) << second.out << second.err;
    EXPECT_NE(second.out.find("2 done, 0 to run"), std::string::npos) << second.out;
    EXPECT_EQ(second.out.find("started"), std::string::npos) << second.out;
    EXPECT_EQ(fs::last_write_time(out / "ar0.5" / "summary.json"), summary_time);
    EXPECT_EQ(fs::last_write_time(out / "ar1.0" / "analysis.json"), analysis_time);

    // An interrupted pour (checkpoint.bin, no summary.json) resumes from its checkpoint, and a
    // pour without analysis is only analysed.
    const std::string packing_before = read_text(out / "ar1.0" / "packing.csv");
    fs::remove(out / "ar1.0" / "summary.json");
    fs::remove(out / "ar1.0" / "analysis.json");
    fs::remove(out / "ar0.5" / "analysis.json");
    auto third = sweep(out, "--no-report");
    ASSERT_EQ(third.status, 0) << third.out << third.err;
    EXPECT_NE(third.out.find("ar1.0 resuming"), std::string::npos) << third.out;
    EXPECT_NE(third.out.find("ar0.5 analysing"), std::string::npos) << third.out;
    // Before either ends, the ETA comes from the wall time ar0.5's summary.json recorded.
    EXPECT_EQ(third.out.find("ETA unknown"), std::string::npos) << third.out;
    EXPECT_EQ(fs::last_write_time(out / "ar0.5" / "summary.json"), summary_time);
    EXPECT_TRUE(fs::exists(out / "ar1.0" / "analysis.json"));
    const std::string child_log = read_text(out / "ar1.0" / "sweep_child.log");
    EXPECT_NE(child_log.find("pour --resume"), std::string::npos) << child_log;
    // --no-report reaches the case's pour: no report of its own either.
    EXPECT_NE(child_log.find("--no-report\n", child_log.find("pour --resume")), std::string::npos)
        << child_log;
    // The checkpoint was the end state, so the resumed run ends where the first one did.
    EXPECT_EQ(read_text(out / "ar1.0" / "packing.csv"), packing_before);

    // A different physics config in the same directory is refused before anything runs.
    auto other = run_captured(CYLPACK_BINARY,
                              "sweep --aspect-ratios 0.5,1 " + tiny_sets +
                                  "--set particles.density=2000 --out '" + out.string() + "'",
                              out.string() + "_capture");
    EXPECT_EQ(other.status, 2);  // an input error (DESIGN.md)
    EXPECT_NE(other.err.find("particles.density: 2500 there, 2000 in the sweep"), std::string::npos)
        << other.err;
}

TEST(SweepCommand, DryRunListsCasesAndSplit) {
    const fs::path root = fresh_directory("dry");
    const auto r = run_captured(
        CYLPACK_BINARY,
        "sweep --replicas 2 --jobs 1 --threads 1 --dry-run --out '" + (root / "s").string() + "'",
        (root / "c").string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("44 cases (22 L/D x 2 replicas"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ar0.15,0.15,0,1,fresh"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ar5.5_r1,5.5,1,"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1 job x 1 thread"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(root / "s"));
}

// A directory holding more replicas at one L/D than the sweep plans (an earlier `--replicas 2`
// there): the done one with the planned config is counted in sweep.csv and the manifest, the
// others are named with the reason and left out. The cases are written by hand (config.toml from
// the plan, summary.json, analysis.json), so nothing pours; the expected mean and spread are the
// hand-computed ones of the written densities.
TEST(SweepCommand, ReplicasBeyondThePlanFoundDoneAreCounted) {
    const fs::path out = fresh_directory("extra") / "sweep";
    SweepSettings settings;
    settings.aspect_ratios = {1.0};
    settings.replicas = 3;
    for (const char* set :
         {"particles.count=60", "box.width_x=0.035", "box.width_y=0.035", "box.height=0.25"})
        settings.overrides.push_back({set, std::string("--set ") + set});
    const SweepPlan plan = plan_sweep(settings);
    ASSERT_EQ(plan.cases.size(), 3u);
    const auto write_case = [&](const std::string& name, const cylpack::Config& config,
                                double density) {
        fs::create_directories(out / name);
        write_text(out / name / "config.toml", cylpack::to_toml(config));
        write_text(out / name / "summary.json", R"({"settle_reason": "settled", "steps": 10})");
        write_text(out / name / "analysis.json",
                   "{\"packing\": {\"packing_density\": " + std::to_string(density) + "}}");
    };
    write_case("ar1.0", plan.cases[0].config, 0.60);
    write_case("ar1.0_r1", plan.cases[1].config, 0.64);  // replica 1's config: counted
    write_case("ar1.0_r2", plan.cases[0].config, 0.70);  // replica 0's seed: another config
    fs::create_directories(out / "ar1.0_r4");
    write_text(out / "ar1.0_r4" / "checkpoint.bin", "x");  // not done
    write_case("ar1.0_r01", plan.cases[1].config, 0.70);   // no case's name
    write_case("ar2.0_r1", plan.cases[1].config, 0.70);    // an L/D not in the sweep

    const auto r = run_captured(
        CYLPACK_BINARY,
        "sweep --aspect-ratios 1 " + tiny_sets + "--no-report --out '" + out.string() + "'",
        out.string() + "_capture");
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("1 done, 0 to run"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1 more replica found done in " + out.string() +
                         ", counted in the tables: ar1.0_r1\n"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("not counted: ar1.0_r2: another config (run.seed: 1 there, " +
                         std::to_string(plan.cases[2].seed) + " in the sweep)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("not counted: ar1.0_r4: resume, not done (run it with --replicas 5)"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("r01"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("ar2.0"), std::string::npos) << r.out;

    const auto table = cylpack::io::parse_csv(read_text(out / "sweep.csv"));
    ASSERT_EQ(table.rows.size(), 1u);
    EXPECT_EQ(field(table, 0, "cases"), 2.0);
    EXPECT_EQ(field(table, 0, "packing.packing_density.n"), 2.0);
    EXPECT_NEAR(field(table, 0, "packing.packing_density.mean"), 0.62, 1e-12);
    EXPECT_NEAR(field(table, 0, "packing.packing_density.std"), std::sqrt(2 * 0.02 * 0.02), 1e-12);
    const auto per_case = cylpack::io::parse_csv(read_text(out / "sweep_cases.csv"));
    ASSERT_EQ(per_case.rows.size(), 2u);
    EXPECT_EQ(per_case.rows[1].fields[0], "ar1.0_r1");
    const auto manifest = nlohmann::json::parse(read_text(out / "sweep.json"));
    EXPECT_EQ(manifest["replicas"], 1);
    ASSERT_EQ(manifest["cases"].size(), 2u);
    EXPECT_EQ(manifest["cases"][0]["planned"], true);
    EXPECT_EQ(manifest["cases"][1]["name"], "ar1.0_r1");
    EXPECT_EQ(manifest["cases"][1]["planned"], false);
    EXPECT_EQ(manifest["cases"][1]["seed"], plan.cases[1].seed);
    EXPECT_EQ(manifest["cases"][1]["state"], "done");

    EXPECT_EQ(replicas_beyond_plan(out, 1.0, 1), (std::vector<int>{1, 2, 4}));
    EXPECT_EQ(replicas_beyond_plan(out, 1.0, 2), (std::vector<int>{2, 4}));
    EXPECT_EQ(replicas_beyond_plan(out, 2.0, 1), (std::vector<int>{1}));
    EXPECT_TRUE(replicas_beyond_plan(out / "absent", 1.0, 1).empty());
}

// A bad sweep file is an input error: exit status 2 (DESIGN.md, "Exit codes of every command").
TEST(SweepCommand, BadSweepFileExitsWithTwo) {
    const fs::path root = fresh_directory("badfile");
    write_text(root / "s.toml", "[sweep]\nreplicas = 0\n");
    const auto r = run_captured(CYLPACK_BINARY, "sweep '" + (root / "s.toml").string() + "'",
                                (root / "c").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("s.toml:2:1: sweep.replicas = 0: must be >= 1"), std::string::npos)
        << r.err;
}

// A second sweep into a directory whose sweep.lock another process holds (this test, with the
// same flock(2) any sweep takes) is refused with exit status 2 before it runs a case, naming the
// directory.
TEST(SweepCommand, SecondSweepInTheSameDirectoryIsRefused) {
    const fs::path out = fresh_directory("locked") / "sweep";
    fs::create_directories(out);
    const int held = open((out / "sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(held, 0);
    ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);
    const auto r = sweep(out, "--no-report");
    close(held);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("another sweep is running in " + out.string()), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out / "ar0.5")) << r.out;
}

// Through the command: a sweep whose one case failed in an earlier invocation (summary.json says
// the run stopped on an error) and whose other is done. Nothing pours; the exit status is 1 (a
// case failed: a run that failed, DESIGN.md), and both tables list the failed case (before, only
// sweep.json did). The cases are written by hand from the plan, as in
// ReplicasBeyondThePlanFoundDoneAreCounted.
TEST(SweepCommand, FailedCasesAreInBothTables) {
    const fs::path out = fresh_directory("failed_tables") / "sweep";
    SweepSettings settings;
    settings.aspect_ratios = {0.5, 1.0};
    for (const char* set :
         {"particles.count=60", "box.width_x=0.035", "box.width_y=0.035", "box.height=0.25",
          "run.max_time=0.35", "output.vtk_frames=false", "run.checkpoint_interval=0.1"})
        settings.overrides.push_back({set, std::string("--set ") + set});
    const SweepPlan plan = plan_sweep(settings);
    ASSERT_EQ(plan.cases.size(), 2u);
    for (const auto& c : plan.cases) {
        fs::create_directories(out / c.name);
        write_text(out / c.name / "config.toml", cylpack::to_toml(c.config));
    }
    write_text(out / "ar0.5" / "summary.json",
               R"({"settle_reason": "error", "error": "overlap too large", "steps": 5})");
    write_text(out / "ar1.0" / "summary.json", R"({"settle_reason": "settled", "steps": 10})");
    write_text(out / "ar1.0" / "analysis.json", R"({"packing": {"packing_density": 0.61}})");

    const auto r = sweep(out, "--no-report");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("1 done, 0 to run, 1 failed before"), std::string::npos) << r.out;
    const auto table = cylpack::io::parse_csv(read_text(out / "sweep.csv"));
    ASSERT_EQ(table.rows.size(), 2u) << read_text(out / "sweep.csv");
    EXPECT_EQ(field(table, 0, "aspect_ratio"), 0.5);
    EXPECT_EQ(field(table, 0, "cases"), 0);
    EXPECT_EQ(field(table, 0, "failed"), 1);
    EXPECT_EQ(field(table, 1, "failed"), 0);
    EXPECT_NEAR(field(table, 1, "packing.packing_density.mean"), 0.61, 1e-12);
    const std::string per_case = read_text(out / "sweep_cases.csv");
    EXPECT_NE(per_case.find("\nar0.5,0.5,0,1,error,,failed,overlap too large,"), std::string::npos)
        << per_case;
    EXPECT_NE(per_case.find("\nar1.0,1,0,1,settled,,done,,"), std::string::npos) << per_case;
}

// A fresh case (nothing to keep: no complete summary.json, no checkpoint) that holds what a pour
// killed before its first checkpoint left, and a summary.json cut short, is poured again: the
// sweep's pour takes --force, which pour needs to overwrite a directory with a summary.json, and
// which clears the old frames. The independent truth is the tiny pour's own settings: no VTK
// frames at all, so any frame in the case afterwards is the old one's.
TEST(SweepCommand, FreshCaseWithLeftoversIsPouredAgain) {
    const fs::path out = fresh_directory("leftovers") / "sweep";
    fs::create_directories(out / "ar1.0" / "frames");
    write_text(out / "ar1.0" / "summary.json", "{\"settle_reason\": \"sett");
    write_text(out / "ar1.0" / "frames" / "particles_000099.vtp", "old frame");
    write_text(out / "ar1.0" / "notes.txt", "mine");
    const auto r = run_captured(
        CYLPACK_BINARY,
        "sweep --aspect-ratios 1 " + tiny_sets + "--no-report --out '" + out.string() + "'",
        out.string() + "_capture");
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("0 done, 1 to run"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(out / "ar1.0" / "analysis.json"));
    EXPECT_FALSE(fs::exists(out / "ar1.0" / "frames")) << "the old run's frames are left";
    EXPECT_EQ(read_text(out / "ar1.0" / "notes.txt"), "mine");
    EXPECT_NE(read_text(out / "ar1.0" / "sweep_child.log").find(" --force --out "),
              std::string::npos);
}

}  // namespace
