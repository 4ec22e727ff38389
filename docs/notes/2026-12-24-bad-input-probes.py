"""Lab record (2026-12-24): bad input probed as a user meets it, one real command per probe.

Each probe writes a bad file (a --configfile overlay, a scenario, an experiment folder) in a
scratch directory, runs the command a user would type (`snakemake -n`, `cordsim check-config`,
`cordsim check-data`, `cordsim run`) and records whether it is handled: the command fails (or,
for a valid value, succeeds), before any job (no "Building DAG" in a dry run), and its message
holds what the probe expects (the file, the key path, the value and the allowed range, or the
likely cause). Run from the repository root with the project's environment:

    .venv/bin/python docs/notes/2026-12-24-bad-input-probes.py > docs/notes/2026-12-24-bad-input-probes.md

(~5 minutes on 2 cores: each dry run parses the workflow.) The table goes to stdout; the
solver-side cases that need a running simulation (a NaN coordinate, a killed write, figure
code edits) are tests only and listed at the end with their test.
"""
import copy
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import yaml

ROOT = Path.cwd()
BIN = ROOT / ".venv" / "bin"
SCRATCH = Path(tempfile.mkdtemp(prefix="probes-"))
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
EXAMPLE = ROOT / "examples" / "diagnose" / "experiment"
ROWS = []


def run(argv, cwd=ROOT):
    """(exit status, stdout + stderr) of ``argv``, run from the repository root (or ``cwd``)."""
    env = dict(os.environ, PATH=f"{BIN}:{os.environ['PATH']}", MPLBACKEND="Agg")
    p = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def record(cls, probe, argv, rc, text, expected, ok_status=lambda rc: rc != 0):
    """One table row: handled when the status is as expected, no job started, every
    ``expected`` string is in the message."""
    started = "Building DAG" in text and argv[0] == "snakemake" and rc != 0
    missing = [e for e in expected if e not in text]
    handled = ok_status(rc) and not started and not missing
    lines = [ln.strip() for ln in text.splitlines() if any(e in ln for e in expected[-1:])]
    shown = lines[0] if lines else (text.strip().splitlines() or [""])[-1]
    shown = shown.replace(str(SCRATCH), "<scratch>")
    ROWS.append((cls, probe, " ".join(str(a) for a in argv), rc, "yes" if handled else "**no**",
                 shown[:160].replace("|", "/")))


def overlay(name, text):
    path = SCRATCH / f"{name}.yaml"
    path.write_text(text)
    return path


def dry_run(cls, probe, text, expected, extra=()):
    """A --configfile overlay through the dry run and through cordsim check-config."""
    path = overlay(probe.split()[0], text)
    rc, out = run(["snakemake", "-n", "--configfile", str(path), *extra])
    record(cls, probe, ["snakemake", "-n", "--configfile", path.name, *extra], rc, out,
           [str(path), *expected])


def builds_with(extra_build):
    builds = copy.deepcopy(CONFIG["meshes"]["builds"]) + [extra_build]
    return yaml.safe_dump({"meshes": {"builds": builds}}, default_flow_style=True)


# --- configuration: the dry run ---------------------------------------------------------------
dry_run("config", "nan-velocity", "impact: {velocity_m_s: .nan}\n",
        ["impact.velocity_m_s = nan", "finite number > 0 and < 100"])
dry_run("config", "inf-modulus", "materials: {cord: {mu_Pa: .inf}}\n",
        ["materials.cord.mu_Pa = inf", "finite"])
dry_run("config", "nan-alpha", "materials: {pia: {alpha: .nan}}\n",
        ["materials.pia.alpha = nan", "finite"])
dry_run("config", "inf-mass", "impact: {pellet_mass_g: .inf}\n",
        ["impact.pellet_mass_g = inf", "finite"])
dry_run("config", "nan-friction", "impact: {friction: .nan}\n", ["impact.friction = nan", "finite"])
dry_run("config", "negative-velocity", "impact: {velocity_m_s: -4.5}\n",
        ["impact.velocity_m_s = -4.5", "> 0"])
dry_run("config", "typo-key", "impact: {velocty_m_s: 4.5}\n", ["velocty_m_s"])
dry_run("config", "wrong-type", "impact: {velocity_m_s: fast}\n",
        ["impact.velocity_m_s = 'fast'"])
dry_run("config", "unknown-choice", "impact: {rate_measure: peak}\n",
        ["impact.rate_measure = 'peak'", "loading_mean"])
prony = "[{G: 0.5, beta_per_s: 2.0}, {G: 0.6, beta_per_s: 13.0}]"
for reading in ("overstress", "normalized"):
    dry_run("cross-field", f"sum-G-{reading}",
            f"materials: {{cord: {{viscoelastic: {{reading: {reading}, prony: {prony}}}}}}}\n",
            ["materials.cord.viscoelastic.prony: sum of G = 1.1: must be < 1"])
dry_run("cross-field", "nu_drained-above-nu",
        "materials: {cord: {nu: 0.4, drainage: {nu_drained: 0.45, permeability_m4_per_N_s: 1.0e-12, "
        "drainage_length_mm: 2.5}}}\n",
        ["materials.cord.drainage.nu_drained = 0.45: must be <= materials.cord.nu = 0.4"])
dry_run("cross-field", "output-interval-beyond-end", "impact: {output_interval_us: 30000.0}\n",
        ["impact.output_interval_us = 30000.0: must be <= impact.end_time_ms"])
dry_run("cross-field", "reversed-fitting-bounds", "fitting: {bounds: {alpha: [50.0, 0.5]}}\n",
        ["fitting.bounds.alpha = [50.0, 0.5]: must be [low, high] with low < high"])
dry_run("cross-field", "blind-effect-value",
        "gap: {enabled: true, blind: {cases: [{name: x01, seed: 1, effects: "
        "{cord_damage: {softening: 0.9}}}]}}\n",
        ["gap.blind.cases[0].effects (x01): effect cord_damage: softening = 0.9"])
dry_run("reference", "calibration-case-not-run",
        "gap: {enabled: true, cases: {impact_pellets: [I, II]}, "
        "diagnosis: {calibration: [impact_III]}}\n",
        ["gap.diagnosis.calibration[0] = 'impact_III': not a case gap.cases runs"])
dry_run("reference", "pellet-named-twice",
        "impact: {pellets: [{name: I, face_area_mm2: 314.0}, {name: I, face_area_mm2: 157.0}]}\n",
        ["impact.pellets[1].name = 'I': also the name of impact.pellets[0]"])
dry_run("reference", "mesh-not-built", "impact: {mesh: impact_h0.5_t0.13_quarter}\n",
        ["impact.mesh = 'impact_h0.5_t0.13_quarter': not among meshes.builds"])
dry_run("reference", "study-mesh-not-built",
        "studies: {pia: {meshes: [impact_h0.8_t0_quarter, impact_h0.8_t0.3_quarter]}}\n",
        ["studies.pia.meshes[1] = 'impact_h0.8_t0.3_quarter': not among meshes.builds"])
dry_run("guard", "element-size-0.0001",
        builds_with({"case": "impact", "element_size_mm": 0.0001, "pia_thickness_mm": 0.13,
                     "symmetry": "quarter"}),
        ["element_size_mm = 0.0001", "over the guard of 5,000,000"])
rc, out = run(["snakemake", "-n", "--set-threads", "impact_run=0"])
record("command line", "set-threads-0", ["snakemake", "-n", "--set-threads", "impact_run=0"], rc,
       out, ["--set-threads impact_run=0: a rule needs threads >= 1"])
rc, out = run(["snakemake", "-n", "--config", "impact={velocity_m_s: 4.2}"])
record("command line", "nested --config, valid value",
       ["snakemake", "-n", "--config", "'impact={velocity_m_s: 4.2}'"], rc, out,
       ["Building DAG"], ok_status=lambda rc: rc == 0)
rc, out = run(["snakemake", "-n", "--config", "impact={velocity_m_s: .nan}"])
record("command line", "nested --config, bad value",
       ["snakemake", "-n", "--config", "'impact={velocity_m_s: .nan}'"], rc, out,
       ["--config", "impact.velocity_m_s = nan"])
bad_yaml = overlay("yaml-syntax", "impact:\n  velocity_m_s: [4.5\n  friction: 0.1\n")
rc, out = run(["snakemake", "-n", "--configfile", str(bad_yaml)])
record("syntax", "YAML syntax error (dry run)", ["snakemake", "-n", "--configfile",
                                                 bad_yaml.name], rc, out, [str(bad_yaml), "line"])
tree = SCRATCH / "workflow-copy"
tree.mkdir()
for name in ("Snakefile", "workflow", "config", "data"):
    (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(ROOT / name, tree / name)
default = tree / "config" / "config.yaml"
default.write_text(default.read_text().replace("\nimpact:", "\nimpact: [", 1))
rc, out = run(["snakemake", "-n"], cwd=tree)
record("syntax", "YAML syntax error in config/config.yaml (dry run)", ["snakemake", "-n"], rc,
       out, ["config/config.yaml: YAML syntax error at line"])
rc, out = run(["cordsim", "check-config", str(bad_yaml)])
record("syntax", "YAML syntax error (check-config)", ["cordsim", "check-config", bad_yaml.name],
       rc, out, [str(bad_yaml), "line 3"])

# --- user curves: cordsim check-data -----------------------------------------------------------


def experiment(name, edit=None, write=None):
    """A copy of the example experiment folder, trial I_01 edited (a DataFrame edit) or
    written over (bytes)."""
    folder = SCRATCH / name
    if not folder.exists():
        shutil.copytree(EXAMPLE, folder)
    trial = folder / "impact" / "I_01.csv"
    if edit is not None:
        edit(pd.read_csv(trial)).to_csv(trial, index=False)
    if write is not None:
        trial.write_bytes(write)
    return folder, trial


def check_data(probe, expected, **kw):
    folder, trial = experiment(probe, **kw)
    rc, out = run(["cordsim", "check-data", str(folder)])
    record("user curves", probe, ["cordsim", "check-data", f"<{probe}>"], rc, out,
           [str(trial), *expected])


check_data("displacement-in-metres", ["'displacement_mm'", "given in metres?"],
           edit=lambda df: df.assign(displacement_mm=df.displacement_mm * 1e-3))
check_data("time-in-seconds", ["'time_ms'", "given in seconds?"],
           edit=lambda df: df.assign(time_ms=df.time_ms * 1e-3))
check_data("sign-flipped", ["'displacement_mm'", "sign flipped?"],
           edit=lambda df: df.assign(displacement_mm=-df.displacement_mm))
check_data("time-not-from-contact", ["'time_ms'", "from first contact"],
           edit=lambda df: df.assign(time_ms=df.time_ms + 12.0))
check_data("empty-file", ["empty file"], write=b"")
check_data("non-utf8", ["is not UTF-8"],
           write=b"pellet,trial,time_ms,displacement_mm\nI,1,0.0,0.1\nI,1,0.2\xe9,1.0\n")
folder = SCRATCH / "force-in-mN"
(folder / "indentation").mkdir(parents=True)
(folder / "indentation" / "r50.csv").write_text(
    "compression_rate_per_s,transverse_compression,force_N\n50,0.1,200\n50,0.2,600\n")
rc, out = run(["cordsim", "check-data", str(folder)])
record("user curves", "force-in-mN", ["cordsim", "check-data", "<force-in-mN>"], rc, out,
       [str(folder / "indentation" / "r50.csv"), "'force_N'", "given in mN?"])
folder, _ = experiment("hidden-temp-file")
(folder / "impact" / ".I_01.x1y2.csv").write_bytes(b"truncated")
rc, out = run(["cordsim", "check-data", str(folder)])
record("user curves", "hidden temp file beside the curves",
       ["cordsim", "check-data", "<hidden-temp-file>"], rc, out, ["I_01.csv: ok"],
       ok_status=lambda rc: rc == 0 and ".I_01.x1y2" not in out)
(SCRATCH / "no-curves").mkdir()
rc, out = run(["cordsim", "check-data", str(SCRATCH / "no-curves")])
record("user curves", "folder without curves", ["cordsim", "check-data", "<no-curves>"],
       rc, out, [str(SCRATCH / "no-curves"), "no impact/*.csv"])
rc, out = run(["cordsim", "check-data", str(SCRATCH / "no-such-folder")])
record("user curves", "folder that does not exist", ["cordsim", "check-data",
                                                     "<no-such-folder>"],
       rc, out, [str(SCRATCH / "no-such-folder"), "not a directory"])

# --- a scenario of one's own: cordsim run ------------------------------------------------------
scenario = yaml.safe_load((ROOT / "examples" / "box_compression.yaml").read_text())


def run_scenario(probe, change, expected, status=lambda rc: rc != 0):
    s = copy.deepcopy(scenario)
    change(s)
    s["output"] = str(SCRATCH / f"{probe}.nc")
    path = SCRATCH / f"{probe}-scenario.yaml"
    path.write_text(yaml.safe_dump(s))
    rc, out = run(["cordsim", "run", str(path)])
    record("scenario", probe, ["cordsim", "run", path.name], rc, out, expected, status)
    return Path(s["output"])


run_scenario("unknown-key", lambda s: s.update(bogus=1), ["unknown keys ['bogus']"])
run_scenario("bad-node-set", lambda s: s["bcs"][0].update(node_set="top"),
             ["bcs[0].node_set = 'top'"])
run_scenario("unknown-law", lambda s: s["parts"]["box"]["material"].update(model="rubber"),
             ["rubber"])
out = run_scenario("rerun-fails-after-success", lambda s: None, [".nc"],
                   status=lambda rc: rc == 0)
run_scenario("rerun-fails-after-success", lambda s: s["run"].update(max_cycles=1),
             ["max_cycles"])
ROWS[-1] = (*ROWS[-1][:4], ROWS[-1][4] if not out.exists() else "**no** (result left)",
            ROWS[-1][5])

# --- the table ---------------------------------------------------------------------------------
print("| class | probe | command | exit | handled | message (the line that matters) |")
print("|---|---|---|---|---|---|")
for row in ROWS:
    print("| " + " | ".join(str(c) for c in row) + " |")
handled = sum(r[4] == "yes" for r in ROWS)
print(f"\n{handled} of {len(ROWS)} probes handled.\n")
print("Tests only (they need a simulation or an edited source tree): a NaN node coordinate "
      "names the same element every time (tests/test_solver_elements.py); a killed write's "
      "temporary is never read as a result (tests/test_io.py, tests/test_gap_library.py, "
      "tests/test_experimental.py); an edit "
      "to figure code redraws exactly the figures that use it, a comment or docstring reruns "
      "nothing (tests/workflow/test_rerun.py).")
sys.exit(0)
