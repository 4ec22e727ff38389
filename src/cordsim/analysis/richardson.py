"""Richardson extrapolation and the grid convergence index (Celik et al. 2008, J. Fluids Eng. 130,
078001, "Procedure for estimation and reporting of uncertainty due to discretization in CFD").

Three solutions phi_1, phi_2, phi_3 on grids of representative size h_1 < h_2 < h_3 (fine to
coarse), r_21 = h_2 / h_1, r_32 = h_3 / h_2, eps_21 = phi_2 - phi_1, eps_32 = phi_3 - phi_2,
s = sign(eps_32 / eps_21). The observed order p solves (Celik Eqs. 3a-c, the fixed point iterated
from q = 0)

    p = |ln|eps_32 / eps_21| + q(p)| / ln r_21,   q(p) = ln((r_21^p - s) / (r_32^p - s)),

then phi_ext^21 = (r_21^p phi_1 - phi_2) / (r_21^p - 1), e_a^21 = |(phi_1 - phi_2) / phi_1|,
e_ext^21 = |(phi_ext^21 - phi_1) / phi_ext^21| and GCI_fine^21 = Fs e_a^21 / (r_21^p - 1) with
Fs = 1.25. s < 0 flags oscillatory convergence (Celik: report it; p is then less reliable).
The asymptotic-range check (Roache 1998) compares GCI_32 = Fs e_a^32 / (r_32^p - 1),
e_a^32 = |(phi_2 - phi_3) / phi_2|, with r_21^p GCI_21: their ratio is ~1 in the asymptotic range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cordsim.analysis._checks import as_1d


@dataclass(frozen=True)
class GciResult:
    """Celik et al. (2008) quantities for one triplet of grids (relative errors as fractions)."""

    p: float
    phi_ext21: float
    e_a21: float
    e_a32: float
    e_ext21: float
    gci_fine21: float
    gci_32: float
    asymptotic_ratio: float
    oscillatory: bool
    r21: float
    r32: float
    iterations: int


def grid_size(n_cells: float, measure: float, dim: int = 3) -> float:
    """Celik's representative grid size h = (measure / n_cells)^(1/dim) (measure: volume/area)."""
    if not (n_cells > 0 and measure > 0 and dim in (1, 2, 3)):
        raise ValueError(
            f"n_cells = {n_cells}, measure = {measure}, dim = {dim}: need n_cells > 0,"
            " measure > 0, dim in (1, 2, 3)"
        )
    return (measure / n_cells) ** (1.0 / dim)


def observed_order(
    h: tuple[float, float, float], phi: tuple[float, float, float], tol: float = 1e-12,
    max_iter: int = 1000,
) -> tuple[float, int]:
    """Observed order p by Celik's fixed-point iteration, and the iterations it took."""
    r21, r32, e21, e32 = _ratios(h, phi)
    s = np.sign(e32 / e21)
    ln_ratio = np.log(abs(e32 / e21))
    p = abs(ln_ratio) / np.log(r21)
    # a diverging iteration overflows r^p on its way to inf: that is detected and raised below
    with np.errstate(over="ignore", divide="ignore"):
        for it in range(1, max_iter + 1):
            num, den = r21**p - s, r32**p - s
            if num <= 0 or den <= 0:
                raise ValueError(
                    f"observed order: q(p) undefined at p = {p} (r21^p - s = {num}, "
                    f"r32^p - s = {den}); phi = {phi} do not follow a power law on h = {h}"
                )
            p_new = abs(ln_ratio + np.log(num / den)) / np.log(r21)
            if not np.isfinite(p_new):
                raise ValueError(f"observed order diverged (p = {p_new} after p = {p}): phi = {phi}"
                                 f" do not follow a power law on h = {h}")
            if abs(p_new - p) <= tol * max(1.0, abs(p_new)):
                return float(p_new), it
            p = p_new
    raise ValueError(f"observed order: no convergence in {max_iter} iterations (last p = {p})")


def _ratios(h, phi):
    """Validated r21, r32, eps21, eps32."""
    h = as_1d("h", h)
    phi = as_1d("phi", phi)
    if len(h) != 3 or len(phi) != 3:
        raise ValueError(
            f"h and phi: need exactly 3 grids (fine to coarse), got {len(h)} and {len(phi)}"
        )
    if not (0 < h[0] < h[1] < h[2]):
        raise ValueError(f"h = {tuple(h)}: must satisfy 0 < h1 < h2 < h3 (fine to coarse)")
    e21, e32 = phi[1] - phi[0], phi[2] - phi[1]
    if e21 == 0 or e32 == 0:
        raise ValueError(
            f"phi = {tuple(phi)}: two grids give identical values, the observed order is undefined"
        )
    return float(h[1] / h[0]), float(h[2] / h[1]), float(e21), float(e32)


def gci(
    h: tuple[float, float, float], phi: tuple[float, float, float], safety_factor: float = 1.25
) -> GciResult:
    """Celik et al. (2008) procedure for grids ``h`` (fine to coarse) with solutions ``phi``."""
    if not safety_factor >= 1.0:
        raise ValueError(f"safety_factor = {safety_factor}: must be >= 1 (Celik: 1.25)")
    r21, r32, e21, e32 = _ratios(h, phi)
    p, iterations = observed_order(h, phi)
    phi1, phi2, phi3 = (float(x) for x in phi)
    phi_ext = (r21**p * phi1 - phi2) / (r21**p - 1.0)
    e_a21 = abs((phi1 - phi2) / phi1)
    e_a32 = abs((phi2 - phi3) / phi2)
    gci21 = safety_factor * e_a21 / (r21**p - 1.0)
    gci32 = safety_factor * e_a32 / (r32**p - 1.0)
    return GciResult(
        p=p,
        phi_ext21=phi_ext,
        e_a21=e_a21,
        e_a32=e_a32,
        e_ext21=abs((phi_ext - phi1) / phi_ext),
        gci_fine21=gci21,
        gci_32=gci32,
        asymptotic_ratio=gci32 / (r21**p * gci21),
        oscillatory=bool(e32 / e21 < 0),
        r21=r21,
        r32=r32,
        iterations=iterations,
    )
