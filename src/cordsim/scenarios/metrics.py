"""Injury metrics of the impact case from solver output (paper Discussion, Figs 12-13).

Pure NumPy on mesh arrays and nodal positions, so each function can be checked by hand:

* :func:`plane_faces` / :func:`section_area`: the mid-span cross-section (hex faces lying on a
  plane z = const) and its deformed area by the shoelace formula, per part. The section of a
  quarter model at z = 0 is the half-section x >= 0; area *reductions* are ratios, so no factor.
* :func:`transverse_thickness` / :func:`transverse_compression`: the anterior-posterior (y)
  extent of a node set (the impact case passes the two outer mid-span nodes on the pellet axis)
  and 1 - h / h0 (the paper's "transverse compression", 63/70/76%).
* :func:`element_centroids` and :func:`volume_fractions`: cord volume fraction above a strain
  rate (27.4/21.4/14.0% above 77.22 /s) and the pia maximum principal strain distribution in the
  impact zone (pellet diameter plus one cord diameter on either side), through
  :mod:`cordsim.analysis.volume_fraction`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cordsim.analysis.volume_fraction import (VolumeDistribution, cumulative_distribution,
                                              fraction_at_or_above, impact_zone_mask)
from cordsim.solver.hex8 import FACES as HEX_FACES



def plane_faces(hexes: np.ndarray, on_plane: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hex faces whose four nodes all lie on a plane: ``(quads (n, 4) node ids, element ids)``.

    ``on_plane`` is the node set of the plane (e.g. ``symmetry_z``, the mid-span of a quarter
    model). Each element contributes at most one face (a hex has one face per plane)."""
    hexes = np.asarray(hexes)
    mask = np.zeros(int(hexes.max()) + 1, dtype=bool)
    ids = np.asarray(on_plane, dtype=np.int64)
    if ids.size == 0:
        raise ValueError("on_plane: empty node set; the section plane has no nodes")
    mask[ids[ids <= hexes.max()]] = True
    local = mask[hexes[:, HEX_FACES]].all(axis=2)  # (ne, 6)
    elem, face = np.nonzero(local)
    if elem.size == 0:
        raise ValueError("on_plane: no element face has all four nodes in the set")
    return hexes[elem[:, None], HEX_FACES[face]], elem


def quad_areas(xy: np.ndarray) -> np.ndarray:
    """Areas of planar quads from their (n, 4, 2) in-plane corner coordinates (shoelace, |.|)."""
    x, y = xy[..., 0], xy[..., 1]
    return 0.5 * np.abs(np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1))


def section_area(x: np.ndarray, quads: np.ndarray, weights: np.ndarray | None = None) -> float:
    """Area of the section made of ``quads`` at nodal positions ``x`` (n_nodes, 3), projected
    on the x-y plane (the section nodes stay on z = const by symmetry); ``weights`` (n_quads,)
    selects or weights faces (e.g. one part)."""
    a = quad_areas(np.asarray(x)[quads][..., :2])
    return float(a.sum() if weights is None else a @ weights)


def transverse_thickness(x: np.ndarray, nodes: np.ndarray) -> float:
    """Anterior-posterior (y) extent of ``nodes`` at positions ``x``, m."""
    y = np.asarray(x)[np.asarray(nodes, dtype=np.int64), 1]
    if y.size == 0:
        raise ValueError("nodes: empty node set")
    return float(y.max() - y.min())


def transverse_compression(h, h0: float, depth: float | None = None) -> np.ndarray:
    """(h0 - h) / depth: the thickness lost since ``h0`` as a share of ``depth`` (> 0; the
    initial thickness ``h0`` itself by default, 1 - h / h0)."""
    depth = h0 if depth is None else depth
    if not depth > 0:
        raise ValueError(f"depth = {depth!r}: must be > 0 m")
    return (h0 - np.asarray(h, dtype=float)) / depth


def element_centroids(nodes: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    """Reference centroids (n_elems, 3): the mean of each hex's eight nodes."""
    return np.asarray(nodes)[np.asarray(hexes)].mean(axis=1)


@dataclass(frozen=True)
class VolumeFractions:
    """Fig. 12 / Fig. 13 quantities: cord fraction above the rate threshold, its distribution,
    and the pia maximum principal strain distribution in the impact zone."""

    cord_fraction_above_rate: float
    cord_rate: VolumeDistribution
    pia_strain: VolumeDistribution | None


def volume_fractions(rate_max: np.ndarray, strain_max: np.ndarray, volume: np.ndarray,
                     part: np.ndarray, part_names: tuple[str, ...], centroid_z: np.ndarray,
                     rate_threshold: float, pellet_diameter: float, cord_diameter: float,
                     rate_grid: np.ndarray, strain_grid: np.ndarray) -> VolumeFractions:
    """Per-element maxima over the contact (the sampled "maximum mean" effective strain rate of
    :mod:`cordsim.solver.strain_rate`, 1/s; max principal strain) weighted by
    reference volume: the cord share with rate >= ``rate_threshold``, the cord distribution on
    ``rate_grid`` and the pia distribution on ``strain_grid`` inside the impact zone centred at
    z = 0 (``pia_strain`` is None for a model without pia)."""
    cord = np.asarray(part) == part_names.index("cord")
    above = fraction_at_or_above(rate_max, volume, rate_threshold, mask=cord)
    rate = cumulative_distribution(rate_max, volume, rate_grid, mask=cord)
    pia_strain = None
    if "pia" in part_names:
        zone = impact_zone_mask(centroid_z, pellet_diameter, cord_diameter)
        pia = (np.asarray(part) == part_names.index("pia")) & zone
        pia_strain = cumulative_distribution(strain_max, volume, strain_grid, mask=pia)
    return VolumeFractions(above, rate, pia_strain)
