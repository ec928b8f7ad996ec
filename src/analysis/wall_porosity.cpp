// Porosity against the distance to the wall: vertical chords through cylinders, integrated along
// the contours of equal distance (wall_porosity.hpp).
#include "analysis/wall_porosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cylpack::analysis {
namespace {

// 4-point Gauss-Legendre on [-1, 1] (Abramowitz and Stegun 25.4.30).
constexpr double gauss_nodes[4] = {-0.86113631159405257522, -0.33998104358485626480,
                                   0.33998104358485626480, 0.86113631159405257522};
constexpr double gauss_weights[4] = {0.34785484513745385737, 0.65214515486254614263,
                                     0.65214515486254614263, 0.34785484513745385737};

// Integral of f over [a, b] by `panels` panels of 4-point Gauss-Legendre.
template <class F>
double composite_gauss(double a, double b, int panels, F&& f) {
    if (!(b > a)) return 0.0;
    const double h = (b - a) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const double mid = a + (p + 0.5) * h;
        for (int k = 0; k < 4; ++k) sum += gauss_weights[k] * f(mid + 0.5 * h * gauss_nodes[k]);
    }
    return 0.5 * h * sum;
}

// Integral over [a, b] of f >= 0, which is positive on a few intervals and 0 elsewhere, and
// behaves like a square root at their ends (a chord where the contour leaves a particle's
// shadow). The intervals are found on `detection_samples` samples and their ends by bisection to
// rounding; each is integrated after t = s + (e - s)(1 - cos theta) / 2, which turns the
// square-root ends into smooth ones, by composite Gauss-Legendre in theta. A part of the support
// narrower than the sample spacing can be missed; it is a grazing touch of negligible chord.
template <class F>
double integrate_support(double a, double b, int panels, F&& f) {
    if (!(b > a)) return 0.0;
    constexpr int detection_samples = 128;
    const double step = (b - a) / detection_samples;
    const auto edge = [&](double outside, double inside) {
        for (int k = 0; k < 60; ++k) {
            const double mid = 0.5 * (outside + inside);
            if (mid == outside || mid == inside) break;
            (f(mid) > 0.0 ? inside : outside) = mid;
        }
        return 0.5 * (outside + inside);
    };
    const auto smooth_integral = [&](double start, double end) {
        const double half = 0.5 * (end - start);
        return composite_gauss(0.0, std::numbers::pi, panels, [&](double theta) {
            return f(start + half * (1.0 - std::cos(theta))) * half * std::sin(theta);
        });
    };
    double sum = 0.0;
    bool in_run = false;
    double start = a, previous = a;
    for (int k = 0; k <= detection_samples; ++k) {
        const double x = k == detection_samples ? b : a + k * step;
        const bool positive = f(x) > 0.0;
        if (positive && !in_run) {
            start = k == 0 ? a : edge(previous, x);
            in_run = true;
        } else if (!positive && in_run) {
            sum += smooth_integral(start, edge(x, previous));
            in_run = false;
        }
        previous = x;
    }
    if (in_run) sum += smooth_integral(start, b);
    return sum;
}

void check_spans(std::span<const Cylinder> shapes, std::span<const Pose> poses, HeightBand band,
                 double bin_width) {
    if (shapes.size() != poses.size())
        throw std::invalid_argument("porosity profile: " + std::to_string(shapes.size()) +
                                    " shapes for " + std::to_string(poses.size()) + " poses");
    if (!(band.z_high > band.z_low))
        throw std::invalid_argument(
            "porosity profile: the band from z = " + std::to_string(band.z_low) + " m to " +
            std::to_string(band.z_high) + " m has no height");
    if (!(bin_width > 0.0))
        throw std::invalid_argument("porosity profile: bin width must be positive");
}

// Whether the particle's bounding sphere reaches into the band.
bool meets_band(const Cylinder& shape, const Pose& pose, HeightBand band) {
    const double b = bounding_radius(shape);
    return pose.position.z + b > band.z_low && pose.position.z - b < band.z_high;
}

// Bins of the given width from 0 to `extent`, each bin's value the P(r)-weighted Gauss-Legendre
// mean of solid_fraction(r) (P the contour length at r).
template <class Fraction, class Perimeter>
std::vector<PorosityBin> binned_profile(double extent, const ProfileOptions& options,
                                        Fraction&& solid_fraction, Perimeter&& perimeter) {
    std::vector<PorosityBin> bins;
    const int count = std::max(1, static_cast<int>(std::ceil(extent / options.bin_width - 1e-9)));
    const int points = std::clamp(options.radial_points, 1, 4);
    // Gauss-Legendre nodes and weights for 1..4 points (the 4-point rule above for 4).
    static const double nodes[4][4] = {{0.0},
                                       {-0.57735026918962576451, 0.57735026918962576451},
                                       {-0.77459666924148337704, 0.0, 0.77459666924148337704},
                                       {-0.86113631159405257522, -0.33998104358485626480,
                                        0.33998104358485626480, 0.86113631159405257522}};
    static const double weights[4][4] = {
        {2.0},
        {1.0, 1.0},
        {0.55555555555555555556, 0.88888888888888888889, 0.55555555555555555556},
        {0.34785484513745385737, 0.65214515486254614263, 0.65214515486254614263,
         0.34785484513745385737}};
    for (int k = 0; k < count; ++k) {
        PorosityBin bin;
        bin.low = k * options.bin_width;
        bin.high = std::min(extent, (k + 1) * options.bin_width);
        bin.centre = 0.5 * (bin.low + bin.high);
        const double half = 0.5 * (bin.high - bin.low);
        double solid = 0.0, weight = 0.0;
        for (int q = 0; q < points; ++q) {
            const double r = bin.centre + half * nodes[points - 1][q];
            const double w = weights[points - 1][q] * perimeter(r);
            solid += w * solid_fraction(r);
            weight += w;
        }
        bin.porosity = weight > 0.0 ? 1.0 - solid / weight : 1.0;
        bins.push_back(bin);
    }
    return bins;
}

}  // namespace

double vertical_chord_in_band(const Cylinder& shape, const Pose& pose, double x, double y,
                              HeightBand band) {
    const Vec3 a = normalized(axis(pose));
    const Vec3 c = pose.position;
    const double dx = x - c.x, dy = y - c.y;
    // u = z - c_z; t(u) = t0 + u a_z is the coordinate along the axis.
    const double t0 = dx * a.x + dy * a.y;
    const double half_length = 0.5 * shape.length;
    double u_low = band.z_low - c.z, u_high = band.z_high - c.z;
    if (std::abs(a.z) > 0.0) {
        double s0 = (-half_length - t0) / a.z, s1 = (half_length - t0) / a.z;
        if (s0 > s1) std::swap(s0, s1);
        u_low = std::max(u_low, s0);
        u_high = std::min(u_high, s1);
    } else if (std::abs(t0) > half_length) {
        return 0.0;
    }
    if (!(u_high > u_low)) return 0.0;
    // Distance from the axis squared, minus R^2: A u^2 + B u + C <= 0 inside the band.
    const double A = a.x * a.x + a.y * a.y;
    const double B = -2.0 * t0 * a.z;
    const double C = dx * dx + dy * dy - t0 * t0 - shape.radius * shape.radius;
    if (A < 1e-12) {
        // Vertical to rounding: the distance from the axis does not change along the line.
        const double u_mid = 0.5 * (u_low + u_high);
        return (A * u_mid + B) * u_mid + C <= 0.0 ? u_high - u_low : 0.0;
    }
    const double discriminant = B * B - 4.0 * A * C;
    if (discriminant <= 0.0) return 0.0;
    // The stable pair of roots (Numerical Recipes 5.6).
    const double q = -0.5 * (B + std::copysign(std::sqrt(discriminant), B));
    double r0 = q / A, r1 = q != 0.0 ? C / q : -r0;
    if (r0 > r1) std::swap(r0, r1);
    u_low = std::max(u_low, r0);
    u_high = std::min(u_high, r1);
    return u_high > u_low ? u_high - u_low : 0.0;
}

double tube_shell_solid_fraction(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                                 double axis_x, double axis_y, double radius, HeightBand band,
                                 int contour_panels) {
    const double height = band.z_high - band.z_low;
    double chord_angle = 0.0;  // sum over particles of the integral of the chord over phi
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        if (!meets_band(shapes[k], poses[k], band)) continue;
        const double b = bounding_radius(shapes[k]);
        const double cx = poses[k].position.x - axis_x, cy = poses[k].position.y - axis_y;
        const double rc = std::hypot(cx, cy);
        if (std::abs(radius - rc) >= b) continue;
        if (radius <= 0.0) {
            chord_angle += 2.0 * std::numbers::pi *
                           vertical_chord_in_band(shapes[k], poses[k], axis_x, axis_y, band);
            continue;
        }
        // Half the angle of the circle r = radius inside the bounding circle of radius b.
        double half_angle = std::numbers::pi;
        if (rc > 0.0) {
            const double cosine = (radius * radius + rc * rc - b * b) / (2.0 * radius * rc);
            if (cosine > -1.0) half_angle = std::acos(std::min(1.0, cosine));
        }
        const double centre = rc > 0.0 ? std::atan2(cy, cx) : 0.0;
        chord_angle += integrate_support(
            centre - half_angle, centre + half_angle, contour_panels, [&](double phi) {
                return vertical_chord_in_band(shapes[k], poses[k], axis_x + radius * std::cos(phi),
                                              axis_y + radius * std::sin(phi), band);
            });
    }
    return chord_angle / (2.0 * std::numbers::pi * height);
}

std::vector<PorosityBin> radial_porosity_profile(std::span<const Cylinder> shapes,
                                                 std::span<const Pose> poses, double axis_x,
                                                 double axis_y, double tube_radius, HeightBand band,
                                                 const ProfileOptions& options) {
    check_spans(shapes, poses, band, options.bin_width);
    if (!(tube_radius > 0.0))
        throw std::invalid_argument("radial porosity: the tube radius must be positive");
    return binned_profile(
        tube_radius, options,
        [&](double r) {
            return tube_shell_solid_fraction(shapes, poses, axis_x, axis_y, r, band,
                                             options.contour_panels);
        },
        [](double r) { return 2.0 * std::numbers::pi * r; });
}

double box_contour_solid_fraction(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                                  double width_x, double width_y, double distance, HeightBand band,
                                  int contour_panels) {
    const double height = band.z_high - band.z_low;
    const double x0 = distance, x1 = width_x - distance;
    const double y0 = distance, y1 = width_y - distance;
    const double perimeter = 2.0 * (x1 - x0) + 2.0 * (y1 - y0);
    if (!(perimeter > 0.0)) return 0.0;
    double chord_length = 0.0;  // sum over particles of the integral of the chord along the contour
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        if (!meets_band(shapes[k], poses[k], band)) continue;
        const double b = bounding_radius(shapes[k]);
        const Vec3 c = poses[k].position;
        // The sides y = y0 and y = y1 (x from x0 to x1), then x = x0 and x = x1 (y from y0 to
        // y1), each over the part the bounding circle can reach.
        for (double y : {y0, y1}) {
            const double dy = c.y - y;
            if (std::abs(dy) >= b) continue;
            const double reach = std::sqrt(b * b - dy * dy);
            chord_length += integrate_support(
                std::max(x0, c.x - reach), std::min(x1, c.x + reach), contour_panels,
                [&](double x) { return vertical_chord_in_band(shapes[k], poses[k], x, y, band); });
        }
        for (double x : {x0, x1}) {
            const double dx = c.x - x;
            if (std::abs(dx) >= b) continue;
            const double reach = std::sqrt(b * b - dx * dx);
            chord_length += integrate_support(
                std::max(y0, c.y - reach), std::min(y1, c.y + reach), contour_panels,
                [&](double y) { return vertical_chord_in_band(shapes[k], poses[k], x, y, band); });
        }
    }
    return chord_length / (perimeter * height);
}

std::vector<PorosityBin> wall_distance_porosity_profile(std::span<const Cylinder> shapes,
                                                        std::span<const Pose> poses, double width_x,
                                                        double width_y, HeightBand band,
                                                        const ProfileOptions& options) {
    check_spans(shapes, poses, band, options.bin_width);
    if (!(width_x > 0.0 && width_y > 0.0))
        throw std::invalid_argument("wall porosity: box widths must be positive");
    return binned_profile(
        0.5 * std::min(width_x, width_y), options,
        [&](double d) {
            return box_contour_solid_fraction(shapes, poses, width_x, width_y, d, band,
                                              options.contour_panels);
        },
        [&](double d) {
            return std::max(0.0, 2.0 * (width_x - 2.0 * d) + 2.0 * (width_y - 2.0 * d));
        });
}

}  // namespace cylpack::analysis
