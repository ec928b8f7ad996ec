#include "support/resting_depth.hpp"

#include <cmath>

namespace cylpack::testing_support {

double point_law_resting_depth(double weight, double e_star, double radius) {
    return std::pow(weight / ((4.0 / 3.0) * e_star * std::sqrt(radius)), 2.0 / 3.0);
}

double resting_depth_of_the_cylinder(double weight, double e_star, double radius, double kappa,
                                     double width) {
    double depth = 1e-5;
    for (int k = 0; k < 200; ++k) {  // plain iteration, halved steps
        const double eps = kappa * depth / width;
        const double factor = 1.0 / (1.0 - kappa / (2.0 * (1.0 + std::cos(eps))));
        const double hertz_depth =
            std::pow(weight / (factor * (4.0 / 3.0) * e_star * std::sqrt(radius)), 2.0 / 3.0);
        depth = 0.5 * (depth + hertz_depth);
    }
    const double eps = kappa * depth / width;
    return depth - 0.5 * width * std::tan(0.5 * eps);
}

}  // namespace cylpack::testing_support
