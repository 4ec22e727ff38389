"""Fluid leaving the loaded cord as a poro-viscous relaxation of the volume (``fluid_flow``).

Reduced model of a biphasic (solid + interstitial fluid) tissue. The base law's volumetric stress
S_vol (bulk modulus K, nu = 0.499: the undrained, fluid-trapped response) relaxes towards the
drained matrix value K_d = 2 mu0 (1 + nu_d) / (3 (1 - 2 nu_d)) with one time constant,

    S_vol <- f S_vol + (1 - f) H,   H <- g H + h (S_vol^{n+1} - S_vol^n)   (f = K_d / K),

the exact exponential recursion of :mod:`cordsim.materials.viscoelastic` (g = exp(-dt/tau),
h = (1 - g) tau / dt) on the volumetric part: a step in volume gives the pressure
p(t) = p_u (f + (1 - f) exp(-t/tau)), from undrained p_u to drained f p_u. ``dt = inf`` is the
drained state. The time constant is that of the slowest mode of Terzaghi consolidation with one
draining face at distance L: tau = 4 L^2 / (pi^2 k H_A), H_A = K_d + 4/3 mu0 the drained aggregate
modulus, k the hydraulic permeability.

What is reduced, and why it is acceptable here: (1) no pressure field and no Darcy flow between
points: each point drains on its own, over a drainage length L given for the loaded zone, instead
of the fluid flowing to the free surfaces; (2) one mode: the higher consolidation modes, which
make early drainage grow as sqrt(t) rather than t, are dropped, so at t << tau the model drains
less than a biphasic one (by about sqrt(tau / t)); (3) the fluid carries no shear and no inertia
of its own. At impact time scales (25 ms) every literature permeability gives tau >= ~1 s
(data/gap/effects.csv), so both the biphasic and the reduced response drain only a small fraction
of the volumetric stress during the event: the reduced model bounds the effect's size honestly
rather than resolving where the fluid goes; the drained end state and the long-time decay are
exact. The shear (Ogden + QLV) part is untouched.

Wave speed: the instantaneous volumetric factor f + (1 - f) h <= 1, so the base law's acoustic
modulus stays an upper bound. Energy: the drained (long-term) f w_vol, like the QLV wrapper's
long-term energy.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from cordsim.materials.moduli import bulk_from_shear
from cordsim.materials.params import DrainageSpec
from cordsim.materials.viscoelastic import prony_factors


class DrainageParams(NamedTuple):
    """Kernel parameters: drained fraction f = K_d / K, decay rate 1/tau (1/s)."""

    drained_fraction: float
    beta: float


def time_constant(K_drained: float, mu0: float, permeability: float, length: float) -> float:
    """tau = 4 L^2 / (pi^2 k (K_d + 4/3 mu0)), s: slowest mode of one-sided consolidation."""
    return 4.0 * length**2 / (math.pi**2 * permeability * (K_drained + 4.0 / 3.0 * mu0))


def make_params(spec: DrainageSpec, K: float, mu0: float) -> DrainageParams | None:
    """Kernel parameters for a base law of small-strain moduli (K, mu0); None (no effect) when
    K_d = K (nu_drained equal to the law's nu)."""
    K_d = bulk_from_shear(mu0, spec.nu_drained)
    if K_d >= K:
        return None
    tau = time_constant(K_d, mu0, spec.permeability, spec.drainage_length)
    return DrainageParams(K_d / K, 1.0 / tau)


@njit(cache=True, inline="always")
def _history(g, h, S_vol_prev, H_vol, q, s, S_new):
    """Advance the history of Voigt slot ``s`` at point ``q`` to ``S_new``; returns H."""
    H = g * H_vol[s, q] + h * (S_new - S_vol_prev[s, q])
    H_vol[s, q] = H
    S_vol_prev[s, q] = S_new
    return H


@njit(cache=True, inline="always")
def relax(p, S_vol_prev, H_vol, q, dt, S_vol, w_vol):
    """Relax the volumetric PK2 stress at point ``q`` (updates column ``q`` of ``S_vol_prev``
    and ``H_vol``); returns (relaxed S_vol, drained w_vol)."""
    g, h = prony_factors(p.beta, dt)
    f, u = p.drained_fraction, 1.0 - p.drained_fraction
    H = (_history(g, h, S_vol_prev, H_vol, q, 0, S_vol[0]),
         _history(g, h, S_vol_prev, H_vol, q, 1, S_vol[1]),
         _history(g, h, S_vol_prev, H_vol, q, 2, S_vol[2]),
         _history(g, h, S_vol_prev, H_vol, q, 3, S_vol[3]),
         _history(g, h, S_vol_prev, H_vol, q, 4, S_vol[4]),
         _history(g, h, S_vol_prev, H_vol, q, 5, S_vol[5]))
    return ((f * S_vol[0] + u * H[0], f * S_vol[1] + u * H[1], f * S_vol[2] + u * H[2],
             f * S_vol[3] + u * H[3], f * S_vol[4] + u * H[4], f * S_vol[5] + u * H[5]),
            f * w_vol)
