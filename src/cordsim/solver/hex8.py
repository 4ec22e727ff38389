"""Trilinear hexahedron (hex8) reference geometry: shape-function derivatives, Gauss rule, lumped
mass and the Flanagan-Belytschko hourglass vectors.

Node order is Gmsh / LS-DYNA: nodes 0-3 on the face zeta = -1 counter-clockwise from
(-1, -1, -1), nodes 4-7 above them on zeta = +1. Everything here depends only on the reference
(undeformed) mesh, so it is computed once per run; the per-cycle kinematics live in
:mod:`cordsim.solver.elements`.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: natural coordinates of the 8 nodes, (8, 3)
NODE_XI = np.array(
    [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
     [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)

#: 2x2x2 Gauss points (weights are all 1), ordered like the nodes
GAUSS_XI = NODE_XI / np.sqrt(3.0)

#: the 6 faces as local node indices (outward for a positive-volume element)
FACES = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4],
                  [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]], dtype=np.int64)

#: Flanagan-Belytschko hourglass base vectors Gamma (8, 4): eta*zeta, zeta*xi, xi*eta, xi*eta*zeta
HOURGLASS_BASE = np.stack([NODE_XI[:, 1] * NODE_XI[:, 2], NODE_XI[:, 2] * NODE_XI[:, 0],
                           NODE_XI[:, 0] * NODE_XI[:, 1],
                           NODE_XI[:, 0] * NODE_XI[:, 1] * NODE_XI[:, 2]], axis=1)


def shape_values(xi: np.ndarray) -> np.ndarray:
    """N_a at natural point ``xi`` (3,) -> (8,)."""
    return 0.125 * np.prod(1.0 + NODE_XI * xi, axis=1)


def shape_derivatives(xi: np.ndarray) -> np.ndarray:
    """dN_a/dxi_j at natural point ``xi`` (3,) -> (8, 3)."""
    f = 1.0 + NODE_XI * xi
    d = np.empty((8, 3))
    d[:, 0] = 0.125 * NODE_XI[:, 0] * f[:, 1] * f[:, 2]
    d[:, 1] = 0.125 * NODE_XI[:, 1] * f[:, 0] * f[:, 2]
    d[:, 2] = 0.125 * NODE_XI[:, 2] * f[:, 0] * f[:, 1]
    return d


#: the trilinear modes (8 modes, 8 nodes): u = sum_m c_m phi_m(xi) with phi = 1, xi, eta, zeta,
#: eta zeta, zeta xi, xi eta, xi eta zeta, and c_m = (1/8) sum_a MODES[m, a] u_a
MODES = np.stack([np.ones(8), NODE_XI[:, 0], NODE_XI[:, 1], NODE_XI[:, 2],
                  NODE_XI[:, 1] * NODE_XI[:, 2], NODE_XI[:, 2] * NODE_XI[:, 0],
                  NODE_XI[:, 0] * NODE_XI[:, 1], NODE_XI[:, 0] * NODE_XI[:, 1] * NODE_XI[:, 2]])

#: dN/dxi at the 8 Gauss points (8 points, 8 nodes, 3) and at the centre (8, 3)
DN_GAUSS = np.stack([shape_derivatives(p) for p in GAUSS_XI])
DN_CENTRE = shape_derivatives(np.zeros(3))
#: N at the 8 Gauss points (8 points, 8 nodes)
N_GAUSS = np.stack([shape_values(p) for p in GAUSS_XI])


@njit(parallel=True, cache=True)
def reference_geometry(X, hexes, dn_gauss, n_gauss, gamma_base):
    """Per element: reference volume V0, the mean gradient B = (1/V0) int dN/dX dV (n, 8, 3),
    the Flanagan-Belytschko hourglass vectors gamma (n, 8, 4), the consistent nodal volume
    int N_a dV (n, 8) used for the lumped (row-sum) mass, and min det J0 (inverted if <= 0)."""
    ne = hexes.shape[0]
    V0 = np.zeros(ne)
    B = np.zeros((ne, 8, 3))
    gamma = np.zeros((ne, 8, 4))
    nodal_volume = np.zeros((ne, 8))
    min_det = np.empty(ne)
    for e in prange(ne):
        xe = np.empty((8, 3))
        for a in range(8):
            xe[a] = X[hexes[e, a]]
        min_det[e] = np.inf
        for g in range(8):
            J0 = xe.T @ dn_gauss[g]
            det = np.linalg.det(J0)
            min_det[e] = min(min_det[e], det)
            dndx = dn_gauss[g] @ np.linalg.inv(J0)
            V0[e] += det
            for a in range(8):
                nodal_volume[e, a] += n_gauss[g, a] * det
                for i in range(3):
                    B[e, a, i] += dndx[a, i] * det
        B[e] /= V0[e]
        # gamma_a = (Gamma_a - (sum_b Gamma_b X_b) . B_a) / 8 is orthogonal to every linear field
        for k in range(4):
            h = np.zeros(3)
            for b in range(8):
                h += gamma_base[b, k] * xe[b]
            for a in range(8):
                gamma[e, a, k] = 0.125 * (gamma_base[a, k] - (h[0] * B[e, a, 0] + h[1] * B[e, a, 1]
                                                             + h[2] * B[e, a, 2]))
    return V0, B, gamma, nodal_volume, min_det
