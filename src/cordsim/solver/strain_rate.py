"""Sampled ("maximum mean") strain rate of each element, outside the element kernels.

Why: the kernels' ``rate_max`` is the per-cycle maximum of the instantaneous centre rate
sqrt(2/3 D':D'), which any oscillation of a few cycles' period reaches. The paper's Fig. 12 plots
the "maximum mean strain rate" of the cord elements, post-processed (LS-PrePost) from their
histories at the output states; the quantity here is that: a rate averaged over a sampling
interval, maximised over time.

Definition, per element e and sample times t_0 < t_1 < ...:

* F_e = sum_a x_a (x) B_a, the volume-mean deformation gradient (B: the mean shape-function
  gradient of :func:`cordsim.solver.hex8.reference_geometry`; exact for any affine motion);
* E_e = ln U = 1/2 ln(F^T F), the Lagrangian Hencky strain (blind to rigid rotation);
* rate_k = sqrt(2/3 dev(dE) : dev(dE)) / (t_k - t_{k-1}), dE = E_e(t_k) - E_e(t_{k-1}), the
  kernel's effective-rate measure applied to the strain increment over the interval;
* result: max_k rate_k.

For a homogeneous isochoric uniaxial stretch at constant logarithmic rate r this is r exactly
(the true strain rate; an engineering compression rate eps_dot is r = eps_dot / lambda). An
oscillation of period T much shorter than the interval adds at most its strain range / interval.
"""

from __future__ import annotations

import numpy as np

#: sample times within this share of the interval of a multiple count as on time (round-off)
_TIME_SLACK = 1e-9


def mean_deformation_gradient(x: np.ndarray, hexes: np.ndarray, B: np.ndarray) -> np.ndarray:
    """F_e = sum_a x_a (x) B_a for every element: (n_elems, 3, 3) from nodal positions ``x``
    (n_nodes, 3), connectivity ``hexes`` (n_elems, 8) and mean gradients ``B`` (n_elems, 8, 3)."""
    return np.einsum("eai,eaj->eij", x[hexes], B)


def hencky_strain(F: np.ndarray) -> np.ndarray:
    """Lagrangian Hencky strain ln U = 1/2 ln(F^T F), (n, 3, 3), by the symmetric eigen-split."""
    C = np.einsum("eki,ekj->eij", F, F)
    w, V = np.linalg.eigh(C)
    if not np.all(w > 0.0):
        e = int(np.flatnonzero(~(w > 0.0).all(axis=1))[0])
        raise ValueError(f"element {e}: F^T F is not positive definite (inverted element)")
    return np.einsum("eik,ek,ejk->eij", V, 0.5 * np.log(w), V)


def effective_rate(dE: np.ndarray, dt: float) -> np.ndarray:
    """sqrt(2/3 dev(dE) : dev(dE)) / dt per element for strain increments ``dE`` (n, 3, 3)."""
    dev = dE - (np.trace(dE, axis1=1, axis2=2) / 3.0)[:, None, None] * np.eye(3)
    return np.sqrt(2.0 / 3.0 * np.einsum("eij,eij->e", dev, dev)) / dt


class SampledStrainRate:
    """Running maximum of the sampled effective strain rate (module docstring) of every element.

    ``sample(t, x)`` is called after each cycle; it takes a sample at the first time at or after
    each multiple of ``interval`` from ``t0`` and uses the actual time since the previous sample
    as the interval, so late samples (a cycle does not land on the multiple) stay exact."""

    def __init__(self, hexes: np.ndarray, B: np.ndarray, interval: float, t0: float,
                 x0: np.ndarray) -> None:
        if not (interval > 0.0 and np.isfinite(interval)):
            raise ValueError(f"strain_rate_interval = {interval!r} is out of range: allowed "
                             "(0, inf) s")
        self.hexes, self.B, self.interval = hexes, B, float(interval)
        self.t_last = float(t0)
        self.next_time = self.t_last + self.interval
        self.strain = hencky_strain(mean_deformation_gradient(x0, hexes, B))
        self.max_rate = np.zeros(hexes.shape[0])
        self.samples = 0

    def sample(self, t: float, x: np.ndarray) -> bool:
        """Take a sample if one is due at time ``t`` (positions ``x``); return whether it did."""
        if t < self.next_time - _TIME_SLACK * self.interval:
            return False
        strain = hencky_strain(mean_deformation_gradient(x, self.hexes, self.B))
        np.maximum(self.max_rate, effective_rate(strain - self.strain, t - self.t_last),
                   out=self.max_rate)
        self.strain, self.t_last = strain, float(t)
        while self.next_time <= t + _TIME_SLACK * self.interval:
            self.next_time += self.interval
        self.samples += 1
        return True
