"""Compile-time dispatch from a law's parameter type to its point kernel, so that the loops over
points (the solver's element kernels, the uniaxial driver) are cached on disk.

A jitted function that takes a kernel as an argument is typed by that dispatcher object, on
which Numba (0.68) cannot key its disk cache: every process compiled the element kernels anew,
10-20 s per simulation job. Instead the loops call :func:`point_update` with the parameters;
Numba resolves it while typing to the kernel :func:`register`-ed for that parameter type
(:func:`cordsim.materials.build` registers every material it builds) and inlines the call, so
the loops' signatures hold data types only and are cached. A parameter type belongs to one
kernel: registering another for it raises, so a cached loop can never call the wrong law.

The cache index of a loop lists every signature it was compiled for, and each process that loads
it unpickles them all: a parameter type defined outside the package (a test's or a user's own
law) would make that index unreadable wherever its module cannot be imported. Loops therefore
keep an uncached twin for such laws (:func:`cacheable` decides).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numba
from numba.extending import overload

_KERNELS: dict = {}


def register(params: NamedTuple, kernel: Callable) -> None:
    """Bind the Numba type of ``params`` to ``kernel`` (idempotent for the same pair)."""
    key = numba.typeof(params)
    known = _KERNELS.setdefault(key, kernel)
    if known is not kernel:
        raise ValueError(f"parameter type {key} is already bound to {known.__name__}; a law "
                         f"needs its own parameter type to bind {kernel.__name__}")


def cacheable(params: NamedTuple) -> bool:
    """Whether loops over this law's points may use the disk cache: only for parameter types of
    the package itself (importable by every process that reads the cache)."""
    return type(params).__module__.startswith("cordsim.")


def point_update(p, state, q, F, dt, sigma):
    """The contract kernel registered for the type of ``p`` (docs/architecture.md); for jitted
    code only. From Python, call the material's ``kernel`` directly."""
    raise TypeError("point_update is resolved while compiling; call Material.kernel instead")


@overload(point_update, inline="always")
def _point_update(p, state, q, F, dt, sigma):
    kernel = _KERNELS.get(p)
    if kernel is None:
        raise numba.errors.TypingError(f"no kernel registered for parameters of type {p}")

    def impl(p, state, q, F, dt, sigma):
        return kernel(p, state, q, F, dt, sigma)
    return impl
