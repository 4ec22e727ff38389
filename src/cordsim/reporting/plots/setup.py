"""Figs 1-2: the indentation and impact model set-ups, drawn from the actual meshes.

Fig. 1 (indentation, paper Fig. 1 A/B): an isometric view of the cord-pia mesh on its rigid
support under the flat-ended cylindrical indenter, and the transverse cross-section with the cord
and pia coloured differently and the dimensions called out. Fig. 2 (impact, paper Fig. 2 A/B):
the same two views with pellet I above mid-span, and the three pellet faces, whose diameters follow
from the face areas (d = 2 sqrt(A / pi)). Quarter meshes are mirrored about their symmetry planes
(x = 0, z = 0) for display; the mirrored copies are drawn lighter so the modelled part stays
visible. Only surface faces are drawn (``outer`` and ``end`` face sets, a few thousand quads).

Inputs are SI (m, m^2); the figures are labelled in mm. The dimensions written on a figure are
exactly the ones passed in (rigid bodies) or stored in the mesh's generating spec (cross-section),
so a test can read them back.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from cordsim.mesh.model import Mesh  # noqa: E402
from cordsim.mesh.spec import MeshSpec  # noqa: E402

PART_COLORS = {"cord": "#e8a87c", "pia": "#6a8fc7"}
RIGID_COLOR = "0.55"
MIRROR_LIGHTEN = 0.6  # share of white blended into mirrored copies
LIGHT = np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])
MM = 1e3  # m -> mm for display


def pellet_diameter(face_area: float) -> float:
    """Diameter (m) of a circular pellet face of ``face_area`` (m^2)."""
    if not (math.isfinite(face_area) and face_area > 0):
        raise ValueError(f"pellet face area = {face_area!r} m^2 is invalid; allowed: > 0")
    return 2.0 * math.sqrt(face_area / math.pi)


def face_parts(mesh: Mesh, faces: np.ndarray) -> np.ndarray:
    """Part name of each quad: ``cord`` when all four nodes belong to cord elements, else ``pia``
    (a pia face always has nodes on the outer surface, which no cord element touches)."""
    cord_nodes = np.zeros(len(mesh.nodes), dtype=bool)
    cord_nodes[mesh.hexes[mesh.elements_of("cord")].ravel()] = True
    return np.where(cord_nodes[faces].all(axis=1), "cord", "pia")


def mirror_images(spec: MeshSpec) -> list[tuple[np.ndarray, bool]]:
    """(sign vector on x, y, z; is-mirrored) of each copy that makes up the full specimen."""
    signs_x = [1.0] if spec.symmetry == "full" else [1.0, -1.0]
    signs_z = [1.0, -1.0] if spec.symmetry == "quarter" else [1.0]
    return [(np.array([sx, 1.0, sz]), (sx, sz) != (1.0, 1.0)) for sx in signs_x for sz in signs_z]


def section_faces(mesh: Mesh) -> np.ndarray:
    """Quads of the transverse section at the lowest z of the mesh (mid-span for a quarter
    model, one end otherwise), from the ``symmetry_z`` or ``end`` face set."""
    faces = mesh.face_sets.get("symmetry_z", mesh.face_sets["end"])
    z = mesh.nodes[faces, 2]
    return faces[np.isclose(z, z.min(), atol=1e-9).all(axis=1)]


def _check_positive(key: str, value: float, unit: str) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"setup figure: {key} = {value!r} is invalid; allowed: > 0 {unit}")


def _shade(color: str, quads: np.ndarray) -> np.ndarray:
    """Lambert-like shading of flat ``color`` by each quad's normal (display coordinates)."""
    n = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    rgb = np.array(to_rgb(color))
    return np.clip(rgb * (0.55 + 0.45 * np.abs(n @ LIGHT))[:, None], 0.0, 1.0)


def _to_display(xyz: np.ndarray) -> np.ndarray:
    """Model (x lateral, y AP, z axial; m) -> 3-D axes (axial, lateral, AP-up; mm)."""
    return MM * xyz[..., [2, 0, 1]]


def _draw_mesh_3d(ax, mesh: Mesh) -> None:
    """Outer and far-end faces of every mirror copy in one collection (so depth sorting holds),
    mirrored copies blended towards white."""
    spec = MeshSpec.from_meta(mesh.meta)
    faces = np.concatenate([mesh.face_sets["outer"], _far_end_faces(mesh)])
    parts = face_parts(mesh, faces)
    all_quads, all_colors = [], []
    for signs, mirrored in mirror_images(spec):
        quads = _to_display(mesh.nodes[faces] * signs)
        colors = np.empty((len(faces), 3))
        for name in np.unique(parts):
            sel = parts == name
            colors[sel] = _shade(_display_color(name, mirrored), quads[sel])
        all_quads.append(quads)
        all_colors.append(colors)
    ax.add_collection3d(Poly3DCollection(np.concatenate(all_quads),
                                         facecolors=np.concatenate(all_colors),
                                         edgecolors=(0, 0, 0, 0.15), linewidths=0.1, zorder=1))


def _display_color(part: str, mirrored: bool) -> np.ndarray:
    """Part colour; mirrored (not modelled) copies are blended towards white."""
    rgb = np.array(to_rgb(PART_COLORS[part]))
    return rgb + MIRROR_LIGHTEN * (1.0 - rgb) if mirrored else rgb


def _far_end_faces(mesh: Mesh) -> np.ndarray:
    """End faces at the largest z (the one visible end of the model)."""
    faces = mesh.face_sets["end"]
    z = mesh.nodes[faces, 2]
    return faces[np.isclose(z, z.max(), atol=1e-9).all(axis=1)]


def _cylinder_3d(ax, radius: float, y0: float, height: float, n: int = 48) -> None:
    """Rigid cylinder, axis along model y through x = z = 0, from y0 to y0 + height."""
    t = np.linspace(0.0, 2.0 * np.pi, n + 1)
    ring = np.stack([radius * np.cos(t), np.zeros_like(t), radius * np.sin(t)], axis=1)
    bottom, top = ring + [0.0, y0, 0.0], ring + [0.0, y0 + height, 0.0]
    sides = np.stack([bottom[:-1], bottom[1:], top[1:], top[:-1]], axis=1)
    quads = _to_display(sides)
    ax.add_collection3d(Poly3DCollection(quads, facecolors=_shade(RIGID_COLOR, quads),
                                         edgecolors="none", zorder=2))
    ax.add_collection3d(Poly3DCollection([_to_display(top)], facecolors=RIGID_COLOR,
                                         edgecolors="0.3", linewidths=0.3, zorder=3))


def _support_3d(ax, half_width: float, half_length: float, y: float) -> None:
    corners = np.array([[-half_width, y, -half_length], [half_width, y, -half_length],
                        [half_width, y, half_length], [-half_width, y, half_length]])
    ax.add_collection3d(Poly3DCollection([_to_display(corners)], facecolors="0.8",
                                         edgecolors="0.4", linewidths=0.5, alpha=0.6,
                                         zorder=0))


def _isometric(ax, mesh: Mesh, radius: float, body_height: float, body_name: str) -> None:
    """Mesh, support plane below and the rigid cylinder (indenter / pellet) above mid-span."""
    spec = MeshSpec.from_meta(mesh.meta)
    a, b, t, length = spec.semi_axis_x, spec.semi_axis_y, spec.pia_thickness, spec.length
    top, half_w = b + t, max(1.6 * (a + t), 1.2 * radius)
    _draw_mesh_3d(ax, mesh)
    _support_3d(ax, half_w, 0.5 * length, -top)
    _cylinder_3d(ax, radius, top, body_height)
    ax.set_xlim(-0.5 * length * MM, 0.5 * length * MM)
    ax.set_ylim(-half_w * MM, half_w * MM)
    ax.set_zlim(-top * MM, (top + body_height) * MM)
    ax.set_box_aspect((length, 2 * half_w, 2 * top + body_height))
    ax.computed_zorder = False  # support < mesh < rigid body on top: fixed drawing order
    ax.view_init(elev=22, azim=58)  # from x > 0, z > 0: the modelled quarter faces the viewer
    ax.set_xlabel("z, axial (mm)", fontsize=6)
    ax.set_ylabel("x, lateral (mm)", fontsize=6)
    ax.set_zlabel("y, AP (mm)", fontsize=6)
    ax.tick_params(labelsize=5)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.text2D(0.02, 0.98, f"{body_name} Ø {2 * radius * MM:.2f} mm (rigid, at mid-span)\n"
              f"specimen L = {length * MM:.1f} mm on a rigid support plane\n"
              "mirrored copies (not modelled) drawn lighter",
              transform=ax.transAxes, fontsize=6, va="top")


def _cross_section(ax, mesh: Mesh, body_width: float | None, body_name: str) -> None:
    """Section polygons (cord and pia colours), cord and pia dimensions, support and rigid body."""
    spec = MeshSpec.from_meta(mesh.meta)
    a, b, t = spec.semi_axis_x, spec.semi_axis_y, spec.pia_thickness
    faces = section_faces(mesh)
    parts = face_parts(mesh, faces)
    for signs, mirrored in mirror_images(spec):
        if signs[2] < 0:  # the z mirror is the same section
            continue
        for name in np.unique(parts):
            polys = MM * (mesh.nodes[faces[parts == name]] * signs)[..., :2]
            ax.add_collection(PolyCollection(polys, facecolors=[_display_color(name, mirrored)],
                                             edgecolors="k", linewidths=0.2,
                                             label=None if mirrored else f"{name} (modelled)"))
    w_out, top = (a + t) * MM, (b + t) * MM
    body = 0.0 if body_width is None else 0.35 * top
    ax.axhline(-top, color="0.3", lw=2.0)
    ax.text(-w_out, -top - 0.15, "rigid support", fontsize=6, va="top")
    _dimension(ax, (-a * MM, -top - 1.0), (a * MM, -top - 1.0), f"cord {2 * a * MM:.2f} mm")
    _dimension(ax, (w_out + 0.5, -b * MM), (w_out + 0.5, b * MM), f"cord {2 * b * MM:.2f} mm",
               vertical=True)
    if t > 0:  # arrow to mid-pia at the eccentric angle 45 degrees
        c45 = math.cos(math.pi / 4)
        ax.annotate(f"pia {t * MM:.2f} mm", xy=((a + 0.5 * t) * MM * c45, (b + 0.5 * t) * MM * c45),
                    xytext=(w_out - 0.5, top + body + 0.9), fontsize=7, ha="right",
                    arrowprops=dict(arrowstyle="->", lw=0.6))
    if body_width is not None:
        w = body_width * MM
        ax.add_patch(Rectangle((-0.5 * w, top), w, body, facecolor=RIGID_COLOR,
                               edgecolor="0.3", gid=f"{body_name}_section"))
        _dimension(ax, (-0.5 * w, top + body + 0.3), (0.5 * w, top + body + 0.3),
                   f"{body_name} Ø {w:.2f} mm")
    half_x = max(w_out, 0.5 * (body_width or 0.0) * MM)
    ax.set_xlim(-half_x - 1.0, half_x + 2.5)
    ax.set_ylim(-top - 2.2, top + body + 1.6)
    ax.set_aspect("equal")
    ax.set_xlabel("x, lateral (mm)", fontsize=7)
    ax.set_ylabel("y, anterior-posterior (mm)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=6, loc="upper left")


def _dimension(ax, p0: tuple[float, float], p1: tuple[float, float], label: str,
               vertical: bool = False) -> None:
    ax.annotate("", xy=p1, xytext=p0, arrowprops=dict(arrowstyle="<->", lw=0.6))
    mid = (0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1]))
    ax.text(*mid, " " + label, fontsize=7, rotation=90 if vertical else 0,
            ha="left" if vertical else "center", va="center" if vertical else "bottom")


def fig1(mesh: Mesh, indenter_diameter: float, indenter_height: float) -> plt.Figure:
    """Indentation set-up: isometric view (A) and cross-section with dimensions (B)."""
    _check_positive("indenter_diameter", indenter_diameter, "m")
    _check_positive("indenter_height", indenter_height, "m")
    spec = MeshSpec.from_meta(mesh.meta)
    fig = plt.figure(figsize=(10.5, 4.4))
    grid = fig.add_gridspec(1, 2, wspace=0.3)
    ax3 = fig.add_subplot(grid[0], projection="3d")
    _isometric(ax3, mesh, 0.5 * indenter_diameter, indenter_height, "indenter")
    area = math.pi * (0.5 * indenter_diameter * MM) ** 2
    ax3.set_title(f"A: indentation set-up, isometric ({spec.name}; face {area:.1f} mm$^2$)",
                  fontsize=8)
    ax = fig.add_subplot(grid[1])
    _cross_section(ax, mesh, indenter_diameter, "indenter")
    ax.set_title("B: transverse cross-section (prismatic specimen)", fontsize=8)
    fig.suptitle("Fig. 1: transverse indentation model (Fradet et al. 2016), from the mesh",
                 fontsize=9)
    return fig


def fig2(mesh: Mesh, pellet_face_areas: Sequence[float], pellet_names: Sequence[str],
         pellet_height: float, pellet_mass: float) -> plt.Figure:
    """Impact set-up: isometric view with pellet ``pellet_names[0]`` (A), cross-section with
    dimensions (B) and the pellet faces with their areas and diameters (C)."""
    if len(pellet_face_areas) == 0 or len(pellet_face_areas) != len(pellet_names):
        raise ValueError(f"setup figure: pellet_names = {list(pellet_names)!r} is invalid; "
                         f"allowed: one name per face area ({len(pellet_face_areas)})")
    diameters = [pellet_diameter(area) for area in pellet_face_areas]
    _check_positive("pellet_height", pellet_height, "m")
    _check_positive("pellet_mass", pellet_mass, "kg")
    spec = MeshSpec.from_meta(mesh.meta)
    fig = plt.figure(figsize=(15.0, 4.6))
    grid = fig.add_gridspec(1, 3, width_ratios=(1.8, 1.0, 1.0), wspace=0.25)
    ax3 = fig.add_subplot(grid[0], projection="3d")
    _isometric(ax3, mesh, 0.5 * diameters[0], pellet_height, f"pellet {pellet_names[0]}")
    ax3.set_title(f"A: impact set-up, isometric ({spec.name})", fontsize=8)
    ax = fig.add_subplot(grid[1])
    _cross_section(ax, mesh, None, "pellet")
    ax.set_title("B: transverse cross-section (prismatic specimen)", fontsize=8)
    axp = fig.add_subplot(grid[2])
    _pellet_faces(axp, pellet_face_areas, pellet_names)
    axp.set_title(f"C: pellet faces ({pellet_mass * 1e3:g} g each)", fontsize=8)
    fig.suptitle("Fig. 2: transverse pellet impact model (Persson et al. 2009), from the mesh",
                 fontsize=9)
    return fig


def _pellet_faces(ax, areas: Sequence[float], names: Sequence[str]) -> None:
    """The pellet faces as circles of the diameter their area implies, side by side."""
    x = 0.0
    for area, name in zip(areas, names):
        r = 0.5 * pellet_diameter(area) * MM
        x += r
        ax.add_patch(Circle((x, 0.0), r, facecolor=RIGID_COLOR, edgecolor="0.2",
                            gid=f"pellet {name}"))
        ax.text(x, -r - 1.0, f"pellet {name}\n{area * MM**2:.1f} mm$^2$\nØ {2 * r:.2f} mm",
                fontsize=7, ha="center", va="top")
        x += r + 3.0
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.08, 0.45)
    ax.set_xlabel("mm", fontsize=7)
    ax.tick_params(labelsize=6)
