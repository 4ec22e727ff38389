"""The blind suite scored against the withheld truths: results/tables/gap_blind.csv (with the
gaps from the finite-element confirmation runs), its confusion table, its outcome against
gap_threshold and results/figures/gap_blind.{png,pdf} (virtual data); and as the benchmark
(cordsim.gap.benchmark): results/tables/gap_benchmark.csv (one contract row per case, the
oracle's signal-to-noise where the virtual experiments ran it), its strata, the reliability of
the stated probabilities, the Brier scores and results/figures/gap_benchmark.{png,pdf}."""

import json
import math

import matplotlib.pyplot as plt
import pandas as pd

from cordsim.gap import benchmark, blind
from cordsim.gap import report as gap_report
from cordsim.io import save_figure, script_logging, write_csv

log = script_logging(snakemake.log[0])
rows, pairs, bench = [], [], []
for name, rep_path, truth_path, fe_path in zip(snakemake.params.cases, snakemake.input.reports,
                                               snakemake.input.truths,
                                               snakemake.input.confirmations):
    with open(truth_path) as ft, open(fe_path) as fc:
        truth, confirmation = json.load(ft), json.load(fc)
    report = gap_report.read(rep_path)
    rows.append(blind.score_case(name, truth, report, confirmation))
    pairs.append((truth, report))
    bench.append({**benchmark.score(name, truth["effects"], truth.get("oracle_snr", math.nan),
                                    report, "virtual"),
                  "fe_held_out_shrinkage": confirmation.get("held_out", {}).get("shrinkage",
                                                                                  math.nan)})
df = blind.summary(rows)
write_csv(df, snakemake.output.table)
write_csv(blind.confusion(df).reset_index(), snakemake.output.confusion)
write_csv(blind.threshold_sweep(pairs, snakemake.params.threshold_sweep),
          snakemake.output.thresholds)
fig = blind.figure(df)
save_figure(fig, snakemake.output.figure[0])
plt.close(fig)
scored = pd.DataFrame(bench)
write_csv(scored, snakemake.output.benchmark)
write_csv(benchmark.strata(scored), snakemake.output.strata)
write_csv(benchmark.reliability(scored), snakemake.output.reliability)
write_csv(pd.DataFrame([benchmark.brier(scored)]), snakemake.output.brier)
fig = benchmark.figure(scored, "Benchmark of the gap diagnosis on virtual experiments (not "
                       "measured data)")
save_figure(fig, snakemake.output.benchmark_figure[0])
plt.close(fig)
log.info("blind suite: %d of %d correct", int((df.outcome == "correct").sum()), len(df))
