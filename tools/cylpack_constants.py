"""Physical constants that the tools share with the C++ code, each defined once here.

tests/tools/test_constants.py checks each against its one C++ definition.
"""

# Standard gravity, m/s^2 (src/model/gravity.hpp, standard_gravity): the engine's gravity, and the
# g of a particle's weight m g.
GRAVITY = 9.81
