// Standard gravity, the one value of g in cylpack: the engine's default gravity, the impact
// speed of the time-step estimate, the settling scale m g d_p and the analysis' particle weight.
#pragma once

namespace cylpack {

inline constexpr double standard_gravity = 9.81;  // m/s^2, pointing -z

}  // namespace cylpack
