"""results/report.html: banner, verdict, figures, tables, open questions and stage costs; and
results/bench/paper_run.json, the run's record (when, how long, per stage, from its benchmarks)."""

import os

import pandas as pd

from cordsim.io import atomic_path, script_logging, write_json
from cordsim.reporting.costs import run_record
from cordsim.reporting.report import Banner, render

log = script_logging(snakemake.log[0])
p = snakemake.params
banner = Banner.collect(p.config_files)
page = render(list(snakemake.input.results), banner=banner,
              verdict=p.verdict, expected=list(p.expected), tables=dict(p.tables),
              assumptions=pd.read_csv(snakemake.input.assumptions),
              open_questions={k: list(v) for k, v in p.open_questions.items()},
              virtual_figures=list(p.virtual_figures), benchmark_root=p.benchmark_root,
              title=p.title, unbenchmarked=list(p.unbenchmarked),
              stage_of=dict(p.benchmark_stages))
with atomic_path(snakemake.output.report) as tmp:
    tmp.write_text(page, encoding="utf-8")
log.info("wrote %s (%d inputs, %d kB)", snakemake.output.report, len(snakemake.input.results),
         len(page) // 1024)
record = run_record(p.benchmark_root, commit=banner.commit, machine=banner.machine,
                    cores=os.cpu_count() or 1, config_files=banner.config_files,
                    stage_of=dict(p.benchmark_stages), exclude=[p.own_benchmark])
write_json(record, snakemake.output.run_record)
log.info("wrote %s: %d jobs, %.0f s from the first job's start to the last one's end",
         snakemake.output.run_record, record["jobs"], record["elapsed_s"])
