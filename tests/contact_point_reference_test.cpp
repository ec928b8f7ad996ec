// Contact points of the flat labels against brute-force evaluations of the definitions in
// docs/contact_point.md, computed from the geometry alone.
//
// flat_smoothing = 0 (collide): the exact face-face, face-band and band-band-parallel classes have
// closed-form points. Their references here sample the shapes instead (the mid-depth plane on a
// grid, the contact lines at fine steps) and test membership point by point; they share no code
// with src/contact. flat_smoothing = kappa > 0 (smoothed_collide): the point is the midpoint of
// the smoothed bodies' support points at the global minimiser of f_s for the angles of the
// returned depth D. The reference minimises f_s itself (a Fibonacci grid, face and band
// directions, and a Nelder-Mead search of its own), with the angles eps(D) written again from
// the docs. It uses only the support function of geometry/smoothed_cylinder.hpp, which
// smoothed_contact_test checks against a sampled surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "contact/smoothed_contact.hpp"
#include "geometry/smoothed_cylinder.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double volume_diameter = 0.01;  // d_p (m), the engine's default size

// collide picks a closed form only for the exact normal-cone class: n along an axis, or across
// it, to this angle (rad); written again here, to select the pairs of each class.
constexpr double exact_class_angle = 1e-9;

bool along_axis(Vec3 n, Vec3 a) {
    return norm(cross(n, a)) <= exact_class_angle;
}
bool across_axis(Vec3 n, Vec3 a) {
    return std::fabs(dot(n, a)) <= exact_class_angle;
}

// A posed cylinder and its unit axis, recomputed from the pose as collide does.
struct Body {
    Cylinder shape;
    Pose pose;
    Vec3 centre() const { return pose.position; }
    Vec3 unit_axis() const { return normalized(axis(pose)); }
};

// Whether q lies in the closed cylinder (membership from the definition).
bool contains(const Body& b, Vec3 q) {
    const Vec3 a = b.unit_axis();
    const Vec3 r = q - b.centre();
    const double along = dot(r, a);
    return std::fabs(along) <= 0.5 * b.shape.length &&
           norm_squared(r - along * a) <= b.shape.radius * b.shape.radius;
}

double size_of(const Body& i, const Body& j) {
    return i.shape.radius + i.shape.length + j.shape.radius + j.shape.length;
}

struct Random {
    std::mt19937_64 engine;
    explicit Random(std::uint64_t seed) : engine(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(engine);
    }
    double log_uniform(double lo, double hi) {
        return std::exp(uniform(std::log(lo), std::log(hi)));
    }
    Vec3 unit() {
        std::normal_distribution<double> g(0.0, 1.0);
        return normalized(Vec3{g(engine), g(engine), g(engine)});
    }
    Vec3 unit_across(Vec3 a) { return normalized(reject(unit(), a)); }
    // Equal-volume cylinder (V = pi d_p^3 / 4) of L/D log-uniform in [lo, hi].
    Cylinder cylinder(double lo, double hi) {
        return equal_volume_cylinder(volume_diameter, log_uniform(lo, hi));
    }
    Quat orientation() {
        std::normal_distribution<double> g(0.0, 1.0);
        return normalized(Quat{g(engine), g(engine), g(engine), g(engine)});
    }
};

// The same orientation turned end over end: body z exactly reversed up to rounding (~1e-16 rad).
Quat reversed(Quat q) {
    return q * quat_from_axis_angle({1.0, 0.0, 0.0}, pi);
}

Pose pose_along(Vec3 position, Vec3 a) {
    return {position, quat_from_z_to(normalized(a))};
}

struct Worst {
    double value = 0.0;
    void add(double x) { value = std::fmax(value, x); }
};

// ----------------------------------------------------------------- flat_smoothing = 0 (collide)

// Area centroid of the set of points origin + u e1 + v e2 that lie in both bodies, by membership of
// cell centres: a 400 x 400 pass over [-reach, reach]^2 finds the set, a second one over its
// bounding box widened by half its size on each side finds the tips a coarse cell missed, and the
// last one, `cells` x `cells` over the box found plus two cells, averages the cell centres inside.
// cell_1, cell_2: that pass's cell sides along e1 and e2. False if it hit fewer than 10^4 cells.
bool grid_centroid(const Body& i, const Body& j, Vec3 origin, Vec3 e1, Vec3 e2, double reach,
                   int cells, Vec3& centroid, double& cell_1, double& cell_2) {
    double lo_1 = -reach, hi_1 = reach, lo_2 = -reach, hi_2 = reach;
    double hits = 0.0;
    for (int pass = 0; pass < 3; ++pass) {
        const int n = pass < 2 ? 400 : cells;
        const double d1 = (hi_1 - lo_1) / n, d2 = (hi_2 - lo_2) / n;
        double min_1 = HUGE_VAL, max_1 = -HUGE_VAL, min_2 = HUGE_VAL, max_2 = -HUGE_VAL;
        double sum_1 = 0.0, sum_2 = 0.0;
        hits = 0.0;
        for (int a = 0; a < n; ++a) {
            const double u = lo_1 + (a + 0.5) * d1;
            for (int b = 0; b < n; ++b) {
                const double v = lo_2 + (b + 0.5) * d2;
                const Vec3 q = origin + u * e1 + v * e2;
                if (!contains(i, q) || !contains(j, q)) continue;
                hits += 1.0;
                sum_1 += u;
                sum_2 += v;
                min_1 = std::fmin(min_1, u);
                max_1 = std::fmax(max_1, u);
                min_2 = std::fmin(min_2, v);
                max_2 = std::fmax(max_2, v);
            }
        }
        if (hits == 0.0) return false;
        centroid = origin + (sum_1 / hits) * e1 + (sum_2 / hits) * e2;
        cell_1 = d1;
        cell_2 = d2;
        const double widen_1 = pass == 0 ? 0.5 * (max_1 - min_1) : 2.0 * d1;
        const double widen_2 = pass == 0 ? 0.5 * (max_2 - min_2) : 2.0 * d2;
        lo_1 = min_1 - widen_1;
        hi_1 = max_1 + widen_1;
        lo_2 = min_2 - widen_2;
        hi_2 = max_2 + widen_2;
    }
    return hits >= 1e4;
}

// The middle of the run of samples t_k = lo + k (hi - lo) / samples, k = 0..samples, for which
// keep(t_k) holds (the caller's set is an interval). False if none does.
template <class Keep>
bool middle_of_kept(double lo, double hi, int samples, const Keep& keep, double& middle) {
    double first = HUGE_VAL, last = -HUGE_VAL;
    for (int k = 0; k <= samples; ++k) {
        const double t = lo + (hi - lo) * k / samples;
        if (!keep(t)) continue;
        first = std::fmin(first, t);
        last = std::fmax(last, t);
    }
    if (first > last) return false;
    middle = 0.5 * (first + last);
    return true;
}

// Face-face: the lens of the two face disks, at mid-depth, is the section of both bodies by the
// plane halfway between the two faces that press (each face lies within the depth of the other
// body, so that plane cuts each body in its full face disk). The reference takes the plane from
// the poses, its points by membership of both cylinders on a grid, and their area centroid.
//
// Tolerance: along n the point is exact (rounding, 1e-12 of the size). In the plane the grid is
// 1,000 x 1,000 over the section's own bounding box, e1 along the line of centres. Each grid line
// holds the cells of its chord of the (convex) lens to within a cell at each end, so the moment
// errs by at most 2 cells per line times the box's width, over an area of at least half the box
// (the lens is symmetric about e1: its four extreme points span a rhombus of half the box): at
// most 4 cells along each direction, 4e-3 of the lens's extent there, plus the midpoint rule
// across the lines, ~(1e-3)^1.5 of it. The errors of both signs along the boundary cancel far
// below that bound (the test prints the worst).
TEST(ContactPointReference, FaceFaceIsTheLensCentroidOfTheFaceDisksAtMidDepth) {
    Random rng(20261224);
    Worst worst_along_n, worst_in_cells;
    int checked = 0, attempts = 0, unequal = 0, inside = 0;
    for (; attempts < 60; ++attempts) {
        const Cylinder ci = rng.cylinder(0.2, 3.0), cj = rng.cylinder(0.2, 3.0);
        const Quat qi = rng.orientation();
        const Quat qj = attempts % 2 == 0 ? qi : reversed(qi);  // parallel or antiparallel
        const Vec3 a = normalized(axis(Pose{{}, qi}));
        const double reach_sum = ci.radius + cj.radius;
        // Lateral offset up to 0.9 (R_i + R_j): coaxial, one disk inside the other, or a lens
        // down to a tenth of the sum thick. The depth below half the lens thickness and the
        // lengths, so that the face normal is the minimum (f across the axes is R_i + R_j - e).
        const double inside_up_to = std::fabs(ci.radius - cj.radius);
        const double e = attempts % 6 == 0   ? 0.0
                         : attempts % 6 == 3 ? rng.uniform(0.0, 1.0) * inside_up_to
                                             : rng.uniform(0.0, 0.9) * reach_sum;
        const double depth = rng.log_uniform(1e-4, 0.3) *
                             std::fmin(0.5 * (reach_sum - e), std::fmin(ci.length, cj.length));
        const Vec3 side = rng.unit_across(a);
        const double up = attempts % 3 == 0 ? -1.0 : 1.0;  // j above or below i
        const Body i{ci, {{0.01, -0.02, 0.03}, qi}};
        const Body j{
            cj, {i.centre() + (up * (0.5 * (ci.length + cj.length) - depth)) * a + e * side, qj}};
        const ContactGeometry g = collide(i.shape, i.pose, j.shape, j.pose);
        if (!g.touching || !along_axis(g.normal, i.unit_axis()) ||
            !along_axis(g.normal, j.unit_axis()))
            continue;
        ++checked;
        if (e > inside_up_to && inside_up_to > 0.1 * reach_sum) ++unequal;
        if (e > 0.0 && e <= inside_up_to) ++inside;
        // The reference's own plane: the faces of i towards j and of j towards i, from the poses.
        const Vec3 n = dot(j.centre() - i.centre(), a) >= 0.0 ? a : -a;
        const double face_i = dot(n, i.centre()) + 0.5 * ci.length;
        const double face_j = dot(n, j.centre()) - 0.5 * cj.length;
        const double level = 0.5 * (face_i + face_j);
        const Vec3 origin = i.centre() + (level - dot(n, i.centre())) * n;
        const Vec3 lateral = reject(j.centre() - i.centre(), n);
        Vec3 e1, e2;
        if (norm(lateral) > 1e-9 * reach_sum) {
            e1 = normalized(lateral);
            e2 = cross(n, e1);
        } else {
            orthonormal_basis(n, e1, e2);
        }
        Vec3 reference;
        double cell_1 = 0.0, cell_2 = 0.0;
        ASSERT_TRUE(
            grid_centroid(i, j, origin, e1, e2, reach_sum + e, 1000, reference, cell_1, cell_2))
            << attempts;
        const Vec3 miss = g.point - reference;
        const double scale = size_of(i, j);
        EXPECT_NEAR(dot(miss, n), 0.0, 1e-12 * scale) << attempts;
        EXPECT_LE(std::fabs(dot(miss, e1)), 4.0 * cell_1) << attempts << " e " << e;
        EXPECT_LE(std::fabs(dot(miss, e2)), 4.0 * cell_2) << attempts << " e " << e;
        worst_along_n.add(std::fabs(dot(miss, n)) / scale);
        worst_in_cells.add(
            std::fmax(std::fabs(dot(miss, e1)) / cell_1, std::fabs(dot(miss, e2)) / cell_2));
    }
    EXPECT_GE(checked, 55);
    EXPECT_GE(unequal, 10);  // lenses of unequal radii, where the closed form's weights matter
    EXPECT_GE(inside, 8);    // one disk inside the other, off the axis
    std::printf(
        "face-face: %d pairs (%d lenses of unequal disks, %d disks inside the other), "
        "worst %.3g cells in the plane, %.3g of the size along n\n",
        checked, unequal, inside, worst_in_cells.value, worst_along_n.value);
}

// Face-band: the middle of the part of the band's contact line (its generator facing the face)
// that lies over the face disk, at mid-depth between that line and the face plane. The reference
// samples the line at 10^5 + 1 points, keeps those whose foot on the face plane lies within R of
// the face's axis, and takes the middle of the run kept, lifted halfway to the face plane.
//
// Tolerance: each end of the run lies within one step of the true end, so its middle within half
// a step along the band's axis (L / 2e5); across it the point is exact (rounding, 1e-12 of the
// size).
TEST(ContactPointReference, FaceBandIsTheMiddleOfTheBandLineOverTheFaceDisk) {
    Random rng(71);
    constexpr int samples = 100000;
    Worst worst_in_steps, worst_across;
    int checked = 0, attempts = 0, clipped = 0, whole = 0;
    for (; attempts < 80; ++attempts) {
        const bool face_of_i = attempts % 2 == 0;  // collide's two branches: the face is i's or j's
        // Every fourth rod short against the face, so that its whole line may lie over the disk.
        const Cylinder face_shape = rng.cylinder(0.2, 3.0);
        const Cylinder band_shape =
            attempts % 4 == 3 ? rng.cylinder(0.2, 0.5) : rng.cylinder(0.5, 6.0);
        const Quat q_face = rng.orientation();
        const Vec3 a = normalized(axis(Pose{{}, q_face}));
        const Vec3 rod_axis = rng.unit_across(a);
        const Vec3 miss_direction = normalized(cross(a, rod_axis));
        // The rod's line crosses the face disk: miss < 0.8 R, and the rod's middle within
        // L/2 of the chord, so that some of its line lies over the disk. The depth small against
        // the rod's radius and the face's length, so that the face normal is the minimum.
        const double radius = face_shape.radius;
        const double miss = rng.uniform(-0.8, 0.8) * radius;
        const double chord = std::sqrt(radius * radius - miss * miss);
        const double slide = rng.uniform(-1.0, 1.0) * (0.5 * band_shape.length + 0.7 * chord);
        const double depth = rng.log_uniform(1e-4, 0.05) *
                             std::fmin(band_shape.radius, std::fmin(face_shape.length, radius));
        const double up = attempts % 4 < 2 ? 1.0 : -1.0;
        const Vec3 face_centre{-0.03, 0.01, 0.02};
        const Body face{face_shape, {face_centre, q_face}};
        const Body band{
            band_shape,
            pose_along(face_centre +
                           (up * (0.5 * face_shape.length + band_shape.radius - depth)) * a +
                           miss * miss_direction + slide * rod_axis,
                       rod_axis)};
        const Body& i = face_of_i ? face : band;
        const Body& j = face_of_i ? band : face;
        const ContactGeometry g = collide(i.shape, i.pose, j.shape, j.pose);
        if (!g.touching || !along_axis(g.normal, face.unit_axis()) ||
            !across_axis(g.normal, band.unit_axis()))
            continue;
        ++checked;
        // The reference's own normal: the face normal towards the band.
        const Vec3 fa = face.unit_axis(), ba = band.unit_axis();
        const Vec3 n = dot(band.centre() - face.centre(), fa) >= 0.0 ? fa : -fa;
        const double face_level = dot(n, face.centre()) + 0.5 * face_shape.length;
        const Vec3 line_base = band.centre() - band_shape.radius * n;
        const auto on_line = [&](double t) { return line_base + t * ba; };
        const auto over_face = [&](double t) {
            const Vec3 r = on_line(t) - face.centre();
            return norm_squared(reject(r, fa)) <= radius * radius;
        };
        double middle = 0.0;
        ASSERT_TRUE(middle_of_kept(-0.5 * band_shape.length, 0.5 * band_shape.length, samples,
                                   over_face, middle))
            << attempts;
        const bool first_over = over_face(-0.5 * band_shape.length);
        const bool last_over = over_face(0.5 * band_shape.length);
        clipped += first_over && last_over ? 0 : 1;
        whole += first_over && last_over ? 1 : 0;
        const Vec3 p = on_line(middle);
        const Vec3 reference = p + (0.5 * (face_level - dot(n, p))) * n;
        const Vec3 miss_vector = g.point - reference;
        const double step = band_shape.length / samples;
        const double scale = size_of(i, j);
        EXPECT_LE(std::fabs(dot(miss_vector, ba)), 0.5 * step + 1e-12 * scale) << attempts;
        EXPECT_NEAR(norm(reject(miss_vector, ba)), 0.0, 1e-12 * scale) << attempts;
        worst_in_steps.add(std::fabs(dot(miss_vector, ba)) / step);
        worst_across.add(norm(reject(miss_vector, ba)) / scale);
    }
    EXPECT_GE(checked, 70);
    EXPECT_GE(clipped, 20);  // lines cut by the disk's rim, where the middle is not the rod's
    EXPECT_GE(whole, 5);     // and lines wholly over the disk
    std::printf(
        "face-band: %d pairs (%d cut by the rim, %d whole), worst %.3g steps along the rod, "
        "%.3g of the size across\n",
        checked, clipped, whole, worst_in_steps.value, worst_across.value);
}

// Parallel bands: the middle of the common stretch of the two contact lines (each band's generator
// facing the other), at mid-depth between them. The reference samples i's line at 10^5 + 1
// points, keeps those whose foot on j's line falls within j's length, and takes the middle of the
// run kept, halfway between i's line and j's.
//
// Tolerance: half a step along the axes (L_i / 2e5), as for face-band; across them, rounding.
TEST(ContactPointReference, ParallelBandsAreTheMiddleOfTheCommonStretch) {
    Random rng(5);
    constexpr int samples = 100000;
    Worst worst_in_steps, worst_across;
    int checked = 0, attempts = 0;
    for (; attempts < 60; ++attempts) {
        const Cylinder ci = rng.cylinder(0.3, 6.0), cj = rng.cylinder(0.3, 6.0);
        const Quat qi = rng.orientation();
        const Quat qj = attempts % 2 == 0 ? qi : reversed(qi);
        const Vec3 a = normalized(axis(Pose{{}, qi}));
        // Side by side: the lateral distance R_i + R_j - depth, the axial offset leaving a common
        // stretch of at least a tenth of the shorter length (f along the axes is then above it by
        // far, and between, f is the larger of the two on the great circle).
        const double half_sum = 0.5 * (ci.length + cj.length);
        const double shorter = std::fmin(ci.length, cj.length);
        const double axial = rng.uniform(-1.0, 1.0) * (half_sum - 0.1 * shorter);
        const double depth =
            rng.log_uniform(1e-4, 0.05) * std::fmin(std::fmin(ci.radius, cj.radius), 0.1 * shorter);
        const Body i{ci, {{0.002, 0.004, -0.01}, qi}};
        const Vec3 side = rng.unit_across(a);
        const Body j{cj, {i.centre() + axial * a + (ci.radius + cj.radius - depth) * side, qj}};
        const ContactGeometry g = collide(i.shape, i.pose, j.shape, j.pose);
        const Vec3 ai = i.unit_axis(), aj = j.unit_axis();
        if (!g.touching || !across_axis(g.normal, ai) || !across_axis(g.normal, aj) ||
            norm(cross(ai, aj)) > exact_class_angle)
            continue;
        ++checked;
        // The reference's normal: across both axes, towards j.
        const Vec3 n = normalized(reject(j.centre() - i.centre(), ai));
        const Vec3 base_i = i.centre() + ci.radius * n, base_j = j.centre() - cj.radius * n;
        const auto foot_on_j = [&](Vec3 p) { return base_j + dot(p - base_j, aj) * aj; };
        const auto over_j = [&](double t) {
            return std::fabs(dot(base_i + t * ai - base_j, aj)) <= 0.5 * cj.length;
        };
        double middle = 0.0;
        ASSERT_TRUE(middle_of_kept(-0.5 * ci.length, 0.5 * ci.length, samples, over_j, middle))
            << attempts;
        const Vec3 p = base_i + middle * ai;
        const Vec3 reference = 0.5 * (p + foot_on_j(p));
        const Vec3 miss = g.point - reference;
        const double step = ci.length / samples;
        const double scale = size_of(i, j);
        EXPECT_LE(std::fabs(dot(miss, ai)), 0.5 * step + 1e-12 * scale) << attempts;
        EXPECT_NEAR(norm(reject(miss, ai)), 0.0, 1e-12 * scale) << attempts;
        worst_in_steps.add(std::fabs(dot(miss, ai)) / step);
        worst_across.add(norm(reject(miss, ai)) / scale);
    }
    EXPECT_GE(checked, 55);
    std::printf(
        "band-band-parallel: %d pairs, worst %.3g steps along the axes, %.3g of the size "
        "across\n",
        checked, worst_in_steps.value, worst_across.value);
}

// ------------------------------------------------- flat_smoothing = kappa > 0 (smoothed_collide)

// The angles of a body's domes and barrel at the depth D (docs/contact_point.md, "The cones follow
// the depth"): kappa D / (2R) for the faces and kappa D / L for the band, floored smoothly at
// 1e-9 rad (the root of the sum of the squares) and capped at 0.5 rad.
double cone_angle(double slope, double depth) {
    const double raw = slope * depth;
    return std::fmin(std::sqrt(1e-18 + raw * raw), 0.5);
}

FlatSmoothing angles_at_depth(const Cylinder& c, double depth, double kappa) {
    return {smoothing_angle(cone_angle(kappa / (2.0 * c.radius), depth)),
            smoothing_angle(cone_angle(kappa / c.length, depth))};
}

// The smoothed bodies of a pair at fixed angles: f_s(n) = h_i(n) + h_j(-n) - n.d, and the
// midpoint of the two support points, i's in n and j's in -n.
struct SmoothedPair {
    Body i, j;
    FlatSmoothing angles_i, angles_j;

    Vec3 offset() const { return j.centre() - i.centre(); }
    double overlap(Vec3 n) const {
        return smoothed_support(i.shape, i.unit_axis(), n, angles_i).extent +
               smoothed_support(j.shape, j.unit_axis(), -n, angles_j).extent - dot(n, offset());
    }
    Vec3 midpoint(Vec3 n) const {
        const SmoothedSupport si = smoothed_support(i.shape, i.unit_axis(), n, angles_i);
        const SmoothedSupport sj = smoothed_support(j.shape, j.unit_axis(), -n, angles_j);
        return i.centre() + 0.5 * (si.point + offset() + sj.point);
    }
    // Whether both support points lie on a dome or barrel (the flat contacts the smoothing is for).
    bool flat_on_both(Vec3 n) const {
        return smoothed_support(i.shape, i.unit_axis(), n, angles_i).zone != SupportZone::rim &&
               smoothed_support(j.shape, j.unit_axis(), -n, angles_j).zone != SupportZone::rim;
    }
    // The largest radius of curvature of either smoothed surface (m): a dome's R / sin eps, a
    // barrel's (L/2) / sin eps along the axis; around the axis R / |n x a| <= R / sin eps_face on
    // a rim, at most ~1.2 R on a barrel (its |n x a| >= cos 0.5).
    double largest_curvature() const {
        const auto of = [](const Cylinder& c, const FlatSmoothing& s) {
            return std::fmax(std::fmax(c.radius / s.face.sine, 0.5 * c.length / s.band.sine),
                             1.2 * c.radius);
        };
        return of(i.shape, angles_i) + of(j.shape, angles_j);
    }
};

struct Minimum {
    double value = HUGE_VAL;
    Vec3 normal;
};

// Nelder-Mead on the unit sphere (derivative-free): the simplex lives in the tangent chart
// n(u, v) = normalize(centre + u e1 + v e2) of its last best direction, with the usual
// reflection, expansion, contraction and shrink, until its diameter is 1e-15 (the rounding of a
// unit vector); then again from the best vertex with a fresh simplex, until a restart gains
// nothing.
template <class F>
Minimum nelder_mead(const F& f, Vec3 start, double step) {
    Minimum best{f(start), start};
    for (int restart = 0; restart < 40; ++restart) {
        const Vec3 centre = best.normal;
        Vec3 e1, e2;
        orthonormal_basis(centre, e1, e2);
        const auto at = [&](std::array<double, 2> x) {
            return normalized(centre + x[0] * e1 + x[1] * e2);
        };
        std::array<std::array<double, 2>, 3> x{{{0.0, 0.0}, {step, 0.0}, {0.0, step}}};
        std::array<double, 3> fx{};
        for (int k = 0; k < 3; ++k) fx[k] = f(at(x[k]));
        const auto along = [](std::array<double, 2> from, std::array<double, 2> to, double t) {
            return std::array<double, 2>{from[0] + t * (to[0] - from[0]),
                                         from[1] + t * (to[1] - from[1])};
        };
        double diameter = step;
        for (int iteration = 0; iteration < 4000; ++iteration) {
            std::array<int, 3> order{0, 1, 2};
            std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
            const auto lowest = x[order[0]], middle = x[order[1]], highest = x[order[2]];
            const double f_lowest = fx[order[0]], f_middle = fx[order[1]], f_highest = fx[order[2]];
            x = {lowest, middle, highest};
            fx = {f_lowest, f_middle, f_highest};
            diameter = std::fmax(std::hypot(middle[0] - lowest[0], middle[1] - lowest[1]),
                                 std::hypot(highest[0] - lowest[0], highest[1] - lowest[1]));
            if (diameter < 1e-15) break;
            const std::array<double, 2> mean{0.5 * (lowest[0] + middle[0]),
                                             0.5 * (lowest[1] + middle[1])};
            const auto reflected = along(mean, highest, -1.0);
            const double f_reflected = f(at(reflected));
            if (f_reflected < f_lowest) {
                const auto expanded = along(mean, highest, -2.0);
                const double f_expanded = f(at(expanded));
                if (f_expanded < f_reflected) {
                    x[2] = expanded;
                    fx[2] = f_expanded;
                } else {
                    x[2] = reflected;
                    fx[2] = f_reflected;
                }
                continue;
            }
            if (f_reflected < f_middle) {
                x[2] = reflected;
                fx[2] = f_reflected;
                continue;
            }
            const bool outside = f_reflected < f_highest;
            const auto contracted = along(mean, highest, outside ? -0.5 : 0.5);
            const double f_contracted = f(at(contracted));
            if (f_contracted < (outside ? f_reflected : f_highest)) {
                x[2] = contracted;
                fx[2] = f_contracted;
                continue;
            }
            for (int k = 1; k < 3; ++k) {  // shrink towards the lowest vertex
                x[k] = along(lowest, x[k], 0.5);
                fx[k] = f(at(x[k]));
            }
        }
        const int k = static_cast<int>(std::min_element(fx.begin(), fx.end()) - fx.begin());
        if (!(fx[k] < best.value)) break;
        best = {fx[k], at(x[k])};
        step = std::fmax(1e3 * diameter, 1e-12);
    }
    return best;
}

// The global minimum of f_s by brute force: f_s on a Fibonacci grid of 20,000 directions (about
// 0.025 rad apart); then Nelder-Mead from the eight lowest grid points at least 0.1 rad apart and
// from the face normals and band directions of both bodies (where the minimiser of a near-flat
// contact lies, within cones far narrower than the grid), keeping the lowest.
Minimum brute_force_minimum(const SmoothedPair& p) {
    const auto f = [&](Vec3 n) { return p.overlap(n); };
    constexpr int grid = 20000;
    const double golden = pi * (3.0 - std::sqrt(5.0));
    std::vector<Minimum> samples(grid);
    for (int k = 0; k < grid; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / grid;
        const double r = std::sqrt(1.0 - z * z);
        const Vec3 n{r * std::cos(golden * k), r * std::sin(golden * k), z};
        samples[k] = {f(n), n};
    }
    std::sort(samples.begin(), samples.end(),
              [](const Minimum& a, const Minimum& b) { return a.value < b.value; });
    std::vector<Vec3> starts;
    for (const Minimum& s : samples) {
        if (starts.size() == 8) break;
        bool apart = true;
        for (const Vec3& t : starts) apart = apart && dot(s.normal, t) < std::cos(0.1);
        if (apart) starts.push_back(s.normal);
    }
    const Vec3 ai = p.i.unit_axis(), aj = p.j.unit_axis(), d = p.offset();
    std::vector<Vec3> features{ai, aj, normalized(reject(d, ai)), normalized(reject(d, aj)),
                               normalized(cross(ai, aj))};
    for (const Vec3& n : features) {
        if (norm(n) == 0.0) continue;
        starts.push_back(n);
        starts.push_back(-n);
    }
    Minimum best;
    for (const Vec3& n : starts) {
        const Minimum m = nelder_mead(f, n, 0.02);
        if (m.value < best.value) best = m;
    }
    return best;
}

enum class NearFlat { face_face, rod_on_face, parallel_rods, crossed_rods };

const char* name_of(NearFlat family) {
    switch (family) {
        case NearFlat::face_face:
            return "face-face";
        case NearFlat::rod_on_face:
            return "rod on a face";
        case NearFlat::parallel_rods:
            return "parallel rods";
        case NearFlat::crossed_rods:
            return "crossed rods";
    }
    return "";
}

// Lets gtest name the family instead of printing its bytes.
void PrintTo(NearFlat family, std::ostream* out) {
    *out << name_of(family);
}

// A random pair of the family pressed in by about `depth` (the exact depth of the unsmoothed
// flat contact), tilted within about the cone that depth gives: D / (2R) for a face, D / L for a
// band (D >= depth, as the smoothed bodies contain the cylinders).
void near_flat_pair(NearFlat family, Random& rng, double depth, double kappa, Body& i, Body& j) {
    const Vec3 centre{0.004, -0.003, 0.05};
    const Quat qi = rng.orientation();
    const Vec3 a = normalized(axis(Pose{{}, qi}));
    const Vec3 side = rng.unit_across(a);
    switch (family) {
        case NearFlat::face_face: {
            const Cylinder ci = rng.cylinder(0.25, 2.0), cj = rng.cylinder(0.25, 2.0);
            const double cone = kappa * depth / (2.0 * std::fmax(ci.radius, cj.radius));
            const double tilt = rng.uniform(0.0, 1.2) * cone;
            const Quat turn = quat_from_axis_angle(rng.unit_across(a), tilt);
            const Quat qj = rng.uniform(0.0, 1.0) < 0.5 ? turn * qi : turn * reversed(qi);
            const double height = 0.5 * ci.length + 0.5 * cj.length * std::cos(tilt) +
                                  cj.radius * std::sin(tilt) - depth;
            const double lateral = rng.uniform(0.0, 0.6) * (ci.radius + cj.radius);
            i = {ci, {centre, qi}};
            j = {cj, {centre + height * a + lateral * side, qj}};
            return;
        }
        case NearFlat::rod_on_face: {
            const Cylinder face = rng.cylinder(0.25, 1.5), rod = rng.cylinder(2.0, 5.0);
            const double tilt = rng.uniform(-1.2, 1.2) * kappa * depth / rod.length;
            const Vec3 lift = normalized(cross(a, side));  // turns the rod's axis out of the face
            const Vec3 rod_axis = std::cos(tilt) * side + std::sin(tilt) * a;
            const double height = 0.5 * face.length + rod.radius * std::cos(tilt) +
                                  0.5 * rod.length * std::fabs(std::sin(tilt)) - depth;
            const double miss = rng.uniform(-0.6, 0.6) * face.radius;
            const double slide = rng.uniform(-0.5, 0.5) * std::fmin(0.5 * rod.length, face.radius);
            const Body f{face, {centre, qi}};
            const Body r{rod,
                         pose_along(centre + height * a + miss * lift + slide * side, rod_axis)};
            const bool swap = rng.uniform(0.0, 1.0) < 0.5;
            i = swap ? r : f;
            j = swap ? f : r;
            return;
        }
        case NearFlat::parallel_rods: {
            const Cylinder ci = rng.cylinder(1.5, 5.0), cj = rng.cylinder(1.5, 5.0);
            const double shorter = std::fmin(ci.length, cj.length);
            const double tilt = rng.uniform(-1.2, 1.2) * kappa * depth / shorter;
            const Quat turn = quat_from_axis_angle(rng.unit_across(a), tilt);
            const double axial = rng.uniform(-0.5, 0.5) * shorter;
            i = {ci, {centre, qi}};
            j = {cj,
                 {centre + axial * a + (ci.radius + cj.radius - depth) * side,
                  rng.uniform(0.0, 1.0) < 0.5 ? turn * qi : turn * reversed(qi)}};
            return;
        }
        case NearFlat::crossed_rods: {
            const Cylinder ci = rng.cylinder(1.5, 5.0), cj = rng.cylinder(1.5, 5.0);
            const double angle =
                rng.uniform(0.2, 0.5 * pi) * (rng.uniform(0.0, 1.0) < 0.5 ? 1 : -1);
            const Vec3 aj = normalized(rotate(quat_from_axis_angle(side, angle), a));
            const double on_i = rng.uniform(-0.3, 0.3) * ci.length;
            const double on_j = rng.uniform(-0.3, 0.3) * cj.length;
            i = {ci, {centre, qi}};
            j = {cj,
                 pose_along(centre + on_i * a + (ci.radius + cj.radius - depth) * side - on_j * aj,
                            aj)};
            return;
        }
    }
}

// smoothed_collide against the definition of its result: for the depth D it returns and the
// angles eps(D), (1) the brute-force global minimum of f_s equals D, so that D is the fixed point
// D = min f_s(eps(D)), and f_s along the returned normal is D; (2) the midpoint of the two
// support points at the brute-force minimiser is the returned point. Depths 1e-4 to 1e-2 d_p.
//
// Tolerances, with s the sum of the four sizes. f_s sums terms of size s, so it is evaluated to
// eta = 1e-15 s (a few roundings). The brute-force minimum is an upper bound on min f_s
// converged to that, and D comes from Newton iterations stopped at 1e-15 s: |min - D| <= 10 eta.
// The minimiser itself is fixed only to where f_s rises by eta: an evaluated minimum within 2 eta
// of the true one lies dn away with dn^T H dn <= 4 eta, H the tangent Hessian, the sum of the two
// surfaces' curvature tensors C_i + C_j (less f_s, negligible). The midpoint moves by
// (C_i - C_j) dn / 2, by Cauchy-Schwarz at most sqrt(H_max dn^T H dn) / 2 <= sqrt(H_max eta),
// with H_max the sum of the largest curvature radii of the two surfaces. The brute force's and
// the code's minimisers each err by that: the point is checked to 2 sqrt(H_max eta). For a face
// of R = 5 mm pressed in by D = 1e-4 d_p (kappa 0.5) the dome's radius is 100 m and that bound
// about 0.15 D; at D = 1e-3 d_p, 5e-3 D.
class SmoothedPointReference : public ::testing::TestWithParam<NearFlat> {};

TEST_P(SmoothedPointReference, IsTheMidpointOfTheSupportPointsAtTheGlobalMinimumOfTheDepth) {
    const NearFlat family = GetParam();
    Random rng(1000 + static_cast<int>(family));
    Worst worst_depth, worst_fixed_point, worst_point, worst_point_in_tolerances, worst_tolerance;
    int checked = 0, flat = 0;
    for (int attempt = 0; attempt < 25; ++attempt) {
        const double kappa = attempt % 3 == 0 ? 0.5 : 1.0;
        const double depth = rng.log_uniform(1e-4, 1e-2) * volume_diameter;
        Body i, j;
        near_flat_pair(family, rng, depth, kappa, i, j);
        const ContactGeometry g = smoothed_collide(i.shape, i.pose, j.shape, j.pose, kappa);
        ASSERT_TRUE(g.touching) << attempt;
        ++checked;
        const double D = g.overlap;
        const SmoothedPair p{i, j, angles_at_depth(i.shape, D, kappa),
                             angles_at_depth(j.shape, D, kappa)};
        const Minimum m = brute_force_minimum(p);
        const double scale = size_of(i, j);
        flat += p.flat_on_both(m.normal) ? 1 : 0;
        const double eta = 1e-15 * scale;
        EXPECT_NEAR(m.value, D, 10.0 * eta) << name_of(family) << " " << attempt;
        EXPECT_NEAR(p.overlap(g.normal), D, 10.0 * eta) << name_of(family) << " " << attempt;
        const double resolution = 2.0 * std::sqrt(p.largest_curvature() * eta);
        const double miss = norm(g.point - p.midpoint(m.normal));
        EXPECT_LE(miss, resolution) << name_of(family) << " " << attempt << " D " << D;
        worst_depth.add(std::fabs(m.value - D) / scale);
        worst_fixed_point.add(std::fabs(p.overlap(g.normal) - D) / scale);
        worst_point.add(miss / D);
        worst_point_in_tolerances.add(miss / resolution);
        worst_tolerance.add(resolution / D);
    }
    // Most minimisers with both support points on a dome or barrel: the flat contacts.
    EXPECT_GE(flat, 20) << name_of(family);
    std::printf(
        "%s: %d pairs (%d on domes or barrels on both sides), |min f_s - D| <= %.3g s, "
        "|f_s(n) - D| <= %.3g s, point within %.3g D and %.3g of its tolerance (at most "
        "%.3g D)\n",
        name_of(family), checked, flat, worst_depth.value, worst_fixed_point.value,
        worst_point.value, worst_point_in_tolerances.value, worst_tolerance.value);
}

INSTANTIATE_TEST_SUITE_P(FlatClasses, SmoothedPointReference,
                         ::testing::Values(NearFlat::face_face, NearFlat::rod_on_face,
                                           NearFlat::parallel_rods, NearFlat::crossed_rods),
                         [](const ::testing::TestParamInfo<NearFlat>& param) {
                             std::string name = name_of(param.param);
                             for (char& c : name)
                                 if (c == ' ' || c == '-') c = '_';
                             return name;
                         });

}  // namespace
}  // namespace cylpack
