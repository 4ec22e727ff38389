"""Fast semi-analytic single-element response in homogeneous uniaxial stress (for fitting).

F = diag(l, lt, lt) with the axial stretch l = 1 + e(t) driven at a constant engineering strain
rate, and the lateral stretch lt solved at every step (secant iteration on the material's own
point kernel) so that the lateral Cauchy stress vanishes: the laws are compressible (nu = 0.499),
so lt is not l^(-1/2). Because it calls the same kernel the solver calls, the response covers every
law and the QLV wrapper, and is the reference the FE single element is verified against.
:func:`uniaxial_response_incompressible_ogden` is the closed form of the incompressible limit.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from numba import literal_unroll, njit
from numba.extending import overload

from cordsim.materials.dispatch import N_OUT, cacheable, register, update_block

_MAX_ITER = 60


def uniaxial_response(material, strain_rate_per_s: float, final_strain: float,
                      n_steps: int = 400) -> xr.Dataset:
    """Uniaxial-stress response of ``material`` (a :class:`cordsim.materials.Material`) from rest
    to ``final_strain`` (engineering, signed: negative in compression, > -1) at the constant
    engineering strain rate ``strain_rate_per_s`` (> 0), in ``n_steps`` (>= 1) equal steps."""
    if not strain_rate_per_s > 0.0 or not np.isfinite(strain_rate_per_s):
        raise ValueError(f"strain_rate_per_s = {strain_rate_per_s!r}: must be > 0 and finite")
    if not (final_strain > -1.0 and final_strain != 0.0 and np.isfinite(final_strain)):
        raise ValueError(f"final_strain = {final_strain!r}: must be in (-1, inf), not 0")
    if int(n_steps) != n_steps or n_steps < 1:
        raise ValueError(f"n_steps = {n_steps!r}: must be an integer >= 1")
    duration = abs(final_strain) / strain_rate_per_s
    time = np.linspace(0.0, duration, int(n_steps) + 1)
    strain = final_strain * time / duration
    stretch = 1.0 + strain
    register(material.params, material.kernel)  # the loop dispatches on the parameter type
    loop = _uniaxial_loop if cacheable(material.params) else _uniaxial_loop_uncached
    lateral, true_stress = loop(material.params, material.new_state(2), stretch,
                                duration / n_steps)
    nominal = true_stress * lateral**2  # force / undeformed area: current area is lt^2 A0

    def var(values, units, long_name):
        return ("time", values, {"units": units, "long_name": long_name})

    return xr.Dataset(
        {
            "engineering_strain": var(strain, "1", "axial engineering strain (negative in compression)"),
            "stretch": var(stretch, "1", "axial stretch"),
            "lateral_stretch": var(lateral, "1", "lateral stretch (lateral Cauchy stress zero)"),
            "nominal_stress": var(nominal, "Pa", "axial nominal stress (force / undeformed area)"),
            "true_stress": var(true_stress, "Pa", "axial Cauchy stress"),
        },
        coords={"time": ("time", time, {"units": "s", "long_name": "time"})},
        attrs={"material": material.name, "strain_rate_per_s": float(strain_rate_per_s),
               "final_strain": float(final_strain)},
    )


def uniaxial_response_incompressible_ogden(mu: float, alpha: float, stretch) -> np.ndarray:
    """Nominal stress of the incompressible one-term Ogden law in uniaxial stress.

    With Eq. 1's convention W = mu/alpha (l1^a + l2^a + l3^a - 3) and l2 = l3 = l^(-1/2):
    P = dW/dl = mu (l^(a-1) - l^(-a/2-1))."""
    lam = np.asarray(stretch, dtype=float)
    return mu * (lam ** (alpha - 1.0) - lam ** (-alpha / 2.0 - 1.0))


def _copy_row(state, src, dst):
    """Copy point ``src`` of every state array onto point ``dst`` (the last index; implemented
    for njit below)."""


@overload(_copy_row)
def _copy_row_impl(state, src, dst):
    if len(state.types) == 0:
        return lambda state, src, dst: None

    def impl(state, src, dst):
        for arr in literal_unroll(state):
            arr[..., dst] = arr[..., src]

    return impl


@njit(inline="always", cache=True)
def _lateral_stress(p, state, Fs, lateral, dt, out):
    """Lateral Cauchy stress at trial ``lateral`` from the committed state (point 0 -> point
    1); ``Fs`` (3, 3, 1) holds F, ``out`` the law's results."""
    _copy_row(state, 0, 1)
    Fs[1, 1, 0] = lateral
    Fs[2, 2, 0] = lateral
    update_block(p, state, 1, 1, Fs, 0, dt, out)
    return out[1, 0]


@njit(cache=True)
def _uniaxial_loop(p, state, stretch, dt):
    """Lateral stretch and axial Cauchy stress at every step; state row 0 is committed, row 1 the
    trial. Secant iteration from the incompressible predictor until the step in lt is at round-off."""
    n = stretch.shape[0]
    lateral = np.ones(n)
    axial = np.zeros(n)
    Fs = np.zeros((3, 3, 1))
    Fs[0, 0, 0] = Fs[1, 1, 0] = Fs[2, 2, 0] = 1.0
    out = np.zeros((N_OUT, 1))
    for k in range(1, n):
        Fs[0, 0, 0] = stretch[k]
        x0 = lateral[k - 1] * np.sqrt(stretch[k - 1] / stretch[k])
        x1 = x0 * (1.0 + 1e-7)
        f0 = _lateral_stress(p, state, Fs, x0, dt, out)
        f1 = _lateral_stress(p, state, Fs, x1, dt, out)
        for it in range(_MAX_ITER):
            if f1 == f0 or abs(x1 - x0) <= 1e-13 * x1:
                break
            x0, f0, x1 = x1, f1, x1 - f1 * (x1 - x0) / (f1 - f0)
            f1 = _lateral_stress(p, state, Fs, x1, dt, out)
        else:
            raise RuntimeError("uniaxial_response: lateral stretch did not converge")
        _copy_row(state, 1, 0)
        lateral[k] = x1
        axial[k] = out[0, 0]
    return lateral, axial


#: the loop without the disk cache, for laws whose parameter type is not the package's
#: (cordsim.materials.dispatch.cacheable)
_uniaxial_loop_uncached = njit(_uniaxial_loop.py_func)
