"""The paper's impact studies: mesh convergence (Richardson / GCI), pellet velocity and pia.

* :func:`plan`: the runs each study needs, as variants of the validation runs (same spec shape
  as :func:`cordsim.plan.impact.plan`, plus the mesh). A variant identical to a validation
  run (the 0.13 mm Ogden pia; the 0.8 mm mesh of the convergence triplet unless the study's
  ``impact:`` overrides -- an earlier end, subcycling -- set it apart) *is* that run: it is
  named, never run twice. Study runs are ``<pellet>_<study>_<variant>`` (``I_mesh_h0.4``,
  ``I_velocity_min``, ``I_pia_t0.27``, ``I_pia_linear``).
* :func:`richardson_rows`, :func:`velocity_rows`, :func:`pia_rows`: the study tables from the
  finished runs' attributes (each run's cost included);
* :func:`reproduction_rows`: the rows of ``results/tables/reproduction.csv`` these studies fill
  (:func:`pia_area_rows`: the pia's share of the section of the pia study's meshes);
* :func:`run_trial`: a run's pellet trajectory as a (t, d) trial for the paper's phase split and
  trial average (Fig. 3; the digitised trials:
  :func:`cordsim.data.experimental.experimental_trials`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.analysis import gci, grid_size
from cordsim.data.experimental import NEEDS_IMPACT_TRIALS, experimental_max_deformation
from cordsim.data.paper import reported_as_printed as printed
from cordsim.validation.reproduction import row
from cordsim.scenarios.common import sorted_keys
from cordsim.scenarios.impact_metrics import sampled_contact_end

#: the studies of the ``studies:`` config section
STUDY_NAMES = ("mesh_convergence", "velocity", "pia")
#: the paper's velocity table columns (data/paper/velocities.csv), by level
VELOCITY_LEVELS = {"min": "min_m_s", "average": "average_m_s", "max": "max_m_s"}
#: run attributes the convergence study extrapolates (the paper: maximum deformation)
GCI_QUANTITIES = ("max_deformation_m", "max_transverse_compression")
#: run attributes every study table carries (results, then cost)
RESULT_ATTRS = ("max_deformation_m", "max_transverse_compression", "max_area_reduction_cord",
                "peak_contact_force_N", "pia_fraction_strain_ge_0.20",
                "pia_fraction_strain_ge_0.28", "pia_fraction_strain_ge_0.48")
COST_ATTRS = ("n_elements", "relax_cycles", "relax_wall_time_s", "dynamic_cycles",
              "wall_time_s", "total_wall_time_s", "ns_per_element_cycle", "threads")


def _check(key: str, value: Any, ok: bool, allowed: str) -> None:
    if not ok:
        raise ValueError(f"studies: {key} = {value!r} is invalid; allowed: {allowed}")


@dataclass(frozen=True)
class StudyPlan:
    """``runs``: new run name -> spec (pellet, reading, section, materials, mesh);
    ``members``: study -> pellet -> [(variant, run name)] in the study's order (names may be
    validation runs); ``pia``: every member run -> its pia, ``{"model": name or "none",
    "thickness_mm": t}``."""

    runs: dict[str, dict[str, Any]]
    members: dict[str, dict[str, list[tuple[str, str]]]]
    pia: dict[str, dict[str, Any]]

    def run_names(self, study: str) -> list[str]:
        """Every run of ``study``, pellet by pellet, in order."""
        return [run for pairs in self.members[study].values() for _, run in pairs]


def plan(studies: Mapping[str, Any], validation: Mapping[str, Mapping[str, Any]],
         reading: str, materials: Mapping[str, Mapping[str, Any]],
         meshes: Mapping[str, Mapping[str, Any]], velocities: pd.DataFrame) -> StudyPlan:
    """The runs of the ``studies:`` config section for each pellet of the validation runs in QLV
    ``reading`` (``validation``: run name -> spec with its ``mesh``), the mesh convergence for
    the pellets of its ``pellets`` only. ``meshes``: the mesh catalogue (name -> parameters,
    ``pia_thickness_mm`` among them); ``velocities``: the paper's table
    (``cordsim.data.paper.load_table("velocities")``)."""
    base = {spec["pellet"]: (name, spec) for name, spec in validation.items()
            if spec["reading"] == reading}
    _check("reading", reading, bool(base), f"a reading of the validation runs "
           f"{sorted({s['reading'] for s in validation.values()})}")
    conv = studies["mesh_convergence"]["meshes"]
    conv_pellets = studies["mesh_convergence"]["pellets"]
    for pellet in conv_pellets:
        _check("mesh_convergence.pellets", pellet, pellet in base,
               f"pellets of impact.pellets: {sorted(base)}")
    # each study's ``impact:`` overrides (an earlier end, subcycling), on all its runs alike
    section = {study: dict(studies[study].get("impact", {})) for study in STUDY_NAMES}
    pia_meshes = studies["pia"]["meshes"]
    for key, names in (("mesh_convergence.meshes", conv), ("pia.meshes", pia_meshes)):
        for name in names:
            _check(key, name, name in meshes, f"meshes built in meshes.builds: {sorted(meshes)}")
    sizes = [meshes[m]["element_size_mm"] for m in conv]
    _check("mesh_convergence.meshes", conv, len(conv) == 3 and sizes[0] < sizes[1] < sizes[2],
           "three meshes, fine to coarse (element_size_mm strictly increasing)")
    levels = studies["velocity"]["levels"]
    for level in levels:
        _check("velocity.levels", level, level in VELOCITY_LEVELS, f"{list(VELOCITY_LEVELS)}")
    linear = studies["pia"]["linear_material"]
    _check("pia.linear_material", linear, linear in materials and linear not in ("cord", "pia"),
           f"a materials entry other than cord and pia: {sorted(set(materials) - {'cord', 'pia'})}")
    by_pellet = velocities.set_index("pellet")
    missing = sorted(set(base) - set(by_pellet.index))
    _check("velocities.csv pellets", sorted(by_pellet.index), not missing,
           f"a row for every impact pellet (missing {missing})")

    known = {_key(spec): name for name, spec in validation.items()}
    runs: dict[str, dict[str, Any]] = {}
    pia: dict[str, dict[str, Any]] = {}
    members: dict[str, dict[str, list[tuple[str, str]]]] = {study: {} for study in STUDY_NAMES}

    def add(study: str, pellet: str, variant: str, spec: dict[str, Any]) -> None:
        name = known.setdefault(_key(spec), f"{pellet}_{study.split('_')[0]}_{variant}")
        if name not in validation:
            runs[name] = spec
        members[study].setdefault(pellet, []).append((variant, name))
        pia[name] = {"model": spec["materials"].get("pia", {}).get("model", "none"),
                     "thickness_mm": meshes[spec["mesh"]]["pia_thickness_mm"]}

    for pellet, (_, spec) in sorted(base.items()):
        for mesh in (conv if pellet in conv_pellets else ()):
            add("mesh_convergence", pellet, f"h{meshes[mesh]['element_size_mm']:g}",
                _variant(spec, mesh=mesh, meshes=meshes, section=section["mesh_convergence"]))
        for level in levels:
            add("velocity", pellet, level, _variant(
                spec, velocity=float(by_pellet.loc[pellet, VELOCITY_LEVELS[level]]), meshes=meshes,
                section=section["velocity"]))
        for mesh in pia_meshes:
            add("pia", pellet, f"t{meshes[mesh]['pia_thickness_mm']:g}",
                _variant(spec, mesh=mesh, meshes=meshes, section=section["pia"]))
        add("pia", pellet, "linear", _variant(spec, pia=dict(materials[linear]), meshes=meshes,
                                              section=section["pia"]))
    return StudyPlan(runs, members, pia)


def _variant(spec: Mapping[str, Any], meshes: Mapping[str, Mapping[str, Any]],
             mesh: str | None = None, velocity: float | None = None,
             pia: Mapping[str, Any] | None = None,
             section: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """``spec`` with another mesh, pellet velocity, pia material or ``impact:`` section values
    (``section``); a mesh without pia gets no pia material (so a pia value change cannot rerun
    it); no field frames (``field_output_interval_us`` 0: the studies' outputs are tables and
    figures, the validation runs' frames are the ones viewed). Mappings come back with sorted
    keys (:func:`~cordsim.scenarios.common.sorted_keys`)."""
    section = {**spec["section"], **(section or {}),
               **({} if velocity is None else {"velocity_m_s": velocity}),
               "field_output_interval_us": 0.0}
    materials = {**spec["materials"], **({} if pia is None else {"pia": dict(pia)})}
    if meshes[mesh or spec["mesh"]]["pia_thickness_mm"] == 0:
        materials = {k: v for k, v in materials.items() if k != "pia"}
    return {**spec, "mesh": mesh or spec["mesh"], "section": sorted_keys(section),
            "materials": sorted_keys(materials)}


def _key(spec: Mapping[str, Any]) -> str:
    """A spec's identity: what the run computes (its mesh, pellet section and materials; not
    whether it writes field frames, which change none of its results)."""
    section = {k: v for k, v in spec["section"].items() if k != "field_output_interval_us"}
    return repr(sorted_keys({**{k: spec[k] for k in ("mesh", "pellet", "reading", "materials")},
                             "section": section}))


#: cost model of one impact run (cluster resources): the 0.8 mm quarter model has ~12,000
#: elements (the paper's 46,200 for the whole specimen / 4; the 1.5 mm smoke mesh of a 20 mm
#: specimen has 280, x (1.5 / 0.8)^3 x 7 = 12,900) and runs in ~30 min on 2 threads (README);
#: memory ~5 kB per element (README benchmark: 380 MB peak for 48,668 elements, ~150 MB of it
#: the interpreter), taken as 10 kB for the run's histories and output; elements scale as h^-3
#: and cycles (stable step ~ h) as h^-1
REFERENCE_RUN = {"element_size_mm": 0.8, "n_elements": 12_000, "minutes": 30.0}


#: elements from which an impact job is long (the 0.2 mm quarter model, ~0.7 M elements, about
#: an hour of CPU): such a job goes first (``priority`` 1, the others 0), so that the long jobs
#: start early and the short ones fill the cores at the end; its relaxation takes two threads
#: (the mesh's runs all wait for it), each run one, so two runs go side by side and neither core
#: idles (docs/performance.md, "How it scales")
LONG_FROM = 300_000


def impact_run_resources(mesh: Mapping[str, Any], relaxation: bool = False) -> dict[str, int]:
    """``threads``, ``priority``, ``mem_mb`` and ``runtime`` (minutes, a 2x margin) for an impact
    run on ``mesh`` (its catalogue entry, ``element_size_mm`` among its keys; :data:`REFERENCE_RUN`
    scaled by h^-3 and h^-4); with ``relaxation``, for the relaxed state its runs share, which
    takes two threads on a long mesh (:data:`LONG_FROM`)."""
    element_size_mm = mesh["element_size_mm"]
    _check("element_size_mm", element_size_mm, element_size_mm > 0, "> 0")
    scale = REFERENCE_RUN["element_size_mm"] / element_size_mm
    n = REFERENCE_RUN["n_elements"] * scale**3
    long = n >= LONG_FROM
    return {"threads": 2 if long and relaxation else 1, "priority": int(long),
            "mem_mb": int(math.ceil(1000 + 0.01 * n)),
            "runtime": int(math.ceil(max(10.0, 2 * REFERENCE_RUN["minutes"] * scale**4)))}


# --- tables from finished runs ---------------------------------------------------------------

def _results(ds: xr.Dataset) -> dict[str, Any]:
    return {k: ds.attrs.get(k, np.nan) for k in RESULT_ATTRS + COST_ATTRS}


def study_table(runs: Mapping[str, xr.Dataset], members: Mapping[str, Sequence[Sequence[str]]],
                pia: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """One row per (pellet, variant) of a study (``members``: pellet -> [(variant, run)]): run,
    mesh, velocity, pia model and thickness (``pia``: :attr:`StudyPlan.pia`), results, cost."""
    rows = []
    for pellet, pairs in members.items():
        for variant, run in pairs:
            ds = runs[run]
            rows.append({"pellet": pellet, "variant": variant, "run": run,
                         "mesh": ds.attrs["mesh_name"],
                         "velocity_m_s": ds.attrs["pellet_velocity"],
                         "pia": pia[run]["model"], "pia_thickness_mm": pia[run]["thickness_mm"],
                         **_results(ds)})
    return pd.DataFrame(rows)


def representative_size(ds: xr.Dataset) -> float:
    """Celik's representative grid size h = (V / N)^(1/3) of a run's mesh, m."""
    return grid_size(int(ds.attrs["n_elements"]), float(ds.element_volume.sum()))


def richardson_rows(runs: Mapping[str, xr.Dataset],
                    members: Mapping[str, Sequence[Sequence[str]]], safety_factor: float,
                    asymptotic_tolerance: float, paper_difference: float) -> pd.DataFrame:
    """Celik et al. (2008) over each pellet's three meshes (fine to coarse) for every quantity of
    :data:`GCI_QUANTITIES`: sizes, values, observed order, extrapolated value, GCI (fine and
    coarse pair), asymptotic ratio and verdict (|ratio - 1| <= ``asymptotic_tolerance``), the
    largest difference between meshes (the paper's "< 1.5%" is ``paper_difference``) and the
    cost of each run. A triplet the procedure cannot treat (equal values, no power law) gives
    NaN with the reason in ``note``."""
    _check("mesh_convergence.safety_factor", safety_factor, safety_factor >= 1.0, ">= 1")
    _check("mesh_convergence.asymptotic_tolerance", asymptotic_tolerance,
           0 < asymptotic_tolerance < 1, "(0, 1)")
    rows = []
    for pellet, pairs in members.items():
        dss = [runs[run] for _, run in pairs]
        h = tuple(representative_size(ds) for ds in dss)
        cost = {}
        for k, ds in enumerate(dss, start=1):
            cost.update({f"mesh{k}": ds.attrs["mesh_name"],
                         f"n_elements{k}": ds.attrs["n_elements"],
                         f"wall_time_s{k}": ds.attrs["total_wall_time_s"],
                         f"cycles{k}": ds.attrs["dynamic_cycles"]})
        for quantity in GCI_QUANTITIES:
            phi = tuple(float(ds.attrs[quantity]) for ds in dss)
            out = {"pellet": pellet, "quantity": quantity,
                   **{f"h{k}_mm": 1e3 * x for k, x in enumerate(h, start=1)},
                   **{f"phi{k}": x for k, x in enumerate(phi, start=1)},
                   "max_mesh_difference": (max(phi) - min(phi)) / abs(phi[0]),
                   "paper_max_mesh_difference": paper_difference}
            try:
                # an oscillatory triplet can drive Celik's fixed point to p = inf: observed_order
                # raises then, and the row says why
                g = gci(h, phi, safety_factor)
            except ValueError as err:
                out.update({k: np.nan for k in ("r21", "r32", "p", "phi_ext", "e_a21", "e_a32",
                                                "e_ext21", "gci_fine21", "gci_32",
                                                "asymptotic_ratio")})
                out.update(oscillatory=False, asymptotic=False, note=f"no GCI: {err}")
            else:
                ratio_ok = min(g.r21, g.r32) >= 1.3
                out.update(r21=g.r21, r32=g.r32, p=g.p, phi_ext=g.phi_ext21, e_a21=g.e_a21,
                           e_a32=g.e_a32, e_ext21=g.e_ext21, gci_fine21=g.gci_fine21,
                           gci_32=g.gci_32, asymptotic_ratio=g.asymptotic_ratio,
                           oscillatory=g.oscillatory,
                           asymptotic=bool(abs(g.asymptotic_ratio - 1) <= asymptotic_tolerance),
                           note="; ".join(filter(None, (
                               "oscillatory convergence (Celik: p less reliable)"
                               if g.oscillatory else "",
                               "" if ratio_ok else "refinement ratio < 1.3 (Celik's minimum)"))))
            out["safety_factor"] = safety_factor
            rows.append({**out, **cost})
    return pd.DataFrame(rows)


def _spread(values: Sequence[float]) -> float:
    """(max - min) / mean."""
    v = np.asarray(values, dtype=float)
    return float((v.max() - v.min()) / v.mean())


def pia_summary(table: pd.DataFrame) -> dict[str, float]:
    """Study-wide numbers of the pia table (:func:`study_table` of the pia members), c being the
    maximum transverse compression: the largest over pellets of the spread (max - min) / mean of
    c over every thickness (``spread_max``) and over the non-zero ones
    (``spread_nonzero_max``); the mean over pellets and non-zero thicknesses of the reduction
    (c_0 - c_t) / c_0 by the Ogden pia (``reduction_mean``); the mean over pellets of the
    linear pia's maximum deformation relative to the Ogden pia on the same mesh, (d_lin - d) / d
    (``linear_vs_ogden_deformation_mean``)."""
    spreads, spreads_nonzero, reductions, linear = [], [], [], []
    for _, df in table.groupby("pellet", sort=True):
        ogden = df[df["variant"] != "linear"]
        comp = ogden["max_transverse_compression"].to_numpy(dtype=float)
        with_pia = ogden[ogden["pia"] != "none"]
        spreads.append(_spread(comp))
        spreads_nonzero.append(_spread(with_pia["max_transverse_compression"]))
        bare = ogden[ogden["pia"] == "none"]["max_transverse_compression"]
        if len(bare) == 1:
            c0 = float(bare.iloc[0])
            reductions += [(c0 - c) / c0 for c in with_pia["max_transverse_compression"]]
        lin = df[df["variant"] == "linear"]
        ref = ogden[ogden["mesh"] == lin["mesh"].iloc[0]] if len(lin) == 1 else ogden.iloc[0:0]
        if len(ref) == 1:
            d_ref = float(ref["max_deformation_m"].iloc[0])
            linear.append((float(lin["max_deformation_m"].iloc[0]) - d_ref) / d_ref)
    return {"spread_max": max(spreads), "spread_nonzero_max": max(spreads_nonzero),
            "reduction_mean": float(np.mean(reductions)) if reductions else math.nan,
            "linear_vs_ogden_deformation_mean": float(np.mean(linear)) if linear else math.nan}


#: the pia thicknesses (mm) whose share of the impact cross-section the paper reports
PIA_AREA_CASES = {0.13: "impact_0.13_mm", 0.27: "impact_0.27_mm"}


def pia_area_rows(pia: pd.DataFrame, quality: pd.DataFrame) -> list[dict[str, Any]]:
    """The pia's share of the impact cross-section at 0.13 and 0.27 mm (%), from the mesh
    quality rows (``quality``, one per mesh) of the pia study's meshes: the pia volume over the
    specimen volume (the meshes are prismatic: volume shares are section shares)."""
    rows = []
    for thickness, case in PIA_AREA_CASES.items():
        paper = printed("pia_area_fraction", case)
        meshes = pia.loc[np.isclose(pia["pia_thickness_mm"], thickness), "mesh"]
        q = quality[quality["mesh"].isin(set(meshes))]
        if q.empty:
            rows.append(row("pia_area_fraction", case, paper, math.nan, "%",
                            f"no {thickness:g} mm pia mesh in studies.pia.meshes"))
            continue
        q = q.iloc[0]
        share = q["volume_pia_mm3"] / (q["volume_pia_mm3"] + q["volume_cord_mm3"])
        exact = q["volume_pia_exact_mm3"] / (q["volume_pia_exact_mm3"]
                                             + q["volume_cord_exact_mm3"])
        rows.append(row("pia_area_fraction", case, paper, 100.0 * share, "%",
                        f"{q['mesh']}: pia volume / specimen volume (exact section: "
                        f"{100 * exact:.3g}%)"))
    return rows


def reproduction_rows(richardson: pd.DataFrame, pia: pd.DataFrame,
                      curves: Sequence[pd.DataFrame], quality: pd.DataFrame
                      ) -> list[dict[str, Any]]:
    """The studies' rows of the reproduction table (paper values from data/paper/reported.csv,
    in %): mesh difference, pia thickness spread, pia reduction, the pia's share of the section
    (``quality``: the mesh quality rows of the pia study's meshes), linear pia vs experiment,
    and the Jannesar-parameter run the study does not include."""
    rows = pia_area_rows(pia, quality)
    rd = richardson[richardson["quantity"] == "max_deformation_m"]
    meshes = ", ".join(sorted({str(m) for k in (1, 2, 3) for m in rd[f"mesh{k}"]}))
    verdict = ", ".join(f"pellet {r.pellet}: p = {r.p:.3g}, GCI {100 * r.gci_fine21:.3g}%, "
                        f"{'asymptotic' if r.asymptotic else 'NOT asymptotic'}"
                        for r in rd.itertuples())
    rows.append(row("impact_mesh_difference_max", "0.8_0.4_0.2_mm",
                    printed("impact_mesh_difference_max", "0.8_0.4_0.2_mm"),
                    100 * float(rd["max_mesh_difference"].max()), "%",
                    f"max deformation, largest (max - min) / fine over pellets; {meshes}; "
                    f"{verdict}"))
    s = pia_summary(pia)
    bare = bool((pia["pia"] == "none").any())
    rows.append(row("max_compression_spread_pia_thickness", "thickness_0_to_0.27_mm",
                    printed("max_compression_spread_pia_thickness", "thickness_0_to_0.27_mm"),
                    100 * s["spread_max"], "%",
                    "largest over pellets of (max - min) / mean of the max compression over the "
                    + (f"thicknesses {sorted(set(pia['pia_thickness_mm']))} mm; over those > 0 "
                       f"only: {100 * s['spread_nonzero_max']:.3g}% (the paper's 1% over four "
                       "thicknesses and its 9% reduction by the pia cannot both hold if 0 mm is "
                       "one of the four)" if bare else
                       f"thicknesses {sorted(set(pia['pia_thickness_mm']))} mm (no 0 mm model in "
                       "studies.pia.meshes)")))
    rows.append(row("max_compression_reduction_by_pia", "mean",
                    printed("max_compression_reduction_by_pia", "mean"), 100 * s["reduction_mean"],
                    "%", "mean over pellets and pia thicknesses > 0 of (c_0 - c_t) / c_0, "
                    "c: max mid-span transverse compression" if math.isfinite(s["reduction_mean"])
                    else "no pia-free (0 mm) model in studies.pia.meshes"))
    exp = experimental_max_deformation(curves)
    lin = pia[pia["variant"] == "linear"]
    below = [(exp[p] - d) / exp[p] for p, d in zip(lin["pellet"], lin["max_deformation_m"])
             if p in exp]
    model_note = (f"model only: linear pia max deformation "
                  f"{-100 * s['linear_vs_ogden_deformation_mean']:.3g}% below the Ogden pia")
    rows.append(row("max_deformation_elastic_pia_below_experiment", "mean",
                    printed("max_deformation_elastic_pia_below_experiment", "mean"),
                    100 * float(np.mean(below)) if below else math.nan, "%",
                    f"mean over pellets with trials; {model_note}" if below
                    else f"{NEEDS_IMPACT_TRIALS}; {model_note}"))
    rows.append(row("max_deformation_jannesar_params_below_experiment", "mean",
                    printed("max_deformation_jannesar_params_below_experiment", "mean"), math.nan,
                    "%", "not run: the Jannesar et al. (2018) first-order Ogden QLV parameter "
                    f"set is not part of the study; also {NEEDS_IMPACT_TRIALS}"))
    return rows


# --- trajectories as trials (Fig. 3) ---------------------------------------------------------

def run_trial(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """A run's pellet trajectory at the experiment's sampling rate, from first contact to the
    pellet leaving the cord (the part the paper's phase split is defined on)."""
    k = sampled_contact_end(ds) + 1
    return ds.time_sampled.values[:k], ds.pellet_displacement_sampled.values[:k]
