"""Figs 1-2 (model set-ups): built from a small real mesh; the dimensions drawn are the ones
passed (rigid bodies) or stored in the mesh spec (cross-section); the cord / pia split of the
drawn faces and the mirror copies are checked against the mesh geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.patches import Circle, Rectangle
from matplotlib.text import Text

from cordsim.io import save_figure
from cordsim.mesh import MeshSpec, build, load, save
from cordsim.mesh.ellipse import area, offset_layer_area
from cordsim.reporting.plots.setup import (face_parts, fig1, fig2, mirror_images, pellet_diameter,
                                           section_faces)

A, B, T = 4.5e-3, 3.15e-3, 0.13e-3
AREAS = [314e-6, 157e-6, 78.5e-6]


@pytest.fixture(scope="module")
def mesh(tmp_path_factory):
    """A coarse quarter indentation-like mesh, through its .npz file as the workflow reads it."""
    path = tmp_path_factory.mktemp("mesh") / "demo.npz"
    save(build(MeshSpec("demo", A, B, T, 6e-3, 1.0e-3, "quarter")), path)
    return load(path)


def texts(fig) -> list[str]:
    return [t.get_text() for t in fig.findobj(Text)]


def polygon_area(xy: np.ndarray) -> np.ndarray:
    """Shoelace area of each (n, 4, 2) quad (absolute)."""
    x, y = xy[..., 0], xy[..., 1]
    return 0.5 * np.abs((x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1))


def test_section_faces_split_cord_and_pia_with_the_exact_areas(mesh):
    faces = section_faces(mesh)
    parts = face_parts(mesh, faces)
    xy = mesh.nodes[faces][..., :2]
    assert np.allclose(mesh.nodes[faces, 2], 0.0)  # quarter model: the mid-span plane
    # area-preserving boundary nodes give the exact section to O(h^4) (measured here: -2e-4 cord,
    # -3e-4 pia); 2e-3 still fails if one face is put in the wrong part (a cord face is ~4% of the
    # cord half-section, a pia face ~7% of the pia one)
    # (a quarter model is x >= 0, z >= 0: its section is half the ellipse)
    assert polygon_area(xy[parts == "cord"]).sum() == pytest.approx(area(A, B) / 2, rel=2e-3)
    assert polygon_area(xy[parts == "pia"]).sum() == pytest.approx(
        offset_layer_area(A, B, T) / 2, rel=2e-3)
    # exactly one pia element through the thickness: one pia face per outer boundary edge
    assert (parts == "pia").sum() == len(mesh.face_sets["outer"]) / round(3e-3 / 1e-3)


def test_outer_faces_are_pia_and_without_pia_everything_is_cord(mesh):
    assert set(face_parts(mesh, mesh.face_sets["outer"])) == {"pia"}
    bare = build(MeshSpec("bare", A, B, 0.0, 4e-3, 1.0e-3, "quarter"))
    assert set(face_parts(bare, bare.face_sets["outer"])) == {"cord"}


@pytest.mark.parametrize("symmetry, n_copies", [("quarter", 4), ("half", 2), ("full", 1)])
def test_mirror_copies_rebuild_the_full_specimen(symmetry, n_copies):
    spec = MeshSpec("demo", A, B, T, 6e-3, 1.0e-3, symmetry)
    copies = mirror_images(spec)
    assert len(copies) == n_copies
    assert [mirrored for _, mirrored in copies].count(False) == 1  # the modelled part, once
    assert all(signs[1] == 1.0 for signs, _ in copies)  # never mirrored across the AP axis


def test_fig1_draws_the_passed_indenter_and_the_mesh_dimensions(mesh, tmp_path):
    fig = fig1(mesh, indenter_diameter=5e-3, indenter_height=4e-3)
    save_figure(fig, tmp_path / "fig1")
    assert (tmp_path / "fig1.png").stat().st_size > 0 and (tmp_path / "fig1.pdf").stat().st_size > 0
    labels = texts(fig)
    assert any("indenter Ø 5.00 mm" in s for s in labels)
    assert "face 19.6 mm$^2$" in fig.axes[0].get_title()  # pi (2.5 mm)^2 = 19.63 mm^2 (paper: 19.6)
    for expected in ("cord 9.00 mm", "cord 6.30 mm", "pia 0.13 mm", "specimen L = 6.0 mm"):
        assert any(expected in s for s in labels), expected
    (rect,) = [p for p in fig.axes[1].patches if isinstance(p, Rectangle) and p.get_gid()]
    assert rect.get_width() == pytest.approx(5.0, rel=1e-12)  # mm, drawn = passed
    assert rect.get_y() == pytest.approx((B + T) * 1e3, rel=1e-12)  # resting on the pia


def test_fig2_pellet_faces_have_the_passed_areas(mesh, tmp_path):
    fig = fig2(mesh, AREAS, ["I", "II", "III"], pellet_height=10e-3, pellet_mass=7e-3)
    save_figure(fig, tmp_path / "fig2.png")
    assert (tmp_path / "fig2.png").exists() and (tmp_path / "fig2.pdf").exists()
    circles = [p for p in fig.axes[2].patches if isinstance(p, Circle)]
    assert [c.get_gid() for c in circles] == ["pellet I", "pellet II", "pellet III"]
    for c, a in zip(circles, AREAS):
        assert math.pi * c.get_radius() ** 2 == pytest.approx(a * 1e6, rel=1e-12)  # mm^2
    labels = texts(fig)
    # paper: 314 mm^2 is a 20 mm pellet face, 78.5 mm^2 a 10 mm one (2 sqrt(A / pi))
    for expected in ("Ø 19.99 mm", "Ø 14.14 mm", "Ø 10.00 mm", "pellet I Ø 19.99 mm",
                     "78.5 mm$^2$"):
        assert any(expected in s for s in labels), expected
    assert "7 g each" in fig.axes[2].get_title()


def test_pellet_diameter_inverts_the_face_area():
    assert pellet_diameter(math.pi * 0.005**2) == pytest.approx(0.01, rel=1e-15)


@pytest.mark.parametrize("call, message", [
    (lambda m: fig1(m, 0.0, 4e-3), "indenter_diameter = 0.0"),
    (lambda m: fig1(m, 5e-3, float("nan")), "indenter_height = nan"),
    (lambda m: fig2(m, [314e-6, -1.0], ["I", "II"], 10e-3, 7e-3), "pellet face area = -1.0"),
    (lambda m: fig2(m, AREAS, ["I", "II"], 10e-3, 7e-3), "pellet_names = ['I', 'II']"),
    (lambda m: fig2(m, AREAS, ["I", "II", "III"], 10e-3, 0.0), "pellet_mass = 0.0"),
])
def test_bad_dimensions_are_named(mesh, call, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        call(mesh)


@pytest.mark.parametrize("symmetry, pia", [("full", T), ("half", T), ("quarter", 0.0)])
def test_fig1_other_symmetries_and_no_pia(symmetry, pia):
    bare = build(MeshSpec("demo", A, B, pia, 4e-3, 1.0e-3, symmetry))
    fig = fig1(bare, indenter_diameter=5e-3, indenter_height=4e-3)
    labels = texts(fig)
    assert any("pia 0.13 mm" in s for s in labels) == (pia > 0)  # no pia, no call-out
    section = fig.axes[1].collections
    # one section per part, plus its x-mirror unless the model is full (the z-mirror is the same)
    assert len(section) == (1 if symmetry == "full" else 2) * (2 if pia > 0 else 1)
