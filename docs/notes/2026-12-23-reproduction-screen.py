"""Lab record (2026-12-23): the screening runs behind docs/reproduction.md.

One impact run of config/config.yaml's materials and impact section with a few values changed,
ended at separation and subcycled (subcycle 3), every field frame kept, and the Fig. 12 fraction
by several candidate rate measures; the summary goes to results/screen/NAME.json (the rows of
2026-12-23-reproduction-screen.csv). Run from the repository root, with the mesh built first
(e.g. `snakemake -j1 -- results/meshes/impact_h1.2_t0.13_quarter.npz`):

    python docs/notes/2026-12-23-reproduction-screen.py NAME MESH PELLET [key=value ...]

keys: velocity, subcycle, end_at, pia_mu_scale, cord_mu_scale, pia_alpha, pia_linear, reading,
support_friction, friction, penalty_scale, prestretch, fillet, bulk_form, formulation. The runs of the CSV
ran at the commits of that day; those started after the compression_reference change report
`compression` over the nominal depth, the others over the relaxed one (the CSV's
deformation_over_relaxed_depth_pct is the same for all).
"""
import copy
import json
import math
import sys
import time
from pathlib import Path

import numba
import numpy as np
import yaml

import cordsim.scenarios.impact as imp
from cordsim.mesh import load
from cordsim.scenarios import impact_metrics, impact_settings, metrics
from cordsim.solver.strain_rate import hencky_strain, mean_deformation_gradient

name, mesh_name, pellet_name, *kv = sys.argv[1:]
opts = dict(a.split("=", 1) for a in kv)
numba.set_num_threads(1)
cfg = yaml.safe_load(open("config/config.yaml"))
sec = copy.deepcopy(cfg["impact"])
sec["end_at"] = opts.get("end_at", "separation")
sec["subcycle"] = int(opts.get("subcycle", 3))
sec["velocity_m_s"] = float(opts.get("velocity", 4.5))
for k in ("support_friction", "friction", "penalty_scale", "prestretch"):
    if k in opts:
        sec[k] = float(opts[k])
if "formulation" in opts:
    sec["formulation"] = opts["formulation"]
if "fillet" in opts:
    sec["fillet_mm"] = float(opts["fillet"])
mats = {"cord": copy.deepcopy(cfg["materials"]["cord"]), "pia": copy.deepcopy(cfg["materials"]["pia"])}
mats["cord"]["viscoelastic"]["reading"] = opts.get("reading", "overstress")
mats["pia"]["mu_Pa"] *= float(opts.get("pia_mu_scale", 1.0))
mats["cord"]["mu_Pa"] *= float(opts.get("cord_mu_scale", 1.0))
if "pia_alpha" in opts:
    mats["pia"]["alpha"] = float(opts["pia_alpha"])
if opts.get("pia_linear"):
    mats["pia"] = copy.deepcopy(cfg["materials"]["pia_linear"])
for k in ("bulk_form",):
    if k in opts:
        mats["cord"][k] = opts[k]
        mats["pia"][k] = opts[k]
settings = impact_settings.settings_from_config(sec)
pellet = impact_settings.pellet_from_config(sec, pellet_name)
mesh = load(f"results/meshes/{mesh_name}.npz")
if "pia" not in mesh.part_names:
    del mats["pia"]

captured = {}
orig = impact_metrics.contact_strain_rate


def capture(eng, ds, s):
    captured["eng"], captured["ds"] = eng, ds
    return orig(eng, ds, s)


imp.contact_strain_rate = capture  # where run_impact looks it up
t0 = time.time()
ds = imp.run_impact(mesh, mats, pellet, settings)
wall = time.time() - t0
eng, full = captured["eng"], captured["ds"]

# --- alternative Fig. 12 measures from the field frames --------------------------------------
times = full.field_time.values
u = full.displacement.values
tc = float(full.time.values[impact_metrics._first_contact(full)])  # first row with contact force
sep = impact_metrics.separation_index(full.pellet_displacement.values, full.pellet_force.values)
t_sep = full.time.values[sep] if sep is not None else times[-1]
i_peak = int(np.argmax(full.pellet_displacement.values))
t_peak = float(full.time.values[i_peak])
k_sep = min(int(np.searchsorted(times, t_sep - 1e-12)), len(times) - 1)


def strain(k):
    return hencky_strain(mean_deformation_gradient(eng.X + u[k], eng.hexes, eng.B))


def eff(E):
    dev = E - (np.trace(E, axis1=1, axis2=2) / 3.0)[:, None, None] * np.eye(3)
    return np.sqrt(2.0 / 3.0 * np.einsum("eij,eij->e", dev, dev))


E0 = strain(0)
effs = np.array([eff(strain(k) - E0) for k in range(k_sep + 1)])  # strain from the relaxed state
vol = full.element_volume.values
cord = mesh.part == mesh.part_names.index("cord")
cz = metrics.element_centroids(mesh.nodes, mesh.hexes)[:, 2]


def frac(rate, mask=cord):
    return float(vol[mask & (rate >= 77.22)].sum() / vol[mask].sum())


res = {}
rate_sampled = ds.max_contact_strain_rate.values
res["M0_sampled_0.1ms"] = frac(rate_sampled)
# coarser sampling intervals
for step_ms in (0.2, 0.5, 1.0):
    stride = int(round(step_ms / 0.1))
    ks = list(range(0, k_sep + 1, stride))
    r = np.zeros(len(vol))
    prev = strain(0)
    for i, j in zip(ks[:-1], ks[1:]):
        cur = strain(j)
        dev = (cur - prev)
        r = np.maximum(r, eff(dev) / (times[j] - times[i]))
        prev = cur
    res[f"M0_sampled_{step_ms}ms"] = frac(r)
# mean rate to the element's own peak effective strain (from contact)
kmax = np.argmax(effs, axis=0)
tpk = times[kmax] - tc
emax = effs.max(axis=0)
mean_to_peak = np.where(tpk > 0, emax / np.maximum(tpk, 1e-12), 0.0)
res["M1_peakstrain_over_time_to_peak"] = frac(mean_to_peak)
# strain at the pellet's max deformation over the loading time
k_pk = min(int(np.searchsorted(times, t_peak)), len(times) - 1)
res["M2_strain_at_maxdef_over_loading"] = frac(effs[k_pk] / (t_peak - tc))
# mean of the rate magnitude over the whole contact (total effective strain path / contact time)
path = np.zeros(len(vol))
prev = strain(0)
for k in range(1, k_sep + 1):
    cur = strain(k)
    path += eff(cur - prev)
    prev = cur
res["M3_path_over_contact"] = frac(path / (t_sep - tc))
k_load = list(range(0, k_pk + 1))
path_l = np.zeros(len(vol))
prev = strain(0)
for k in k_load[1:]:
    cur = strain(k)
    path_l += eff(cur - prev)
    prev = cur
res["M4_path_over_loading"] = frac(path_l / (t_peak - tc))
# directional measures: Hencky E_yy (impact direction) and the most compressive principal strain
Ek = [strain(k) - E0 for k in range(k_sep + 1)]
eyy = np.array([-E[:, 1, 1] for E in Ek])          # compressive positive
emin = np.array([-np.linalg.eigvalsh(E)[:, 0] for E in Ek])
res["M5_Eyy_at_maxdef_over_loading"] = frac(eyy[k_pk] / (t_peak - tc))
kk = np.argmax(eyy, axis=0)
res["M6_Eyy_peak_over_time_to_peak"] = frac(np.where(times[kk] - tc > 0, eyy.max(0) / np.maximum(times[kk] - tc, 1e-12), 0))
kk = np.argmax(emin, axis=0)
res["M7_Emin_peak_over_time_to_peak"] = frac(np.where(times[kk] - tc > 0, emin.max(0) / np.maximum(times[kk] - tc, 1e-12), 0))
ryy = np.zeros(len(vol))
for k in range(1, k_sep + 1):
    ryy = np.maximum(ryy, (eyy[k] - eyy[k - 1]) / (times[k] - times[k - 1]))
res["M8_Eyy_rate_max_0.1ms"] = frac(ryy)
# the Fig. 13 zone: pellet diameter plus one cord diameter each side
a, b = mesh.meta["semi_axis_x"], mesh.meta["semi_axis_y"]
zone = cord & (cz <= pellet.radius + 2.0 * math.sqrt(a * b))
for key, rate in (("M0z", rate_sampled), ("M1z", mean_to_peak), ("M2z", effs[k_pk] / (t_peak - tc)),
                  ("M5z", eyy[k_pk] / (t_peak - tc))):
    res[key] = frac(rate, zone)
# medians by axial distance
bands = {}
for lo, hi in ((0, 5), (5, 10), (10, 20), (20, 30), (30, 50), (50, 70)):
    m = cord & (cz >= lo * 1e-3) & (cz < hi * 1e-3)
    bands[f"{lo}-{hi}mm"] = {"sampled": float(np.median(rate_sampled[m])),
                             "M1": float(np.median(mean_to_peak[m])),
                             "emax": float(np.median(emax[m]))}
out = {"name": name, "mesh": mesh_name, "pellet": pellet_name, "opts": opts, "wall_s": wall,
       "max_deformation_mm": 1e3 * ds.attrs["max_deformation_m"],
       "compression": ds.attrs["max_transverse_compression"],
       "h0_mm": 1e3 * float(full.midspan_thickness.values[0]),
       "area_red_cord": ds.attrs["max_area_reduction_cord"],
       "area_red_total": ds.attrs["max_area_reduction_total"],
       "t_contact_ms": 1e3 * tc, "t_peak_ms": 1e3 * t_peak, "t_sep_ms": 1e3 * float(t_sep),
       "peak_force_N": ds.attrs["peak_contact_force_N"],
       "pia_ge_0.20": ds.attrs.get("pia_fraction_strain_ge_0.20"),
       "fractions": res, "bands": bands}
print(json.dumps(out, indent=1))
Path("results/screen").mkdir(parents=True, exist_ok=True)
with open(f"results/screen/{name}.json", "w") as fh:
    json.dump(out, fh, indent=1)
