// SeparationHint: what a caller of collide() keeps per candidate pair between calls, so that a pair
// that stays apart is proven separated by one evaluation of the directional overlap. collide()'s
// result does not depend on it (cylinder_cylinder.hpp).
#pragma once

namespace cylpack {

// A direction kept by the caller between calls for one pair (temporal coherence): the direction
// whose f < 0 proved the pair separated at its last call, zero where none did. Any nonzero vector
// is a valid start: f is positively homogeneous, so f < 0 along it proves separation wherever it
// came from. Floats, since it is only a guess: 12 bytes per candidate pair.
struct SeparationHint {
    float x = 0.0f, y = 0.0f, z = 0.0f;
};

}  // namespace cylpack
