// Radial distribution function of particle centres, periodic in x/y, slab-corrected in z, and
// wall-corrected in a closed container.
#include "analysis/rdf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

namespace cylpack::analysis {

namespace {

// Integral of r' min(c, r') dr' from 0 to r, for c >= 0: the hat-box area 2 pi r h of a sphere
// clipped by a plane at height c above (or below) its centre, integrated over r up to a factor
// 2 pi. r^3/3 inside the plane, then c^3/3 + c (r^2 - c^2)/2.
double clipped_moment(double r, double c) {
    if (r <= c) return r * r * r / 3.0;
    return c * c * c / 3.0 + 0.5 * c * (r * r - c * c);
}

// Volume (m^3) of the shell r_low <= |x| < r_high about a centre that lies above_distance below
// the top plane and below_distance above the bottom plane (both >= 0).
double clipped_shell_volume(double r_low, double r_high, double above_distance,
                            double below_distance) {
    return 2.0 * std::numbers::pi *
           (clipped_moment(r_high, above_distance) - clipped_moment(r_low, above_distance) +
            clipped_moment(r_high, below_distance) - clipped_moment(r_low, below_distance));
}

// Sorts the first `count` values ascending: a handful at most (std::sort on a part of a
// std::array trips GCC 12's false -Warray-bounds).
template <class T>
void insertion_sort(T* values, int count) {
    for (int k = 1; k < count; ++k)
        for (int m = k; m > 0 && values[m] < values[m - 1]; --m)
            std::swap(values[m], values[m - 1]);
}

// Fraction of the circle of radius rho about (x, y) inside the footprint's side walls.
double circle_fraction_inside(const RdfOptions::ContainerFootprint& f, double x, double y,
                              double rho) {
    constexpr double pi = std::numbers::pi;
    if (rho <= 0.0) return 1.0;
    if (f.kind == RdfOptions::ContainerFootprint::Kind::tube) {
        const double s = std::hypot(x - f.axis_x, y - f.axis_y);
        if (s + rho <= f.radius) return 1.0;
        if (rho >= f.radius + s || s >= f.radius + rho) return 0.0;
        // The arc inside the disk: half-angle alpha about the direction to the axis.
        const double cosine = (rho * rho + s * s - f.radius * f.radius) / (2.0 * rho * s);
        return std::acos(std::clamp(cosine, -1.0, 1.0)) / pi;
    }
    // Box: the arcs beyond each side (half-angle acos(d / rho) about its outward normal, d the
    // distance to it), merged, and the rest of the circle inside.
    const double distance[4] = {x, f.width_x - x, y, f.width_y - y};
    const double normal_angle[4] = {pi, 0.0, -0.5 * pi, 0.5 * pi};
    std::array<std::pair<double, double>, 8> outside;
    int arcs = 0;
    for (int k = 0; k < 4; ++k) {
        if (distance[k] <= -rho) return 0.0;
        if (distance[k] >= rho) continue;
        const double half = std::acos(std::clamp(distance[k] / rho, -1.0, 1.0));
        double low = normal_angle[k] - half, high = normal_angle[k] + half;
        // Into [0, 2 pi), split where it wraps.
        while (low < 0.0) {
            low += 2.0 * pi;
            high += 2.0 * pi;
        }
        if (high <= 2.0 * pi) {
            outside[arcs++] = {low, high};
        } else {
            outside[arcs++] = {low, 2.0 * pi};
            outside[arcs++] = {0.0, high - 2.0 * pi};
        }
    }
    if (arcs == 0) return 1.0;
    insertion_sort(outside.data(), arcs);
    double covered = 0.0, start = outside[0].first, end = outside[0].second;
    for (int k = 0; k < arcs; ++k) {
        const auto [low, high] = outside[k];
        if (low > end) {
            covered += end - start;
            start = low;
            end = high;
        } else {
            end = std::max(end, high);
        }
    }
    covered += end - start;
    return std::max(0.0, 1.0 - covered / (2.0 * pi));
}

}  // namespace

double footprint_sphere_fraction(const RdfOptions::ContainerFootprint& footprint, Vec3 centre,
                                 double r, double z_low, double z_high) {
    using Kind = RdfOptions::ContainerFootprint::Kind;
    if (footprint.kind == Kind::none || !(r > 0.0)) return 1.0;
    // Whole circles inside where the centre is at least r from every side wall.
    if (footprint.kind == Kind::tube
            ? std::hypot(centre.x - footprint.axis_x, centre.y - footprint.axis_y) + r <=
                  footprint.radius
            : std::min({centre.x, footprint.width_x - centre.x, centre.y,
                        footprint.width_y - centre.y}) >= r)
        return 1.0;
    const double u_low = std::max(-r, z_low - centre.z), u_high = std::min(r, z_high - centre.z);
    if (!(u_high > u_low)) return 1.0;
    // theta from acos(u_high / r) to acos(u_low / r); weight r sin(theta) d theta = -du.
    const double theta_low = std::acos(std::clamp(u_high / r, -1.0, 1.0));
    const double theta_high = std::acos(std::clamp(u_low / r, -1.0, 1.0));
    // 16-point Gauss-Legendre on [-1, 1], positive half (Abramowitz and Stegun 25.4.30).
    constexpr double nodes[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                 0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                 0.9445750230732326, 0.9894009349916499};
    constexpr double weights[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                   0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                   0.0622535239386479, 0.0271524594117541};
    // The circle fraction has square-root kinks where the circle starts to cross a wall
    // (rho = d), where two crossed walls' arcs start to overlap at a corner (rho^2 = d_1^2 +
    // d_2^2), and for a tube where it leaves the disk (rho = R_t + s, |s - R_t|): each piece
    // between them gets its own Gauss-Legendre rule.
    std::array<double, 24> breaks{};
    int break_count = 0;
    const auto add_radius = [&](double rho) {
        if (!(rho > 0.0) || !(rho < r)) return;
        const double t = std::asin(rho / r);
        for (double theta : {t, std::numbers::pi - t})
            if (theta > theta_low && theta < theta_high) breaks[break_count++] = theta;
    };
    if (footprint.kind == Kind::tube) {
        const double s = std::hypot(centre.x - footprint.axis_x, centre.y - footprint.axis_y);
        add_radius(footprint.radius - s);
        add_radius(s - footprint.radius);
        add_radius(footprint.radius + s);
    } else {
        const double d[4] = {centre.x, footprint.width_x - centre.x, centre.y,
                             footprint.width_y - centre.y};
        for (int k = 0; k < 4; ++k) add_radius(d[k]);
        for (int k = 0; k < 2; ++k)
            for (int m = 2; m < 4; ++m) add_radius(std::hypot(d[k], d[m]));
    }
    breaks[break_count++] = theta_low;
    breaks[break_count++] = theta_high;
    insertion_sort(breaks.data(), break_count);
    double inside = 0.0, total = 0.0;
    for (int piece = 0; piece + 1 < break_count; ++piece) {
        const double mid = 0.5 * (breaks[piece] + breaks[piece + 1]);
        const double half = 0.5 * (breaks[piece + 1] - breaks[piece]);
        if (!(half > 0.0)) continue;
        for (int k = 0; k < 16; ++k) {
            const double node = k < 8 ? -nodes[7 - k] : nodes[k - 8];
            const double weight = k < 8 ? weights[7 - k] : weights[k - 8];
            const double theta = mid + half * node;
            const double w = half * weight * std::sin(theta);
            inside +=
                w * circle_fraction_inside(footprint, centre.x, centre.y, r * std::sin(theta));
            total += w;
        }
    }
    return total > 0.0 ? inside / total : 1.0;
}

RdfOptions paper_rdf_options(double equivalent_diameter, double diameter, double length,
                             double r_max_in_units) {
    RdfOptions o;
    o.length_unit = std::min(diameter, length);
    o.bin_width = 0.02 * equivalent_diameter;  // section 4.4: Delta r = 0.02 d_p
    o.r_min = 0.0;
    o.r_max = r_max_in_units * o.length_unit;
    return o;
}

RadialDistribution radial_distribution(std::span<const Vec3> positions, PeriodicWidths widths,
                                       Slab slab, const RdfOptions& options) {
    if (!(options.bin_width > 0.0) || !(options.length_unit > 0.0) || options.r_min < 0.0 ||
        !(options.r_max > options.r_min) || !(slab.height() > 0.0)) {
        throw std::invalid_argument(
            "RDF needs bin_width > 0, length_unit > 0, 0 <= r_min < r_max "
            "and a slab of positive height");
    }
    const int bins = std::max(
        1, static_cast<int>(std::ceil((options.r_max - options.r_min) / options.bin_width - 1e-9)));
    const double r_max = options.r_min + bins * options.bin_width;

    RadialDistribution result;
    result.length_unit = options.length_unit;
    result.bin_width = options.bin_width / options.length_unit;
    const std::vector<int> in_slab = particles_in_slab(positions, slab);
    const double area =
        options.cross_section_area > 0.0 ? options.cross_section_area : widths.area();
    result.density = static_cast<double>(in_slab.size()) / (area * slab.height());

    const bool clip = options.correction == ShellCorrection::clip_to_slab;
    std::vector<char> is_reference(positions.size(), 0);
    for (int k : in_slab) {
        const double z = positions[k].z;
        if (clip || (z >= slab.z_low + r_max && z < slab.z_high - r_max)) {
            is_reference[k] = 1;
            ++result.reference_count;
        }
    }

    std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
    const double r_min_squared = options.r_min * options.r_min;
    auto add = [&](double r) {
        const auto b = static_cast<int>((r - options.r_min) / options.bin_width);
        if (b >= 0 && b < bins) counts[b] += 1.0;
    };
    // Neighbours only in the slab when clipping (the region the clipped shell volume measures),
    // anywhere otherwise (an empty subset grids every particle).
    const std::span<const int> neighbours =
        clip ? std::span<const int>(in_slab) : std::span<const int>();
    if (result.reference_count > 0) {
        for_each_pair_within(positions, neighbours, widths, r_max, [&](int i, int j, Vec3 d) {
            const double r_squared = norm_squared(d);
            if (r_squared < r_min_squared) return;
            const double r = std::sqrt(r_squared);
            if (is_reference[i]) add(r);
            if (is_reference[j]) add(r);
        });
    }

    // Expected pair counts for an ideal gas of the slab's density: rho times the summed shell
    // volumes of the references.
    std::vector<double> ideal(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t k = 0; k < positions.size(); ++k) {
        if (!is_reference[k]) continue;
        const double above = slab.z_high - positions[k].z;
        const double below = positions[k].z - slab.z_low;
        for (int b = 0; b < bins; ++b) {
            const double r_low = options.r_min + b * options.bin_width;
            const double r_high = r_low + options.bin_width;
            const double walls = footprint_sphere_fraction(
                options.footprint, positions[k], 0.5 * (r_low + r_high),
                clip ? slab.z_low : -HUGE_VAL, clip ? slab.z_high : HUGE_VAL);
            ideal[b] += walls * (clip ? clipped_shell_volume(r_low, r_high, above, below)
                                      : 4.0 / 3.0 * std::numbers::pi *
                                            (r_high * r_high * r_high - r_low * r_low * r_low));
        }
    }

    for (int b = 0; b < bins; ++b) {
        const double r_low = options.r_min + b * options.bin_width;
        const double r_high = r_low + options.bin_width;
        const double expected = result.density * ideal[b];
        const double g = expected > 0.0 ? counts[b] / expected : 0.0;
        result.r_low.push_back(r_low / options.length_unit);
        result.r_high.push_back(r_high / options.length_unit);
        result.r_centre.push_back(0.5 * (r_low + r_high) / options.length_unit);
        result.g.push_back(g);
        result.pair_count.push_back(counts[b]);
        result.neighbour_count.push_back(result.density * g * 4.0 / 3.0 * std::numbers::pi *
                                         (r_high * r_high * r_high - r_low * r_low * r_low));
    }
    return result;
}

}  // namespace cylpack::analysis
