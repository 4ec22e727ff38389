"""One record per material law (:class:`Law`) and the one contract body every law's kernel uses.

A law is one module: its configuration keys (:class:`cordsim.materials.params.Param`, ``Choice``),
the SI dataclass they validate into, ``make_params`` (spec -> kernel parameters, a NamedTuple
with a ``density``), ``small_strain_moduli`` (parameters -> (K, mu0)), its ``point`` function
``pk2_split`` (the contract of :mod:`cordsim.materials.kernel`) and one kernel written as

    @point
    def kernel(p, state, q, F, dt):
        return contract(p, state, q, F, dt, pk2_split(elastic(p), F, shear_factor(p)))

and a module-level ``LAW = Law(...)``. One line, ``register_law(<module>.LAW)``
(:func:`cordsim.materials.params.register_law`, in ``cordsim/materials/__init__.py`` for the package's
laws), puts it in the registry (:data:`cordsim.materials.params.LAWS`), the declarations the
config schema is made from (``PARAMETERS``, ``CHOICES``; :mod:`cordsim.config.schema`) and the
validation; ``build``
takes everything else from the record. The same kernel serves the bare law, its QLV wrapping and
its effect variants: :func:`contract`, :func:`elastic` and :func:`shear_factor` pick their
implementation from the type of ``p`` at compile time, so each wrapping compiles to the code it
had as a kernel of its own. The kernel is the law module's own function because Numba's disk
cache never hits for closures over jitted functions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

from numba.extending import overload

from cordsim.materials.kernel import elastic_update
from cordsim.materials.variant import VariantParams, variant_update
from cordsim.materials.viscoelastic import QLVParams, qlv_update

if TYPE_CHECKING:
    from cordsim.materials.params import Choice, Param


@dataclass(frozen=True)
class Law:
    """A material law as the package sees it.

    ``name`` is the configuration's ``model``; ``parameters`` and ``choices`` its numeric and
    string keys (``density_kg_m3`` among them); ``spec`` the frozen dataclass the validated
    values are passed to, one field per key named as the key less its unit (``mu_Pa`` -> ``mu``);
    ``make_params`` turns a spec into the kernel parameters; ``small_strain_moduli`` gives (K,
    mu0) of those parameters for the start-up wave speed, the drainage effect and the LS-DYNA
    exporter (:mod:`cordsim.mesh.lsdyna`); ``kernel`` is
    the law's contract kernel (module docstring)."""

    name: str
    parameters: tuple[Param, ...]
    choices: tuple[Choice, ...]
    spec: type
    make_params: Callable[[Any], NamedTuple]
    small_strain_moduli: Callable[[NamedTuple], tuple[float, float]]
    kernel: Callable


def _wrapper(p) -> type | None:
    """The Python class of a NamedTuple Numba type (None for other types)."""
    return getattr(p, "instance_class", None)


def contract(p, state, q, F, dt, split):
    """(sigma, c, w) from the law's PK2 ``split``: the push-forward of the bare law
    (:func:`cordsim.materials.kernel.elastic_update`), the QLV recursion
    (:func:`cordsim.materials.viscoelastic.qlv_update`) or the effect variants
    (:func:`cordsim.materials.variant.variant_update`), by the type of ``p``; for jitted code
    only."""
    raise TypeError("contract is resolved while compiling; call Material.kernel instead")


def elastic(p):
    """The law's own parameters inside ``p`` (``p`` itself, ``p.elastic`` or ``p.qlv.elastic``);
    for jitted code only."""
    raise TypeError("elastic is resolved while compiling")


def shear_factor(p):
    """The instantaneous viscoelastic factor on the deviatoric tangent (1 for the bare law); for
    jitted code only."""
    raise TypeError("shear_factor is resolved while compiling")


@overload(contract, inline="always")
def _contract(p, state, q, F, dt, split):
    if _wrapper(p) is VariantParams:
        return lambda p, state, q, F, dt, split: variant_update(p, state, q, F, dt, split)
    if _wrapper(p) is QLVParams:
        return lambda p, state, q, F, dt, split: qlv_update(p, state, q, F, dt, split)
    return lambda p, state, q, F, dt, split: elastic_update(p, F, split)


@overload(elastic, inline="always")
def _elastic(p):
    if _wrapper(p) is VariantParams:
        return lambda p: p.qlv.elastic
    if _wrapper(p) is QLVParams:
        return lambda p: p.elastic
    return lambda p: p


@overload(shear_factor, inline="always")
def _shear_factor(p):
    if _wrapper(p) is VariantParams:
        return lambda p: p.qlv.shear_factor
    if _wrapper(p) is QLVParams:
        return lambda p: p.shear_factor
    return lambda p: 1.0
