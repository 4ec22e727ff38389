"""Solver benchmark: ns per element-cycle of the element + material kernel and of the whole
cycle, ``full`` and ``reduced``, cord material (Ogden + 3 Prony terms, paper Table 1), at the
requested mesh sizes and thread counts: the rows of docs/performance.md's table (kernel, whole cycle over
kernel, bytes per element with all state, 2-thread speed-up), with peak RSS, the machine's load,
machine and commit. Each figure is the best of ``--repeats`` timed runs. The profile split: the
same element pass with a do-nothing law (:mod:`cordsim.materials.null`) gives the kinematics'
CPU time, and the law's is the difference. The memory roofline: the element pass's compulsory
traffic (:func:`compulsory_bytes`) over the machine's STREAM-triad bandwidth at the same thread
count (:func:`triad_bandwidth`), the time below which no kernel can move its data.

    python -m cordsim.bench                       # ~50k and ~400k elements, 1 and 2 threads,
                                                  # float64 and float32 element/law arithmetic
    python -m cordsim.bench --elements 2000 --cycles 20   # quick
    python -m cordsim.bench --precisions float64  # the double-precision rows only
    python -m cordsim.bench --history-precision float32   # QLV histories stored in float32

Writes a JSON list of records to ``results/bench/solver.json``. The first cycle's time (compile,
or load from the disk cache) is reported per formulation.
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import platform
import resource
import subprocess
import sys
import time

import numba
import numpy as np

from cordsim.io import write_json
from cordsim.materials import Material
from cordsim.materials.null import NULL
from cordsim.precision import PRECISIONS
CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0,
        "viscoelastic": {"reading": "overstress", "prony": [{"G": 0.033, "beta_per_s": 2.0},
                                   {"G": 0.296, "beta_per_s": 13.0},
                                   {"G": 0.406, "beta_per_s": 406.0}]}}


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _engine(n_elements: int, formulation: str, material: Material | None = None,
            history_precision: str = "float64", precision: str = "float64"):
    from cordsim.materials import build
    from cordsim.solver.boxmesh import box_mesh
    from cordsim.solver.engine import Engine
    from cordsim.solver.model import NodalBC, PartSpec
    n = max(1, round((n_elements / 4) ** (1 / 3)))
    mesh = box_mesh((2e-3 * n, 2e-3 * n, 16e-3 * n), (n, n, 4 * n))
    cord = {**CORD, "viscoelastic": {**CORD["viscoelastic"],
                                      "history_precision": history_precision}}
    material = build(cord) if material is None else material
    eng = Engine(mesh, {"box": PartSpec(material, formulation, precision=precision)},
                 bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2)),
                      NodalBC(mesh.node_sets["zmax"], (2,), "velocity", lambda t: -1.0)])
    # start from a 1% axial compression: distinct principal stretches, as in a loaded model
    eng.x = eng.X @ np.diag([1.005, 1.005, 0.99])
    return eng


def model_bytes_per_element(eng) -> float:
    """Bytes of every array the engine holds (nodal, element, material state, contact), over the
    element count: the memory one element costs, all state included."""
    arrays = [v for v in vars(eng).values() if isinstance(v, np.ndarray)]
    arrays += list(eng.out)
    for p in eng.parts:
        arrays += [p.elems, *p.state]
    return sum(a.nbytes for a in arrays) / eng.hexes.shape[0]


def compulsory_bytes(eng) -> float:
    """Bytes the element pass must move per element-cycle, a lower bound: every material state
    array read and written; of the element outputs, the force rows three times (the old work
    term reads them, the kernel writes them, the nodal gather reads them), the running maxima and
    the work read and written, the rest written; the connectivity, the node-element map and the
    nodal X, x, v read and the internal force written once per node (perfect cache reuse
    between the elements that share a node)."""
    out = eng.out
    state = sum(a.nbytes for p in eng.parts for a in p.state)
    outputs = (3 * out.force.nbytes + 2 * (out.work.nbytes + out.rate_max.nbytes
                                           + out.strain_max.nbytes)
               + out.dt.nbytes + out.stored.nbytes + out.hourglass.nbytes + out.status.nbytes)
    once = (eng.hexes.nbytes + eng.indptr.nbytes + eng.rows.nbytes + eng.X.nbytes
            + eng.x.nbytes + eng.v.nbytes + eng.f_int.nbytes
            + sum(p.elems.nbytes for p in eng.parts))
    return (2 * state + outputs + once) / eng.hexes.shape[0]


@numba.njit(parallel=True, cache=True)
def _triad(a, b, c, s):
    for i in numba.prange(a.size):
        a[i] = b[i] + s * c[i]


def triad_bandwidth(threads: int, n: int = 1 << 25, repeats: int = 10) -> float:
    """STREAM triad (a = b + s c) bandwidth in bytes per second on ``threads`` threads, 24 bytes
    per index as STREAM counts them (the kernels' stores allocate lines alike), best of
    ``repeats``; arrays of ``n`` doubles (256 MB each by default, far beyond the caches)."""
    numba.set_num_threads(threads)
    a, b, c = np.zeros(n), np.ones(n), np.full(n, 2.0)
    _triad(a, b, c, 3.0)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        _triad(a, b, c, 3.0)
        best = min(best, time.perf_counter() - t0)
    return 24.0 * n / best


def _best_of(repeats: int, cycles: int, step) -> tuple[float, float]:
    """(wall, process CPU) seconds per cycle, each the best of ``repeats`` runs of ``cycles``:
    the minimum is the figure least disturbed by other work on the machine."""
    wall = cpu = math.inf
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        for _ in range(cycles):
            step()
        wall = min(wall, (time.perf_counter() - w0) / cycles)
        cpu = min(cpu, (time.process_time() - c0) / cycles)
    return wall, cpu


def measure(n_elements: int, formulation: str, threads: int, cycles: int, repeats: int,
            history_precision: str = "float64", precision: str = "float64") -> dict:
    """One benchmark record (the engine is compressed so the material does real work), with the
    element and law arithmetic in ``precision``."""
    numba.set_num_threads(threads)
    bare = _engine(n_elements, formulation, NULL, precision=precision)
    bare.cycle()
    _, kinematics_cpu = _best_of(repeats, cycles,
                                 lambda: bare.element_pass(bare.dt_half, bare.dt_half))
    del bare  # one engine at a time, so that the peak RSS is one model's
    gc.collect()
    eng = _engine(n_elements, formulation, history_precision=history_precision,
                  precision=precision)
    ne = eng.hexes.shape[0]
    t0 = time.perf_counter()
    eng.cycle()  # first call compiles (or loads) the kernels
    compile_s = time.perf_counter() - t0
    for _ in range(3):
        eng.cycle()
    kernel, kernel_cpu = _best_of(repeats, cycles,
                                  lambda: eng.element_pass(eng.dt_half, eng.dt_half))
    whole, whole_cpu = _best_of(repeats, cycles, eng.cycle)
    return {"formulation": formulation, "elements": int(ne), "threads": threads,
            "precision": precision, "history_precision": history_precision,
            "kernel_ns_per_element_cycle": kernel / ne * 1e9,
            "kernel_cpu_ns_per_element_cycle": kernel_cpu / ne * 1e9,
            "kinematics_cpu_ns_per_element_cycle": kinematics_cpu / ne * 1e9,
            "cycle_ns_per_element_cycle": whole / ne * 1e9,
            "cycle_cpu_ns_per_element_cycle": whole_cpu / ne * 1e9,
            "cycle_over_kernel": whole / kernel,
            "bytes_per_element": model_bytes_per_element(eng),
            "compulsory_bytes_per_element_cycle": compulsory_bytes(eng),
            "first_cycle_s_incl_compile": compile_s,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "load_average_1min": os.getloadavg()[0],
            "machine": f"{platform.node()} {platform.machine()} {platform.processor() or ''} "
                       f"{os.cpu_count()} cores".strip(),
            "commit": _commit()}


def rooflines(records: list[dict], bandwidth: dict[int, float]) -> None:
    """Add the triad bandwidth of each record's thread count and the memory floor it sets
    (compulsory bytes / bandwidth, ns per element-cycle)."""
    for r in records:
        r["triad_bandwidth_GB_s"] = bandwidth[r["threads"]] / 1e9
        r["memory_floor_ns_per_element_cycle"] = (r["compulsory_bytes_per_element_cycle"]
                                                  / bandwidth[r["threads"]] * 1e9)


def speedups(records: list[dict]) -> None:
    """Add ``speedup_over_1_thread`` (kernel wall time) to each record that has a 1-thread twin."""
    one = {(r["formulation"], r["elements"], r["precision"]): r["kernel_ns_per_element_cycle"]
           for r in records if r["threads"] == 1}
    for r in records:
        base = one.get((r["formulation"], r["elements"], r["precision"]))
        if base is not None:
            r["speedup_over_1_thread"] = base / r["kernel_ns_per_element_cycle"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m cordsim.bench",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[50_000, 400_000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--formulations", nargs="+", default=["full", "reduced"],
                    choices=["full", "reduced"])
    ap.add_argument("--cycles", type=int, default=10, help="cycles per timed run")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs; the best is reported")
    ap.add_argument("--precisions", nargs="+", default=list(PRECISIONS), choices=PRECISIONS,
                    help="element and law arithmetic (float32: coordinates, velocities and "
                         "forces stay float64)")
    ap.add_argument("--history-precision", default="float64", choices=["float64", "float32"],
                    help="storage of the cord's QLV histories (float64 arithmetic)")
    ap.add_argument("--out", default="results/bench/solver.json")
    args = ap.parse_args(argv)
    for key in ("elements", "threads", "cycles", "repeats"):
        for v in np.atleast_1d(getattr(args, key)):
            if v < 1:
                raise SystemExit(f"--{key} {v}: allowed >= 1")
    records = [measure(ne, form, th, args.cycles, args.repeats, args.history_precision, prec)
               for form in args.formulations for ne in args.elements for prec in args.precisions
               for th in args.threads]
    speedups(records)
    rooflines(records, {th: triad_bandwidth(th) for th in sorted(set(args.threads))})
    print(f"{'formulation':11s} {'elements':>8s} {'prec.':>7s} {'thr':>3s} {'kernel ns':>9s} "
          f"{'CPU ns':>8s} "
          f"{'kinem. CPU':>10s} {'cycle CPU':>9s} {'cycle/kernel':>12s} {'speed-up':>8s} "
          f"{'B/element':>9s} {'traffic B':>9s} {'triad GB/s':>10s} {'floor ns':>8s} "
          f"{'RSS MB':>7s} {'load':>5s}", file=sys.stderr)
    for r in records:
        print(f"{r['formulation']:11s} {r['elements']:8d} {r['precision']:>7s} {r['threads']:3d} "
              f"{r['kernel_ns_per_element_cycle']:9.0f} "
              f"{r['kernel_cpu_ns_per_element_cycle']:8.0f} "
              f"{r['kinematics_cpu_ns_per_element_cycle']:10.0f} "
              f"{r['cycle_cpu_ns_per_element_cycle']:9.0f} {r['cycle_over_kernel']:12.2f} "
              f"{r.get('speedup_over_1_thread', math.nan):8.2f} {r['bytes_per_element']:9.0f} "
              f"{r['compulsory_bytes_per_element_cycle']:9.0f} {r['triad_bandwidth_GB_s']:10.1f} "
              f"{r['memory_floor_ns_per_element_cycle']:8.0f} {r['peak_rss_mb']:7.0f} "
              f"{r['load_average_1min']:5.1f}", file=sys.stderr)
    print(f"machine: {records[0]['machine']}; commit {records[0]['commit']}; QLV histories "
          f"{args.history_precision}; CPU ns = process "
          "CPU time (all threads) per element-cycle; kinem. CPU = the same with a do-nothing law "
          "(the law costs the difference); cycle CPU = the whole cycle's (less the kernel's CPU "
          "ns: the nodal work, contact-free); traffic B = the element pass's compulsory bytes per "
          "element-cycle, floor ns = those bytes at the STREAM-triad bandwidth (the memory "
          "roofline)", file=sys.stderr)
    write_json(records, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
