"""The contract point kernel of an elastic law, built from the law's PK2 split.

Every law provides one ``point`` function ``pk2_split(p, F, shear_factor) -> (S_iso, S_vol, m,
w_vol, w_iso)``: the isochoric (deviatoric) and volumetric parts of the second Piola-Kirchhoff
stress (Voigt 6-tuples, reference configuration), the longitudinal acoustic
modulus ``m = rho0 c^2`` of the current state with the deviatoric tangent scaled by
``shear_factor`` (the instantaneous viscoelastic factor; 1 for an elastic law), and the
volumetric and isochoric stored energies per unit reference volume. Each law's one contract
kernel (docs/architecture.md) passes it to :func:`cordsim.materials.law.contract`, which for the
bare law is :func:`elastic_update`. The contract kernel is ``kernel(p, state, q, F, dt) ->
(sigma, c, w)``: Cauchy stress (Voigt 6-tuple), sound speed and stored energy per reference
volume, updating row ``q`` of ``state``.
The element loop sees only the kernel.
"""

from __future__ import annotations

import math

from cordsim.materials.jit import point, shared
from cordsim.materials.tensor import push_forward


@point
def wave_speed(m: float, density: float) -> float:
    """c = sqrt(m / rho0), clamped at 0 for a (non-physical) negative acoustic modulus."""
    return math.sqrt(max(m, 0.0) / density)


@shared
def elastic_update(p, F, split):
    """The elastic law's contract kernel body: push the PK2 ``split`` (the output of the law's
    ``pk2_split(p, F, 1.0)``) forward; returns (sigma, c, w) (reads ``p.density``)."""
    S_iso, S_vol, m, w_vol, w_iso = split
    S = (S_iso[0] + S_vol[0], S_iso[1] + S_vol[1], S_iso[2] + S_vol[2],
         S_iso[3] + S_vol[3], S_iso[4] + S_vol[4], S_iso[5] + S_vol[5])
    return push_forward(F, S), wave_speed(m, p.density), w_vol + w_iso
