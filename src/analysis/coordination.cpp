// Coordination number and contact-scenario fractions (paper section 4.3).
#include "analysis/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "contact/cylinder_cylinder.hpp"
#include "engine/neighbor_grid.hpp"

namespace cylpack::analysis {

std::vector<int> contact_partner_counts(std::span<const ContactRecord> contacts,
                                        std::size_t particle_count) {
    std::vector<std::pair<int, int>> pairs;
    pairs.reserve(contacts.size());
    const auto n = static_cast<long long>(particle_count);
    for (const ContactRecord& c : contacts) {
        if (c.j == wall_id) continue;
        if (c.i < 0 || c.i >= n || c.j < 0 || c.j >= n || c.i == c.j) {
            throw std::invalid_argument("contact (" + std::to_string(c.i) + ", " +
                                        std::to_string(c.j) + ") names no pair of particles 0.." +
                                        std::to_string(n - 1));
        }
        pairs.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<int> counts(particle_count, 0);
    for (const auto& [a, b] : pairs) {
        ++counts[a];
        ++counts[b];
    }
    return counts;
}

CoordinationStatistics coordination_statistics(std::span<const Vec3> positions,
                                               std::span<const ContactRecord> contacts, Slab slab) {
    const std::vector<int> counts = contact_partner_counts(contacts, positions.size());
    CoordinationStatistics s;
    double sum = 0.0, sum_squared = 0.0;
    for (std::size_t k = 0; k < positions.size(); ++k) {
        if (!slab.contains(positions[k].z)) continue;
        const int cn = counts[k];
        ++s.particle_count;
        if (cn == 0) ++s.rattler_count;
        if (static_cast<std::size_t>(cn) >= s.count_by_coordination.size()) {
            s.count_by_coordination.resize(static_cast<std::size_t>(cn) + 1, 0);
        }
        ++s.count_by_coordination[cn];
        sum += cn;
        sum_squared += static_cast<double>(cn) * cn;
    }
    if (s.particle_count > 0) {
        const double n = s.particle_count;
        s.mean_coordination = sum / n;
        s.standard_deviation =
            std::sqrt(std::max(0.0, sum_squared / n - s.mean_coordination * s.mean_coordination));
        for (int c : s.count_by_coordination) s.fraction_by_coordination.push_back(c / n);
    }
    return s;
}

ScenarioFractions scenario_fractions(std::span<const ContactRecord> contacts, Slab slab) {
    ScenarioFractions f;
    for (const ContactRecord& c : contacts) {
        if (c.j == wall_id || !slab.contains(c.point.z)) continue;
        switch (c.scenario) {
            case Scenario::face_face:
                ++f.face_face_count;
                break;
            case Scenario::face_band:
                ++f.face_band_count;
                break;
            case Scenario::face_edge:
                ++f.face_edge_count;
                break;
            case Scenario::band_band_parallel:
                ++f.band_band_parallel_count;
                break;
            case Scenario::band_band_skewed:
                ++f.band_band_skewed_count;
                break;
            case Scenario::band_edge:
                ++f.band_edge_count;
                break;
            case Scenario::edge_edge:
                ++f.edge_edge_count;
                break;
            default:
                ++f.unlabelled_contacts;
                break;
        }
    }
    f.band_band_count = f.band_band_parallel_count + f.band_band_skewed_count;
    f.total_contacts = f.face_face_count + f.face_band_count + f.face_edge_count +
                       f.band_band_count + f.band_edge_count + f.edge_edge_count;
    if (f.total_contacts > 0) {
        const double n = f.total_contacts;
        f.face_face = f.face_face_count / n;
        f.face_band = f.face_band_count / n;
        f.face_edge = f.face_edge_count / n;
        f.band_band = f.band_band_count / n;
        f.band_band_parallel = f.band_band_parallel_count / n;
        f.band_band_skewed = f.band_band_skewed_count / n;
        f.band_edge = f.band_edge_count / n;
        f.edge_edge = f.edge_edge_count / n;
    }
    return f;
}

std::vector<std::optional<double>> mean_coordination_within_gaps(
    std::span<const Cylinder> shapes, std::span<const Pose> poses, double width_x, double width_y,
    Slab slab, std::span<const double> gaps, bool periodic) {
    if (shapes.size() != poses.size())
        throw std::invalid_argument(
            "mean_coordination_within_gaps: " + std::to_string(shapes.size()) + " shapes for " +
            std::to_string(poses.size()) + " poses");
    const std::size_t n = poses.size();
    const auto grown = [&](std::size_t k, double gap) {
        return Cylinder{shapes[k].radius + 0.5 * gap, shapes[k].length + gap};
    };
    // The gaps the box holds (NeighborGrid::build refuses a width below twice the largest
    // cut-off, 2 x 2 bounding radii), and the largest of them, whose candidates serve them all.
    std::vector<bool> held(gaps.size(), false);
    double largest_gap = -1.0;
    for (std::size_t g = 0; g < gaps.size(); ++g) {
        if (!(gaps[g] >= 0.0))
            throw std::invalid_argument("mean_coordination_within_gaps: gap " +
                                        std::to_string(gaps[g]) + " m; it must be >= 0");
        double largest_reach = 0.0;
        for (std::size_t k = 0; k < n; ++k)
            largest_reach = std::max(largest_reach, bounding_radius(grown(k, gaps[g])));
        held[g] = !periodic || 4.0 * largest_reach <= std::min(width_x, width_y);
        if (held[g]) largest_gap = std::max(largest_gap, gaps[g]);
    }
    std::vector<std::optional<double>> means(gaps.size());
    if (largest_gap < 0.0) return means;

    std::vector<Vec3> positions(n);
    std::vector<double> reach(n);
    double top = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        positions[k] = poses[k].position;
        reach[k] = bounding_radius(grown(k, largest_gap));
        top = std::max(top, positions[k].z + reach[k]);
    }
    PeriodicBox box;
    box.low = {0.0, 0.0, 0.0};
    box.high = {width_x, width_y, top};
    box.periodic_x = box.periodic_y = periodic;
    for (std::size_t k = 0; k < n; ++k) box.low.z = std::min(box.low.z, positions[k].z - reach[k]);
    NeighborGrid grid;
    grid.build(box, positions, reach, 0.0);
    const std::vector<CandidatePair>& candidates = grid.pairs();
    const auto candidate_count = static_cast<std::ptrdiff_t>(candidates.size());
    const std::vector<int> members = particles_in_slab(positions, slab);

    std::vector<std::uint8_t> touching(candidates.size());
    for (std::size_t g = 0; g < gaps.size(); ++g) {
        if (!held[g]) continue;
        const double gap = gaps[g];
        // One block of 256 is one thread's work anyway: a team for it would only cost its start.
#pragma omp parallel for schedule(dynamic, 256) if (candidate_count > 256)
        for (std::ptrdiff_t k = 0; k < candidate_count; ++k) {
            const CandidatePair pair = candidates[k];
            const Vec3 x_i = positions[pair.i];
            const Vec3 x_j = x_i + box.minimum_image(positions[pair.j] - x_i);
            touching[k] = collide(grown(pair.i, gap), Pose{x_i, poses[pair.i].orientation},
                                  grown(pair.j, gap), Pose{x_j, poses[pair.j].orientation})
                              .touching;
        }
        std::vector<int> partners(n, 0);
        for (std::ptrdiff_t k = 0; k < candidate_count; ++k) {
            if (!touching[k]) continue;
            ++partners[candidates[k].i];
            ++partners[candidates[k].j];
        }
        double sum = 0.0;
        for (int k : members) sum += partners[static_cast<std::size_t>(k)];
        means[g] = members.empty() ? 0.0 : sum / static_cast<double>(members.size());
    }
    return means;
}

}  // namespace cylpack::analysis
