"""Bit reinterpretation between a float and the integer of its width (float64 <-> int64, float32
<-> int32) for the elementary functions of :mod:`cordsim.materials.vecmath` and
:mod:`cordsim.materials.vecmath32`: no conversion instruction, a register move or nothing once
vectorised, so 2**n and the exponent/mantissa split stay plain integer arithmetic.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.extending import intrinsic

#: float type -> integer type of its width
_WIDTH = {types.float64: types.int64, types.float32: types.int32}


@intrinsic
def as_int(typingctx, x):
    """The integer (int64 / int32) whose bits are those of the float64 / float32 ``x``."""
    if x not in _WIDTH:
        return None
    itype = _WIDTH[x]

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(itype.bitwidth))

    return itype(x), codegen


def _as_float(ftype, ltype):
    """An intrinsic: the ``ftype`` whose bits are those of an integer of its width (Numba's
    integer arithmetic is int64, so a float32 caller's int64 argument is truncated first; the
    values are in range by construction and LLVM narrows the arithmetic to int32 again)."""
    itype = _WIDTH[ftype]

    @intrinsic
    def reinterpret(typingctx, i):
        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], ltype)

        return ftype(itype), codegen

    return reinterpret


#: the float64 / float32 whose bits are those of the int64 / int32 argument
as_float64 = _as_float(types.float64, ir.DoubleType())
as_float32 = _as_float(types.float32, ir.FloatType())
