"""Material laws behind one point-kernel contract (docs/architecture.md, "Materials").

``build(spec)`` turns a validated configuration mapping into a :class:`Material`; laws are
registered by name in :data:`LAWS`, and a ``viscoelastic:`` sub-mapping wraps the law in the QLV
Prony recursion. The gap study's effect sub-mappings (``damage``, ``failure``, ``drainage``)
switch to the law's variant kernel (:mod:`cordsim.materials.variant`). Example::

    >>> m = build({"model": "linear_elastic", "E_Pa": 39.3e6, "nu": 0.3, "density_kg_m3": 1130.0})
    >>> round(m.wave_speed0, 1)
    216.4
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import ModuleType
from typing import Any, NamedTuple

from cordsim.materials import linear_elastic, ogden, variant, viscoelastic
from cordsim.materials.params import CHOICES, PARAMETERS, Param, validate, validate_variants

#: registry: name -> law module (``make_params``, ``small_strain_moduli``, ``kernel``, ``kernel_qlv``)
LAWS: dict[str, ModuleType] = {"ogden": ogden, "linear_elastic": linear_elastic}


class NoState(NamedTuple):
    """State of an elastic law: nothing."""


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
    """Validate ``spec`` (``key`` names it in errors) and build its :class:`Material`."""
    law_spec, visco = validate(spec, key)
    variants = validate_variants(spec, key)
    precision = "float64" if visco is None else visco.history_precision
    law = LAWS[spec["model"]]
    elastic = law.make_params(law_spec)
    K, mu0 = law.small_strain_moduli(elastic)
    if variants:
        p = variant.make_params(elastic, visco, (K, mu0), variants)
        return Material("+".join((spec["model"], *variants)), law_spec.density, p,
                        variant.KERNELS[spec["model"]],
                        math.sqrt((K + 4.0 / 3.0 * p.qlv.shear_factor * mu0) / law_spec.density),
                        None if visco is None else visco.reading,
                        lambda n: variant.new_state(p, n, precision))
    if visco is None:
        return Material(spec["model"], law_spec.density, elastic, law.kernel,
                        math.sqrt((K + 4.0 / 3.0 * mu0) / law_spec.density), None,
                        lambda n: NoState())
    params = viscoelastic.make_params(elastic, visco)
    n_terms = len(visco.G)
    return Material(spec["model"], law_spec.density, params, law.kernel_qlv,
                    math.sqrt((K + 4.0 / 3.0 * params.shear_factor * mu0) / law_spec.density),
                    visco.reading, lambda n: viscoelastic.new_state(n, n_terms, precision))


__all__ = ["CHOICES", "LAWS", "PARAMETERS", "Material", "NoState", "Param", "build"]
