"""The blind suite scored against the withheld truths: results/tables/gap_blind.csv (with the
gaps from the finite-element confirmation runs), its confusion table, its outcome against
gap_threshold and results/figures/gap_blind.{png,pdf} (virtual data)."""

import json

import matplotlib.pyplot as plt

from cordsim.gap import blind
from cordsim.io import save_figure, script_logging, write_csv

log = script_logging(snakemake.log[0])
rows, pairs = [], []
for name, rep_path, truth_path, fe_path in zip(snakemake.params.cases, snakemake.input.reports,
                                               snakemake.input.truths,
                                               snakemake.input.confirmations):
    with open(rep_path) as fh, open(truth_path) as ft, open(fe_path) as fc:
        truth, report, confirmation = json.load(ft), json.load(fh), json.load(fc)
    rows.append(blind.score_case(name, truth, report, confirmation))
    pairs.append((truth, report))
df = blind.summary(rows)
write_csv(df, snakemake.output.table)
write_csv(blind.confusion(df).reset_index(), snakemake.output.confusion)
write_csv(blind.threshold_sweep(pairs, snakemake.params.threshold_sweep),
          snakemake.output.thresholds)
fig = blind.figure(df)
save_figure(fig, snakemake.output.figure[0])
plt.close(fig)
log.info("blind suite: %d of %d correct", int((df.outcome == "correct").sum()), len(df))
