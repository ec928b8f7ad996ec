"""Published comparison data for the sweep figures, kept apart from cylpack's own results.

Zou, R. P. & Yu, A. B. (1996), "Evaluation of the packing characteristics of mono-sized
non-spherical particles", Powder Technology 88, 71-79: porosity-sphericity correlations fitted
to their experiments on loose (and dense) random packings of wooden cylinders (L/D >= 1) and
disks (L/D <= 1). The seed paper (Gan & Yu, Fig. 4b) plots these experiments as "Exp., loose
packing (Zou et al. [10])".

How sure we are of the formula: MEDIUM. The form and constants below are the ones widely quoted
from Zou & Yu (1996) for the initial (loose) porosity eps0 as a function of Wadell sphericity psi,

    cylinders:  eps0 = exp( psi**5.58 * exp(5.89 * (1 - psi))          * ln 0.40 )
    disks:      eps0 = exp( psi**0.60 * exp(0.23 * (1 - psi)**0.45)    * ln 0.40 )

but we could not reach the original paper (nor a page quoting it) from this machine to check the
constants digit by digit. What we did check: both tend to eps0 = 0.40 (loose random packing of
spheres) as psi -> 1, as the paper's construction requires; at the sphericity of an L/D = 1
cylinder (psi = 0.874) both give 0.40-0.41; at psi = 0.70 (L/D ~ 5) the cylinder branch gives 0.48
and at psi = 0.60 (L/D ~ 0.13) the disk branch 0.46, within the range of the seed paper's Fig. 4b.
The dense-packing variants (ln 0.36 and other exponents) exist in the same paper and are NOT used.
Check against the original before citing any figure drawn from this file.
"""

import math

REFERENCE = ("Zou & Yu (1996), Powder Technol. 88:71-79, loose packing correlation "
             "(constants unverified, see data/zou_yu_1996.py)")
SHORT_REFERENCE = "Zou & Yu (1996) loose-packing correlation"


def sphericity_of_cylinder(aspect_ratio):
    """Wadell sphericity of a cylinder of L/D = aspect_ratio: (1.5 a)^(2/3) / (0.5 + a)."""
    a = aspect_ratio
    return (1.5 * a) ** (2.0 / 3.0) / (0.5 + a)


def porosity_cylinders(psi):
    """Loose random packing porosity of cylinders with L/D >= 1 (Zou & Yu 1996)."""
    return math.exp(psi ** 5.58 * math.exp(5.89 * (1.0 - psi)) * math.log(0.40))


def porosity_disks(psi):
    """Loose random packing porosity of disks with L/D <= 1 (Zou & Yu 1996)."""
    return math.exp(psi ** 0.60 * math.exp(0.23 * (1.0 - psi) ** 0.45) * math.log(0.40))


# Mono-sized spheres: random loose and random close packing fractions, the classical poured and
# shaken-down values of Scott (1960), Nature 188, 908 ("loose" 0.60, "dense" 0.637). Spheres, not
# cylinders: drawn as horizontal reference lines only.
SPHERE_PACKING = [
    ("spheres, loose random packing (Scott 1960, Nature 188:908)", 0.60),
    ("spheres, dense random packing (Scott 1960, Nature 188:908)", 0.637),
]
