"""Tests of cordsim.mesh: topology, sets, geometry against exact answers, paper facts, files.

Coarse porcine meshes (1.0 mm, 8 mm long) keep the file fast; the paper-facts test builds the
paper's 0.8 mm impact model at full length (about 48k hexes, a few seconds).
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import gmsh
import numpy as np
import pytest
import yaml

from cordsim.mesh import MeshSpec, build, ellipse, hexgeom, load, report, save, spec_from_config, topology
from cordsim.mesh.divisions import plan
from cordsim.mesh.lsdyna import write_keyword
from cordsim.mesh.quality import check
from cordsim.mesh.spec import catalogue

A, B, T = 4.5e-3, 3.15e-3, 0.13e-3  # porcine section (data/paper/assumptions.csv)
L, H = 8e-3, 1.0e-3
ROOT = Path(__file__).resolve().parents[1]


def _spec(symmetry="quarter", **kw):
    return MeshSpec(**{"case": "test", "semi_axis_x": A, "semi_axis_y": B, "pia_thickness": T,
                       "length": L, "element_size": H, "symmetry": symmetry, **kw})


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Meshes by key, the quarter one also written as .msh."""
    tmp = tmp_path_factory.mktemp("meshes")
    out = {"msh": tmp / "quarter.msh"}
    out["quarter"] = build(_spec(), out["msh"])
    out["half"] = build(_spec("half"))
    out["full"] = build(_spec("full"))
    out["exact_nodes"] = build(_spec(area_preserving=False))
    out["no_pia"] = build(_spec(pia_thickness=0.0))
    return out


def _face_normals(mesh, quads):
    p = mesh.nodes[quads]
    return np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), p.mean(axis=1)


def _ellipse_level(xyz):
    return (xyz[:, 0] / A) ** 2 + (xyz[:, 1] / B) ** 2 - 1.0


# --- topology -------------------------------------------------------------------------------------

@pytest.mark.parametrize("key", ["quarter", "half", "full", "no_pia"])
def test_hex8_only_positive_and_no_orphans(built, key):
    mesh = built[key]
    assert mesh.hexes.dtype == np.int64 and mesh.hexes.shape[1] == 8
    assert (hexgeom.corner_jacobians(mesh.nodes[mesh.hexes], scaled=False) > 0).all()
    assert np.unique(mesh.hexes).size == len(mesh.nodes)
    # min scaled Jacobian of the 135-degree O-grid corner elements is sin(135 deg) = 0.7071
    assert report(mesh)["min_scaled_jacobian"] == pytest.approx(math.sin(0.75 * math.pi), abs=1e-3)


def test_compact_and_orient_repair_what_they_should():
    nodes = np.array([[9, 9, 9], [0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                      [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)  # node 0 orphan
    hexes = np.array([[1, 2, 3, 4, 5, 6, 7, 8]])[:, hexgeom.FLIP]  # inverted unit cube
    kept, conn = topology.compact(nodes, hexes)
    assert len(kept) == 8 and np.array_equal(kept[conn], nodes[hexes])
    fixed = topology.orient(kept, conn)
    assert hexgeom.volumes(kept[fixed]) == pytest.approx([1.0], rel=1e-12)
    assert hexgeom.volumes(kept[conn]) == pytest.approx([-1.0], rel=1e-12)


def test_one_element_through_the_pia_of_exact_thickness(built):
    mesh = built["exact_nodes"]  # nodes exactly on the curves: thickness is t to rounding
    pia = mesh.hexes[mesh.elements_of("pia")]
    on_interface = np.isin(pia, mesh.node_sets["interface"]).sum(axis=1)
    on_outer = np.isin(pia, mesh.node_sets["outer"]).sum(axis=1)
    assert (on_interface == 4).all() and (on_outer == 4).all()
    assert len(pia) == len(mesh.face_sets["outer"]) == len(mesh.face_sets["interface"])
    inner = mesh.nodes[mesh.node_sets["interface"]]
    assert np.abs(_ellipse_level(inner)).max() < 1e-12
    theta = np.arctan2(inner[:, 1] / B, inner[:, 0] / A)
    target = ellipse.point(A, B, theta) + T * ellipse.normal(A, B, theta)
    outer_xy = mesh.nodes[mesh.node_sets["outer"], :2]
    # every outer node is the exact offset of one interface node (nearest target within 1e-12 m)
    dist = np.linalg.norm(outer_xy[:, None, :] - target[None, :, :], axis=-1).min(axis=1)
    assert dist.max() < 1e-12


def test_sets_lie_on_their_planes_are_disjoint_and_cover_the_boundary(built):
    mesh = built["quarter"]
    x, z = mesh.nodes[:, 0], mesh.nodes[:, 2]
    assert np.all(x[mesh.node_sets["symmetry_x"]] == 0.0)
    assert np.all(z[mesh.node_sets["symmetry_z"]] == 0.0)
    assert np.allclose(z[mesh.node_sets["end"]], 0.5 * L, rtol=0, atol=1e-15)
    cord_nodes = np.unique(mesh.hexes[mesh.elements_of("cord")])
    pia_nodes = np.unique(mesh.hexes[mesh.elements_of("pia")])
    assert np.array_equal(mesh.node_sets["interface"], np.intersect1d(cord_nodes, pia_nodes))
    # boundary faces counted independently (a face of exactly one hex)
    count = Counter(tuple(sorted(f)) for f in mesh.hexes[:, hexgeom.FACES].reshape(-1, 4))
    boundary = {f for f, n in count.items() if n == 1}
    keys = {name: {tuple(sorted(f)) for f in quads} for name, quads in mesh.face_sets.items()}
    outside = [keys[k] for k in ("outer", "end", "symmetry_x", "symmetry_z")]
    assert set().union(*outside) == boundary and sum(map(len, outside)) == len(boundary)
    assert not keys["interface"] & boundary
    for name, quads in mesh.face_sets.items():
        assert np.array_equal(mesh.node_sets[name], np.unique(quads))


@pytest.mark.parametrize("key", ["quarter", "full", "no_pia"])
def test_face_sets_point_outward(built, key):
    mesh = built[key]
    for name, quads in mesh.face_sets.items():
        n, c = _face_normals(mesh, quads)
        if name in ("outer", "interface"):  # along the outward gradient of the ellipse level
            direction = np.stack([c[:, 0] / A**2, c[:, 1] / B**2, 0 * c[:, 2]], axis=1)
        elif name == "end":
            direction = np.stack([0 * c[:, 0], 0 * c[:, 0], np.sign(c[:, 2])], axis=1)
        else:  # symmetry planes: the model lies on the positive side
            direction = -np.eye(3)[0 if name == "symmetry_x" else 2][None, :]
        assert (np.einsum("ij,ij->i", n, np.broadcast_to(direction, n.shape)) > 0).all(), name


def test_msh_file_has_hexes_and_the_same_groups(built):
    mesh = built["quarter"]
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(built["msh"]))
        groups = {gmsh.model.getPhysicalName(d, t): (d, t) for d, t in gmsh.model.getPhysicalGroups()}
        assert set(groups) == {"cord", "pia", "outer", "interface", "end", "symmetry_x", "symmetry_z"}
        n_quads = {}
        for name, (dim, tag) in groups.items():
            count = 0
            for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
                types, elems, _ = gmsh.model.mesh.getElements(dim, ent)
                assert list(types) == [5 if dim == 3 else 3]  # hex8 volumes, quad4 surfaces
                count += len(elems[0])
            n_quads[name] = count
        coords = np.concatenate([gmsh.model.mesh.getNodesForPhysicalGroup(3, groups[p][1])[1].reshape(-1, 3)
                                 for p in ("cord", "pia")])
    finally:
        gmsh.finalize()
    assert n_quads["cord"] == len(mesh.elements_of("cord")) and n_quads["pia"] == len(mesh.elements_of("pia"))
    for name, quads in mesh.face_sets.items():  # Gmsh's groups and the topology's sets agree
        assert n_quads[name] == len(quads), name
    # the .msh carries the same (snapped) coordinates as the .npz: 16-digit text, 1e-15 m
    msh = np.unique(np.round(coords, 15), axis=0)
    assert np.array_equal(msh, np.unique(np.round(mesh.nodes, 15), axis=0))


# --- geometry against exact answers -------------------------------------------------------------

def _half_ring(mesh, node_set):
    """Cross-section polygon (x >= 0, z = 0 layer) of a node set, ordered by angle."""
    xyz = mesh.nodes[mesh.node_sets[node_set]]
    ring = xyz[np.abs(xyz[:, 2]) < 1e-15, :2]
    return ring[np.argsort(np.arctan2(ring[:, 1], ring[:, 0]))]


def _shoelace(poly):
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_volume_equals_the_polygon_and_its_sag_deficit(built):
    mesh = built["exact_nodes"]
    ring = _half_ring(mesh, "interface")  # from (0, -b) to (0, b); closed along x = 0
    polygon = _shoelace(ring)
    cord = hexgeom.volumes(mesh.nodes[mesh.hexes[mesh.elements_of("cord")]]).sum()
    # prismatic hexes: the volume is the polygon area times the length to rounding
    assert cord == pytest.approx(polygon * 0.5 * L, rel=1e-12)
    # the deficit against the exact half ellipse is the chord sag sum kappa l^3 / 12; the next term
    # is O((kappa l)^2) relative: 0.075 (kappa l)^2 = 1.5% per segment for kappa l <= 0.44 here;
    # 3% allows for the curvature varying along a segment
    seg = np.diff(ring, axis=0)
    mid = 0.5 * (ring[1:] + ring[:-1])
    kappa = ellipse.curvature(A, B, np.arctan2(mid[:, 1] / B, mid[:, 0] / A))
    sag = np.sum(kappa * np.linalg.norm(seg, axis=1) ** 3 / 12.0)
    assert 0.5 * ellipse.area(A, B) - polygon == pytest.approx(sag, rel=0.03)


def test_area_preserving_volumes_are_exact_to_fourth_order(built):
    row = report(built["quarter"])
    kappa_max = A / B**2
    leading = math.pi * H**2 / (6 * ellipse.area(A, B))  # O(h^2) deficit without the correction
    bound = (kappa_max * H) ** 2 * leading  # the correction leaves O(h^4)
    assert abs(row["volume_cord_rel_error"]) < bound
    assert abs(row["volume_pia_rel_error"]) < bound
    assert row["volume_cord_exact_mm3"] == pytest.approx(1e9 * math.pi * A * B * 0.5 * (0.5 * L), rel=1e-12)


def test_quarter_half_and_full_are_copies(built):
    q, h, f = built["quarter"], built["half"], built["full"]
    for part in ("cord", "pia"):
        vq, vh, vf = (hexgeom.volumes(m.nodes[m.hexes[m.elements_of(part)]]).sum() for m in (q, h, f))
        assert (len(h.elements_of(part)), len(f.elements_of(part))) == (2 * len(q.elements_of(part)),
                                                                         4 * len(q.elements_of(part)))
        assert vh == pytest.approx(2 * vq, rel=1e-12) and vf == pytest.approx(4 * vq, rel=1e-12)
    key = {tuple(p) for p in np.round(f.nodes * 1e9).astype(np.int64)}
    assert all(tuple(p) in key for p in np.round(q.nodes * 1e9).astype(np.int64))


# --- the paper's facts ----------------------------------------------------------------------------

def test_sections_reproduce_the_papers_pia_shares_and_element_counts():
    cases = yaml.safe_load((ROOT / "config/config.yaml").read_text())["meshes"]["cases"]
    impact = {k: v * 1e-3 for k, v in cases["impact"].items()}
    porcine = {k: v * 1e-3 for k, v in cases["indentation"].items()}

    def share(geom, t, length, h, symmetry):
        mesh = build(MeshSpec("paper", geom["semi_axis_x_mm"], geom["semi_axis_y_mm"], t, length, h, symmetry))
        vol = {p: hexgeom.volumes(mesh.nodes[mesh.hexes[mesh.elements_of(p)]]).sum() for p in mesh.part_names}
        return 100 * vol["pia"] / vol["cord"], mesh

    # Discussion: "the pia-arachnoid complex area was 7% in the indentation model and varied from
    # 4.54% (0.13 mm) to 9.53% (0.27 mm) for the impact model". Tolerance: half a unit of the last
    # stated digit (mesh volumes are exact to ~1e-4 relative, 1e-3 percentage points at most).
    s13, full = share(impact, 0.13e-3, 0.14, 0.8e-3, "full")
    s27, _ = share(impact, 0.27e-3, 0.01, 0.8e-3, "quarter")
    s_ind, _ = share(porcine, 0.13e-3, 0.025, 0.8e-3, "quarter")
    assert abs(s13 - 4.54) <= 0.005 and abs(s27 - 9.53) <= 0.005 and abs(s_ind - 7.0) <= 0.5
    # "37,100 and 9,100 fully integrated hexahedral elements ... average element size of 0.8 mm"
    # over 140 mm. A 4-fold symmetric O-grid has a multiple of 4 pia elements per section (ours 48,
    # the paper's count is 52 per 0.8 mm layer): 10% is one element per quadrant, plus rounding.
    assert len(full.elements_of("pia")) == pytest.approx(9100, rel=0.10)
    assert len(full.elements_of("cord")) == pytest.approx(37100, rel=0.10)


def test_plan_predicts_the_built_counts(built):
    div = plan(_spec("full"))
    mesh = built["full"]
    assert len(mesh.elements_of("cord")) == div.cord_per_section() * div.n_axial
    assert len(mesh.elements_of("pia")) == div.perimeter * div.n_axial


# --- spec, files, export --------------------------------------------------------------------------

def test_names_and_bad_input():
    spec = MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 0.14, 0.8e-3, "quarter")
    assert spec.name == "impact_h0.8_t0.13_quarter"
    assert MeshSpec("impact", 7e-3, 5e-3, 0.0, 0.14, 0.2e-3, "full").name == "impact_h0.2_t0_full"
    parsed = spec_from_config("impact", {"semi_axis_x_mm": 7, "semi_axis_y_mm": 5, "pia_thickness_mm": 0.13,
                                         "length_mm": 140, "element_size_mm": 0.8, "symmetry": "quarter"})
    assert parsed.name == spec.name
    assert [getattr(parsed, k) for k in ("semi_axis_x", "pia_thickness", "length")] == pytest.approx(
        [7e-3, 0.13e-3, 0.14], rel=1e-15)
    for bad, key in [({"pia_thickness": -1e-4}, "pia_thickness"), ({"symmetry": "third"}, "symmetry"),
                     ({"element_size": 5e-3}, "element_size"), ({"core_fraction": 0.95}, "core_fraction")]:
        with pytest.raises(ValueError, match=key):
            _spec(**bad)
    with pytest.raises(ValueError, match="lenght_mm"):
        spec_from_config("x", {"length_m": 1, "lenght_mm": 2})


def test_npz_round_trip(built, tmp_path):
    mesh = built["quarter"]
    save(mesh, tmp_path / "m.npz")
    back = load(tmp_path / "m.npz")
    for name in ("nodes", "hexes", "part"):
        assert np.array_equal(getattr(back, name), getattr(mesh, name))
        assert getattr(back, name).dtype == getattr(mesh, name).dtype
    assert back.part_names == mesh.part_names and back.meta == mesh.meta
    assert MeshSpec.from_meta(back.meta) == _spec()
    for kind in ("node_sets", "face_sets"):
        a, b = getattr(mesh, kind), getattr(back, kind)
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def _parse_deck(path):
    """Keyword -> list of data cards (comment lines dropped)."""
    blocks: list[tuple[str, list[str]]] = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("*"):
            blocks.append((line.strip(), []))
        elif not line.startswith("$"):
            blocks[-1][1].append(line)
    return blocks


def _cards(lines):
    return [line.split(",") for line in lines]


@pytest.mark.parametrize("reading", ["overstress", "normalized"])
def test_keyword_deck_round_trip(built, tmp_path, reading):
    materials = yaml.safe_load((ROOT / "config/config.yaml").read_text())["materials"]
    cord = {**materials["cord"], "viscoelastic": {**materials["cord"]["viscoelastic"], "reading": reading}}
    mesh = built["quarter"]
    write_keyword(mesh, {"cord": cord, "pia": materials["pia_linear"]}, tmp_path / "m.k")
    blocks = _parse_deck(tmp_path / "m.k")
    get = {k: v for k, v in blocks}
    assert blocks[0][0] == "*KEYWORD" and blocks[-1][0] == "*END"
    nodes = np.array([[float(line[8 + 16 * i:24 + 16 * i]) for i in range(3)] for line in get["*NODE"]])
    assert nodes.shape == mesh.nodes.shape
    assert np.allclose(nodes * 1e-3, mesh.nodes, rtol=0, atol=1e-12)  # mm with 10 significant digits
    elems = np.array([[int(line[i:i + 8]) for i in range(0, 80, 8)] for line in get["*ELEMENT_SOLID"]])
    assert np.array_equal(elems[:, 1], mesh.part + 1) and np.array_equal(elems[:, 2:], mesh.hexes + 1)
    assert [k for k, _ in blocks].count("*PART") == 2
    assert all(int(_cards(v)[0][1]) == 2 for k, v in blocks if k == "*SECTION_SOLID")  # ELFORM 2

    ogden = _cards(get["*MAT_OGDEN_RUBBER"])
    mid, ro, pr = int(ogden[0][0]), float(ogden[0][1]), float(ogden[0][2])
    mu1, alpha1 = float(ogden[1][0]), float(ogden[2][0])
    prony = [(float(g), float(beta)) for g, beta in ogden[3:]]
    mu, alpha, nu = 209.0, 7.52, 0.499  # Table 1, in Pa
    mu0 = mu * alpha / 2
    g = [0.033, 0.296, 0.406]
    assert mid == 1 and ro == pytest.approx(1040e-9, rel=1e-9) and alpha1 == pytest.approx(alpha)
    assert [b for _, b in prony] == pytest.approx([2e-3, 13e-3, 406e-3], rel=1e-9)  # 1/ms
    assert [gi for gi, _ in prony] == pytest.approx([gi * mu0 * 1e-9 for gi in g], rel=1e-6)  # GPa
    k_paper = 2 * mu0 * (1 + nu) / (3 * (1 - 2 * nu))
    mu_deck = mu1 * 1e9
    k_deck = 2 * (mu_deck * alpha / 2) * (1 + pr) / (3 * (1 - 2 * pr))
    # 10 significant digits: 1 - 2 PR ~ 5e-4 keeps K to ~1e-6 relative
    assert k_deck == pytest.approx(k_paper, rel=1e-5)
    expected_mu = mu if reading == "overstress" else (1 - sum(g)) * mu
    assert mu_deck == pytest.approx(expected_mu, rel=1e-6)

    elastic = _cards(get["*MAT_ELASTIC"])[0]
    assert (int(elastic[0]), float(elastic[2]), float(elastic[3])) == (2, pytest.approx(0.0393), 0.3)
    n_node_sets = [k for k, _ in blocks].count("*SET_NODE_LIST_TITLE")
    n_segment_sets = [k for k, _ in blocks].count("*SET_SEGMENT_TITLE")
    assert n_node_sets == len(mesh.node_sets) and n_segment_sets == len(mesh.face_sets)
    seg_lines = sum(len(v) - 2 for k, v in blocks if k == "*SET_SEGMENT_TITLE")
    assert seg_lines == sum(len(q) for q in mesh.face_sets.values())


def test_keyword_rejects_missing_or_unknown_materials(built, tmp_path):
    with pytest.raises(ValueError, match="pia"):
        write_keyword(built["quarter"], {"cord": {"E_Pa": 1.0, "nu": 0.3, "density_kg_m3": 1.0}}, tmp_path / "x.k")
    with pytest.raises(ValueError, match="mu_kPa"):
        write_keyword(built["no_pia"], {"cord": {"mu_kPa": 1.0}}, tmp_path / "x.k")


def test_keyword_takes_an_ogden_material_as_the_law_validates_it(built, tmp_path):
    """The deck's K and mu0 are the Ogden record's, of the validated material: a value the
    solver would refuse is refused here, with the validation's message."""
    cord = yaml.safe_load((ROOT / "config/config.yaml").read_text())["materials"]["cord"]
    with pytest.raises(ValueError, match=r"^write_keyword: material cord.nu = 0.5: must be in "
                                         r"\[0, 0.5\)$"):
        write_keyword(built["no_pia"], {"cord": {**cord, "nu": 0.5}}, tmp_path / "x.k")


def test_catalogue_names_every_study_mesh_once():
    section = yaml.safe_load((ROOT / "config/config.yaml").read_text())["meshes"]
    table = catalogue(section)
    assert len(table) == len(section["builds"]) == 14
    assert {"impact_h0.2_t0.13_quarter", "impact_h0.8_t0_quarter", "impact_h0.8_t0.13_full",
            "impact_h1.2_t0.13_quarter", "impact_h1_t0.13_quarter",
            "indentation_h0.45_t0.13_quarter", "indentation_h0.7_t0.13_quarter",
            "indentation_h0.8_t0.13_full"} <= set(table)
    entry = table["impact_h0.8_t0.27_quarter"]
    assert spec_from_config(entry.pop("case"), entry).pia_thickness == pytest.approx(0.27e-3)
    with pytest.raises(ValueError, match="each mesh once"):
        catalogue({**section, "builds": section["builds"][:1] * 2})


def test_quality_bar_names_the_violation(built):
    row = report(built["quarter"])
    check(row, min_scaled_jacobian=0.5, max_volume_rel_error=0.005)  # the study's bar passes
    for change, key in [({"n_inverted": 1}, "n_inverted"), ({"min_scaled_jacobian": 0.4}, "min_scaled_jacobian"),
                        ({"volume_pia_rel_error": -0.01}, "volume_pia_rel_error")]:
        with pytest.raises(ValueError, match=key):
            check({**row, **change}, min_scaled_jacobian=0.5, max_volume_rel_error=0.005)
