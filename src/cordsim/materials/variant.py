"""Effect variants: one composed kernel body, around any base law, that adds the gap study's effects.

A material spec with any of the sub-mappings ``damage`` (:mod:`cordsim.materials.damage`),
``failure`` (:mod:`cordsim.materials.failure`) or ``drainage``
(:mod:`cordsim.materials.poroviscous`) is built with :class:`VariantParams`, for which the law's
kernel compiles to the variant body; without them it keeps the bare law's or the QLV parameters,
so the baseline never pays for the variants. The variant body transforms the base law's PK2 split, in this order, and then runs the QLV recursion
(:func:`cordsim.materials.viscoelastic.qlv_update`, with zero Prony terms for an elastic law):

    split = law.pk2_split(elastic, F, shear_factor)
    damage:   S_iso <- eta S_iso                       (state W_max)
    failure:  S_iso, S_vol (if tensile) <- s S          (state kappa)
    drainage: S_vol <- f S_vol + (1 - f) H_vol          (state S_vol_prev, H_vol)
    QLV:      S = S_vol + S_iso-weights + sum G_i H_i,  sigma = F S F^T / J

so any combination composes (two effects on the cord at once, a QLV cord with damage and
drainage, an elastic pia with failure) and an extra Prony term is just one more QLV term. An
effect that is absent or at its off value has ``None`` parameters, and its step is then removed
at compile time (the ``@overload`` dispatch below): Numba compiles, and caches, one
specialisation per combination in use, so an off part costs nothing and the result equals the
base kernel's bit for bit (every step is inlined: a call layer costs ~1/3 of a law's time).
There is no variant kernel per law: each law's own kernel reaches :func:`variant_update` when its
parameters are :class:`VariantParams` (:func:`cordsim.materials.law.contract`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np
from numba import types
from numba.extending import overload

from cordsim.materials import damage, failure, poroviscous, viscoelastic
from cordsim.materials.jit import shared
from cordsim.materials.params import ViscoelasticSpec
from cordsim.materials.viscoelastic import QLVParams, qlv_update


class VariantParams(NamedTuple):
    """Kernel parameters: the QLV wrapper (around the law's params) and each effect's params
    (None when the effect is absent or off)."""

    qlv: QLVParams
    damage: damage.DamageParams | None
    failure: failure.FailureParams | None
    drainage: poroviscous.DrainageParams | None


class VariantState(NamedTuple):
    """Per integration point: the QLV ``history`` (:class:`cordsim.materials.viscoelastic.QLVState`) and
    the effects' state, each (width, n) with width 0 when the effect is off: ``W_max`` (1, n)
    maximum isochoric energy (J/m^3), ``kappa`` (1, n) maximum principal strain seen,
    ``S_vol_prev`` and ``H_vol`` (6, n) the volumetric stress and its drainage history (point
    index last, as in every state array)."""

    history: np.ndarray
    W_max: np.ndarray
    kappa: np.ndarray
    S_vol_prev: np.ndarray
    H_vol: np.ndarray


def _damage(pd, state, q, F, split, shear_factor):
    """The damage step of the split (implemented for njit below; identity when ``pd`` is None)."""


def _failure(pf, state, q, F, split):
    """The failure step of the split (implemented for njit below; identity when ``pf`` is None)."""


def _drainage(pv, state, q, dt, split):
    """The drainage step of the split (implemented for njit below; identity when ``pv`` is None)."""


@overload(_damage, inline="always")
def _damage_impl(pd, state, q, F, split, shear_factor):
    if isinstance(pd, types.NoneType):
        return lambda pd, state, q, F, split, shear_factor: split

    def impl(pd, state, q, F, split, shear_factor):
        S_iso, S_vol, m, w_vol, w_iso = split
        S_iso, m, w_iso = damage.soften(pd, state.W_max, q, F, S_iso, m, w_iso, shear_factor)
        return S_iso, S_vol, m, w_vol, w_iso
    return impl


@overload(_failure, inline="always")
def _failure_impl(pf, state, q, F, split):
    if isinstance(pf, types.NoneType):
        return lambda pf, state, q, F, split: split

    def impl(pf, state, q, F, split):
        S_iso, S_vol, m, w_vol, w_iso = split
        S_iso, S_vol, w_vol, w_iso = failure.degrade(pf, state.kappa, q, F, S_iso, S_vol, w_vol,
                                                     w_iso)
        return S_iso, S_vol, m, w_vol, w_iso
    return impl


@overload(_drainage, inline="always")
def _drainage_impl(pv, state, q, dt, split):
    if isinstance(pv, types.NoneType):
        return lambda pv, state, q, dt, split: split

    def impl(pv, state, q, dt, split):
        S_iso, S_vol, m, w_vol, w_iso = split
        S_vol, w_vol = poroviscous.relax(pv, state.S_vol_prev, state.H_vol, q, dt, S_vol, w_vol)
        return S_iso, S_vol, m, w_vol, w_iso
    return impl


@shared
def variant_update(p, state, q, F, dt, split):
    """The variant contract kernel body around the law's PK2 ``split``; returns (sigma, c, w)."""
    split = _damage(p.damage, state, q, F, split, p.qlv.shear_factor)
    split = _failure(p.failure, state, q, F, split)
    split = _drainage(p.drainage, state, q, dt, split)
    return qlv_update(p.qlv, state, q, F, dt, split)


_ELASTIC = ViscoelasticSpec("overstress", (), ())  # zero Prony terms: the elastic law itself


def make_params(elastic: NamedTuple, visco: ViscoelasticSpec | None, moduli: tuple[float, float],
                variants: Mapping[str, object]) -> VariantParams:
    """Kernel parameters from the law's params, its QLV spec (None: elastic), its small-strain
    moduli (K, mu0) and the validated effect specs (``params.validate_variants``)."""
    K, mu0 = moduli
    return VariantParams(
        qlv=viscoelastic.make_params(elastic, visco or _ELASTIC),
        damage=damage.make_params(variants["damage"]) if "damage" in variants else None,
        failure=failure.make_params(variants["failure"]) if "failure" in variants else None,
        drainage=(poroviscous.make_params(variants["drainage"], K, mu0)
                  if "drainage" in variants else None))


def new_state(p: VariantParams, n_points: int, precision: str = "float64") -> VariantState:
    """Zero state (the reference configuration is stress-free and undamaged); the QLV
    histories in ``precision``."""
    def width(params: NamedTuple | None, n: int) -> np.ndarray:
        return np.zeros((0 if params is None else n, n_points))
    return VariantState(history=viscoelastic.new_history(n_points, len(p.qlv.G), precision),
                        W_max=width(p.damage, 1), kappa=width(p.failure, 1),
                        S_vol_prev=width(p.drainage, 6), H_vol=width(p.drainage, 6))
