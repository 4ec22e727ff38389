"""Mesh quality report: one row per mesh, computed with vectorised NumPy.

Reports element counts by part, the minimum scaled Jacobian (corner Jacobian of unit edge
vectors, min over the 8 corners; 1 for a cube, <= 0 inverted), the aspect-ratio range (longest /
shortest edge of each element), the edge-length range and the cord and pia volumes against the
exact ones (ellipse area, Steiner layer area, times the modelled length and symmetry share).
:func:`check` enforces the quality bar and names the offending value.
"""

from __future__ import annotations

from typing import Any

from cordsim.mesh import ellipse, hexgeom
from cordsim.mesh.model import Mesh
from cordsim.mesh.spec import MeshSpec


def exact_volumes(spec: MeshSpec) -> dict[str, float]:
    """Exact cord and pia volumes of the modelled region, m^3."""
    scale = spec.length * spec.volume_fraction
    a, b, t = spec.semi_axis_x, spec.semi_axis_y, spec.pia_thickness
    out = {"cord": ellipse.area(a, b) * scale}
    if t > 0:
        out["pia"] = ellipse.offset_layer_area(a, b, t) * scale
    return out


def report(mesh: Mesh) -> dict[str, Any]:
    """Quality row of ``mesh`` (lengths in mm, volumes in mm^3 for readability of the table)."""
    spec = MeshSpec.from_meta(mesh.meta)
    xyz = mesh.nodes[mesh.hexes]
    sj = hexgeom.corner_jacobians(xyz, scaled=True).min(axis=1)
    edges = hexgeom.edge_lengths(xyz)
    aspect = edges.max(axis=1) / edges.min(axis=1)
    vol = hexgeom.volumes(xyz)
    row: dict[str, Any] = {
        "mesh": spec.name, "n_nodes": len(mesh.nodes), "n_elements": len(mesh.hexes),
        "min_scaled_jacobian": float(sj.min()),
        "n_inverted": int((hexgeom.corner_jacobians(xyz, scaled=False) <= 0).any(axis=1).sum()),
        "aspect_ratio_min": float(aspect.min()), "aspect_ratio_max": float(aspect.max()),
        "edge_min_mm": float(edges.min() * 1e3), "edge_max_mm": float(edges.max() * 1e3),
    }
    for name, exact in exact_volumes(spec).items():
        in_part = mesh.part == mesh.part_names.index(name)
        got = float(vol[in_part].sum())
        row[f"n_{name}"] = int(in_part.sum())
        row[f"volume_{name}_mm3"] = got * 1e9
        row[f"volume_{name}_exact_mm3"] = exact * 1e9
        row[f"volume_{name}_rel_error"] = got / exact - 1.0
    return row


def check(row: dict[str, Any], min_scaled_jacobian: float, max_volume_rel_error: float) -> None:
    """Raise ValueError naming the first quality-bar violation of a :func:`report` row."""
    if row["n_inverted"] > 0:
        raise ValueError(f"mesh {row['mesh']}: n_inverted = {row['n_inverted']}; allowed: 0")
    if row["min_scaled_jacobian"] < min_scaled_jacobian:
        raise ValueError(f"mesh {row['mesh']}: min_scaled_jacobian = {row['min_scaled_jacobian']:.3f}; "
                         f"allowed: >= {min_scaled_jacobian}")
    for key, value in row.items():
        if key.endswith("_rel_error") and abs(value) > max_volume_rel_error:
            raise ValueError(f"mesh {row['mesh']}: {key} = {value:.2e}; allowed: |.| <= {max_volume_rel_error}")
