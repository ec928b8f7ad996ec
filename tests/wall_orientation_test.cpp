// The orientation of the axes against the distance to the side wall: hand-placed particles with
// known axes at known distances from a tube's wall and a box's sides.
#include "analysis/wall_orientation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace cylpack::analysis {
namespace {

TEST(WallOrientation, DistanceAndNormalOfTubeAndBox) {
    SideWalls tube;
    tube.tube = true;
    tube.axis_x = 0.03;
    tube.axis_y = 0.03;
    tube.radius = 0.025;
    Vec3 n;
    EXPECT_NEAR(distance_to_side_wall(tube, 0.03 + 0.02, 0.03, n), 0.005, 1e-15);
    EXPECT_NEAR(n.x, -1.0, 1e-15);
    EXPECT_NEAR(distance_to_side_wall(tube, 0.03, 0.03 - 0.01, n), 0.015, 1e-15);
    EXPECT_NEAR(n.y, 1.0, 1e-15);
    SideWalls box;
    box.width_x = 0.1;
    box.width_y = 0.06;
    EXPECT_NEAR(distance_to_side_wall(box, 0.097, 0.03, n), 0.003, 1e-15);
    EXPECT_NEAR(n.x, -1.0, 1e-15);
    EXPECT_NEAR(distance_to_side_wall(box, 0.05, 0.01, n), 0.01, 1e-15);
    EXPECT_NEAR(n.y, 1.0, 1e-15);
}

// In a tube: two particles 2 mm from the wall, one vertical (theta_z 90, a.n = 0) and one
// pointing at the axis (theta_z 0, a.n = 1); one 12 mm in, lying tangentially (0, 0); one out of
// the slab (left out).
TEST(WallOrientation, HandPlacedAxesInATube) {
    SideWalls tube;
    tube.tube = true;
    tube.axis_x = 0.03;
    tube.axis_y = 0.03;
    tube.radius = 0.025;
    const double c = std::sqrt(0.5);
    const std::vector<Vec3> positions{{0.03 + 0.023, 0.03, 0.05},
                                      {0.03, 0.03 - 0.023, 0.05},
                                      {0.03 + 0.013 * c, 0.03 + 0.013 * c, 0.05},
                                      {0.03, 0.03, 0.5}};
    const std::vector<Vec3> axes{{0.0, 0.0, 1.0}, {0.0, -1.0, 0.0}, {-c, c, 0.0}, {1.0, 0.0, 0.0}};
    const auto bins = wall_orientation_profile(positions, axes, tube, {0.0, 0.1}, 0.005);
    ASSERT_EQ(bins.size(), 3u);
    EXPECT_EQ(bins[0].count, 2);
    EXPECT_NEAR(bins[0].mean_absolute_theta_z_deg, 45.0, 1e-12);
    EXPECT_NEAR(bins[0].mean_absolute_cos_wall_normal, 0.5, 1e-12);
    EXPECT_EQ(bins[1].count, 0);
    EXPECT_EQ(bins[2].count, 1);
    EXPECT_NEAR(bins[2].centre, 0.0125, 1e-15);
    EXPECT_NEAR(bins[2].mean_absolute_theta_z_deg, 0.0, 1e-12);
    EXPECT_NEAR(bins[2].mean_absolute_cos_wall_normal, 0.0, 1e-12);
}

// In a box: a particle 1 mm from x1 tilted 30 degrees up out of the x axis: theta_z 30,
// |a . n| = cos 30.
TEST(WallOrientation, TiltedAxisAtABoxWall) {
    SideWalls box;
    box.width_x = 0.06;
    box.width_y = 0.06;
    const double t = std::numbers::pi / 6.0;
    const std::vector<Vec3> positions{{0.059, 0.03, 0.02}};
    const std::vector<Vec3> axes{{std::cos(t), 0.0, std::sin(t)}};
    const auto bins = wall_orientation_profile(positions, axes, box, {0.0, 0.1}, 0.002);
    ASSERT_EQ(bins.size(), 1u);
    EXPECT_EQ(bins[0].count, 1);
    EXPECT_NEAR(bins[0].mean_absolute_theta_z_deg, 30.0, 1e-12);
    EXPECT_NEAR(bins[0].mean_absolute_cos_wall_normal, std::cos(t), 1e-12);
    EXPECT_THROW(wall_orientation_profile(positions, axes, box, {0.0, 0.1}, 0.0),
                 std::invalid_argument);
}

}  // namespace
}  // namespace cylpack::analysis
