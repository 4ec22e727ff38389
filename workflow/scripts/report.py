"""results/report.html: banner, verdict, figures, tables, open questions and stage costs."""

import pandas as pd

from cordsim.io import atomic_path, script_logging
from cordsim.reporting.report import Banner, render

log = script_logging(snakemake.log[0])
p = snakemake.params
page = render(list(snakemake.input.results), banner=Banner.collect(p.config_files),
              verdict=p.verdict, expected=list(p.expected), tables=dict(p.tables),
              assumptions=pd.read_csv(snakemake.input.assumptions),
              open_questions={k: list(v) for k, v in p.open_questions.items()},
              virtual_figures=list(p.virtual_figures), benchmark_root=p.benchmark_root,
              title=p.title, unbenchmarked=list(p.unbenchmarked),
              stage_of=dict(p.benchmark_stages))
with atomic_path(snakemake.output[0]) as tmp:
    tmp.write_text(page, encoding="utf-8")
log.info("wrote %s (%d inputs, %d kB)", snakemake.output[0], len(snakemake.input.results),
         len(page) // 1024)
