"""Material laws behind one point-kernel contract (docs/architecture.md, "Materials").

``build(spec)`` turns a validated configuration mapping into a :class:`Material`. Each law is one
module with one record (:class:`cordsim.materials.law.Law`), registered by name in :data:`LAWS`
below; a ``viscoelastic:`` sub-mapping wraps the law in the QLV Prony recursion, and the gap
study's effect sub-mappings (``damage``, ``failure``, ``drainage``) in the effect variants
(:mod:`cordsim.materials.variant`). Example::

    >>> m = build({"model": "linear_elastic", "E_Pa": 39.3e6, "nu": 0.3, "density_kg_m3": 1130.0})
    >>> round(m.wave_speed0, 1)
    216.4
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from functools import partial
from typing import Any, NamedTuple

import numpy as np

from cordsim.materials import linear_elastic, ogden, variant, viscoelastic
from cordsim.materials.moduli import dilatational_wave_speed
from cordsim.materials.params import (CHOICES, LAWS, PARAMETERS, Param, register_law, validate,
                                      validate_variants)
from cordsim.precision import single_params, twin

# the package's laws: a new law is its module and one line here
register_law(ogden.LAW)
register_law(linear_elastic.LAW)


class NoState(NamedTuple):
    """State of an elastic law: nothing."""


def _no_state(n_points: int) -> NoState:
    return NoState()


@dataclass(frozen=True)
class Material:
    """A built material: what the solver needs (see docs/architecture.md)."""

    name: str
    density: float
    params: NamedTuple
    kernel: Callable
    wave_speed0: float
    reading: str | None
    _new_state: Callable[[int], NamedTuple]

    def new_state(self, n_points: int) -> NamedTuple:
        """Zero-initialised state for ``n_points`` integration points (the last index)."""
        return self._new_state(n_points)


def build(spec: Mapping[str, Any], key: str = "materials.<part>") -> Material:
    """Validate ``spec`` (``key`` names it in errors) and build its :class:`Material`: the law's
    kernel with its bare parameters, with QLV parameters around them (``viscoelastic:``) or with
    variant parameters (any effect sub-mapping)."""
    law_spec, visco = validate(spec, key)
    variants = validate_variants(spec, key)
    precision = "float64" if visco is None else visco.history_precision
    law = LAWS[spec["model"]]
    elastic = law.make_params(law_spec)
    K, mu0 = law.small_strain_moduli(elastic)
    if variants:
        params = variant.make_params(elastic, visco, (K, mu0), variants)
        qlv, new_state = params.qlv, partial(variant.new_state, params, precision=precision)
    elif visco is not None:
        params = qlv = viscoelastic.make_params(elastic, visco)
        new_state = partial(viscoelastic.new_state, n_terms=len(visco.G), precision=precision)
    else:
        params, qlv, new_state = elastic, None, _no_state
    factor = 1.0 if qlv is None else qlv.shear_factor
    return Material("+".join((law.name, *variants)), law_spec.density, params, law.kernel,
                    dilatational_wave_speed(K, mu0, law_spec.density, factor),
                    None if visco is None else visco.reading, new_state)


def single_precision(material: Material) -> Material:
    """The float32 form of ``material`` (:mod:`cordsim.precision`): parameters in float32, the
    kernel of its law module's twin, state arrays in float32. The gap study's effect variants
    run in float64 only (the damage law's erf has no float32 twin)."""
    if isinstance(material.params, variant.VariantParams):
        raise ValueError(f"precision = 'float32': material {material.name!r} carries effect "
                         "variants, which run in float64 only; allowed: float64")
    new_state = material.new_state

    def single_state(n_points: int) -> NamedTuple:
        state = new_state(n_points)
        return type(state)(*(a.astype(np.float32) for a in state))

    return replace(material, params=single_params(material.params),
                   kernel=twin(material.kernel.py_func.__module__).kernel,
                   _new_state=single_state)


__all__ = ["CHOICES", "LAWS", "PARAMETERS", "Material", "NoState", "Param", "build",
           "register_law", "single_precision"]
