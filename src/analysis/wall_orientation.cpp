// The orientation of the axes against the distance to the side wall (wall_orientation.hpp).
#include "analysis/wall_orientation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cylpack::analysis {

double distance_to_side_wall(const SideWalls& walls, double x, double y, Vec3& inward_normal) {
    if (walls.tube) {
        const double dx = x - walls.axis_x, dy = y - walls.axis_y;
        const double s = std::hypot(dx, dy);
        inward_normal = s > 0.0 ? Vec3{-dx / s, -dy / s, 0.0} : Vec3{-1.0, 0.0, 0.0};
        return walls.radius - s;
    }
    const double distance[4] = {x, walls.width_x - x, y, walls.width_y - y};
    const Vec3 normal[4] = {{1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, -1.0, 0.0}};
    int nearest = 0;
    for (int k = 1; k < 4; ++k)
        if (distance[k] < distance[nearest]) nearest = k;
    inward_normal = normal[nearest];
    return distance[nearest];
}

std::vector<WallOrientationBin> wall_orientation_profile(std::span<const Vec3> positions,
                                                         std::span<const Vec3> axes,
                                                         const SideWalls& walls, Slab slab,
                                                         double bin_width) {
    if (positions.size() != axes.size())
        throw std::invalid_argument("wall orientation: " + std::to_string(positions.size()) +
                                    " positions for " + std::to_string(axes.size()) + " axes");
    if (!(bin_width > 0.0))
        throw std::invalid_argument("wall orientation: bin width must be positive");
    struct Sample {
        double distance, theta_deg, cos_normal;
    };
    std::vector<Sample> samples;
    double farthest = 0.0;
    for (std::size_t k = 0; k < positions.size(); ++k) {
        if (!slab.contains(positions[k].z)) continue;
        Vec3 normal;
        const double d =
            std::max(0.0, distance_to_side_wall(walls, positions[k].x, positions[k].y, normal));
        const Vec3 a = normalized(axes[k]);
        const double theta = std::asin(std::min(1.0, std::abs(a.z))) * 180.0 / std::numbers::pi;
        samples.push_back({d, theta, std::abs(dot(a, normal))});
        farthest = std::max(farthest, d);
    }
    std::vector<WallOrientationBin> bins;
    if (samples.empty()) return bins;
    const int count = static_cast<int>(std::floor(farthest / bin_width)) + 1;
    bins.resize(static_cast<std::size_t>(count));
    for (int b = 0; b < count; ++b) {
        bins[b].low = b * bin_width;
        bins[b].high = (b + 1) * bin_width;
        bins[b].centre = (b + 0.5) * bin_width;
    }
    for (const Sample& s : samples) {
        WallOrientationBin& bin =
            bins[std::min(count - 1, static_cast<int>(std::floor(s.distance / bin_width)))];
        ++bin.count;
        bin.mean_absolute_theta_z_deg += s.theta_deg;
        bin.mean_absolute_cos_wall_normal += s.cos_normal;
    }
    for (WallOrientationBin& bin : bins) {
        if (bin.count == 0) continue;
        bin.mean_absolute_theta_z_deg /= bin.count;
        bin.mean_absolute_cos_wall_normal /= bin.count;
    }
    return bins;
}

}  // namespace cylpack::analysis
