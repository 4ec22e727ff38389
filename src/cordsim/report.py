"""The study report: one self-contained HTML page a person reads first (``results/report.html``).

It shows what the workflow gave it and nothing it did not: every input path is listed, each
expected figure or table that is absent is named as missing (never skipped in silence), figures
are embedded as base64 PNGs (the page has no external files), tables are rendered from their
CSVs, the open questions are answered from ``data/paper/assumptions.csv`` rows, and the cost of
each stage is summed from Snakemake's benchmark TSVs. Anything built on virtual data is flagged:
a figure named in ``virtual_figures`` and every table row whose ``source`` column says virtual.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

VIRTUAL_BADGE = '<span class="virtual">VIRTUAL DATA: generated, not measured</span>'
#: the benchmark TSV columns the cost table needs (Snakemake writes more)
BENCHMARK_COLUMNS = ("s", "max_rss", "cpu_time")

STYLE = """
body { font-family: sans-serif; max-width: 72rem; margin: 2rem auto; color: #222; }
table { border-collapse: collapse; font-size: 0.8rem; margin: 0.5rem 0 1.5rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.4rem; text-align: left; vertical-align: top; }
th { background: #eee; }
tr.virtual td { background: #fff3cd; }
.virtual { background: #ffc107; color: #000; font-weight: bold; padding: 0 0.3rem; }
.missing { color: #b00020; font-weight: bold; }
figure { margin: 1rem 0 2rem; }
figure img { max-width: 100%; border: 1px solid #ddd; }
"""


def read_benchmark(path: str | Path) -> dict[str, float]:
    """One job's cost from its Snakemake benchmark TSV: wall time ``s`` and ``cpu_time`` (mean
    over the repeats, one row each) and peak ``max_rss`` (MB). Snakemake writes ``-`` where it
    could not measure; that becomes NaN."""
    df = pd.read_csv(path, sep="\t", na_values=["-", "NA"])
    missing = [c for c in BENCHMARK_COLUMNS if c not in df.columns]
    if missing or df.empty:
        raise ValueError(f"{path}: benchmark columns {missing or 'rows'} missing; expected a "
                         f"Snakemake benchmark TSV with columns {list(BENCHMARK_COLUMNS)}")
    return {"wall_s": float(df["s"].mean()), "cpu_s": float(df["cpu_time"].mean()),
            "max_rss_mb": float(df["max_rss"].max())}


def stage_costs(benchmark_root: str | Path, stage_of: Mapping[str, str] | None = None
                ) -> pd.DataFrame:
    """Cost per stage from every ``<root>/<stage>/**/*.tsv``: number of jobs, summed wall and CPU
    time (the serial-equivalent cost; parallel jobs overlap in elapsed time) and the largest peak
    memory. The stage is the first path component under ``benchmark_root``, or
    ``stage_of[<path relative to the root>]`` for a job one stage runs for another (the studies'
    impact runs: rule impact_run, benchmarked under ``impact/``, counted as ``studies``)."""
    root = Path(benchmark_root)
    stage_of = dict(stage_of or {})
    rows = []
    for path in sorted(root.glob("**/*.tsv")):
        rel = path.relative_to(root)
        if len(rel.parts) < 2:
            raise ValueError(f"{path}: benchmark outside a stage folder; expected "
                             f"{root}/<stage>/.../<job>.tsv")
        rows.append({"stage": stage_of.get(rel.as_posix(), rel.parts[0]),
                     **read_benchmark(path)})
    columns = ["stage", "n_jobs", "wall_s", "cpu_s", "max_rss_mb"]
    if not rows:
        return pd.DataFrame(columns=columns)
    df = pd.DataFrame(rows)
    out = df.groupby("stage", sort=True).agg(
        n_jobs=("wall_s", "size"), wall_s=("wall_s", "sum"),
        cpu_s=("cpu_s", lambda s: s.sum(min_count=1)), max_rss_mb=("max_rss_mb", "max"))
    return out.reset_index()[columns]


def virtual_rows(df: pd.DataFrame) -> pd.Series:
    """True for each row whose ``source`` column names virtual data (all False without one)."""
    if "source" not in df.columns:
        return pd.Series(False, index=df.index)
    return df["source"].astype(str).str.contains("virtual", case=False, na=False)


def render(inputs: Sequence[str | Path], *, expected: Sequence[str], tables: Mapping[str, str],
           assumptions: pd.DataFrame, open_questions: Mapping[str, Sequence[str]],
           virtual_figures: Sequence[str], benchmark_root: str | Path, title: str,
           unbenchmarked: Sequence[str] = (), stage_of: Mapping[str, str] | None = None) -> str:
    """The report page as one HTML string.

    ``inputs``: every file the report was given; ``expected``: the paths a complete study has
    (absent ones are listed as missing); ``tables``: section heading -> CSV path, rendered in
    that order before any other CSV input (or marked missing); ``open_questions``: topic ->
    quantities of ``assumptions`` (its ``quantity`` column) that answer it;
    ``virtual_figures``: figure stems (``fig4``) built on virtual data (flagged where present);
    ``unbenchmarked``: rules without a ``benchmark:`` directive, whose cost the stage sums
    cannot include (named, not hidden); ``stage_of``: benchmark path (relative to
    ``benchmark_root``) -> the stage its cost counts for (:func:`stage_costs`)."""
    paths = [Path(p) for p in inputs]
    given = {p.as_posix() for p in paths}
    missing = [p for p in expected if Path(p).as_posix() not in given]
    stems = {p.stem for p in paths if p.suffix == ".png"}
    virtual_figures = [f for f in virtual_figures if f in stems]
    named = {Path(p).as_posix() for p in tables.values()}
    other_tables = {p.as_posix(): p.as_posix() for p in paths
                    if p.suffix == ".csv" and p.as_posix() not in named}
    body = [f"<h1>{html.escape(title)}</h1>",
            _summary(paths, missing, virtual_figures),
            _section("Open questions answered", _open_questions(assumptions, open_questions))]
    for heading, path in {**tables, **other_tables}.items():
        if Path(path).as_posix() in given:
            content = _table_html(pd.read_csv(path, keep_default_na=False, na_values=[""]), path)
        else:
            content = (f'<p class="missing">missing: <code>{html.escape(path)}</code> '
                       "was not given</p>")
        body.append(_section(heading, content))
    body.append(_section("Figures", "".join(_figure(p, p.stem in set(virtual_figures))
                                            for p in paths if p.suffix == ".png")))
    body.append(_section("Cost of each stage", _costs(benchmark_root, unbenchmarked, stage_of)))
    body.append(_section("Inputs given", "<ul>" + "".join(
        f"<li><code>{html.escape(p.as_posix())}</code></li>" for p in paths) + "</ul>"))
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")


def _section(heading: str, content: str) -> str:
    return f"<section><h2>{html.escape(heading)}</h2>\n{content}</section>"


def _summary(paths: Sequence[Path], missing: Sequence[str], virtual_figures: Sequence[str]) -> str:
    n_fig = sum(p.suffix == ".png" for p in paths)
    lines = [f"<p>{len(paths)} inputs: {n_fig} figures (PNG, each with its PDF beside it), "
             f"{sum(p.suffix == '.csv' for p in paths)} tables.</p>"]
    if missing:
        lines.append(f'<p class="missing">{len(missing)} expected outputs were not given to the '
                     "report (not produced by the workflow):</p><ul>" + "".join(
                         f'<li class="missing"><code>{html.escape(p)}</code></li>'
                         for p in missing) + "</ul>")
    else:
        lines.append("<p>Every expected figure and table is present.</p>")
    if virtual_figures:
        lines.append(f"<p>{VIRTUAL_BADGE} No experimental curves ship with the repository; these "
                     "figures are built on virtual (generated) data: "
                     + ", ".join(html.escape(s) for s in virtual_figures)
                     + ". Tables flag such rows in yellow.</p>")
    return "\n".join(lines)


def _open_questions(assumptions: pd.DataFrame, topics: Mapping[str, Sequence[str]]) -> str:
    by_quantity = assumptions.set_index("quantity")
    out = []
    for topic, quantities in topics.items():
        unknown = [q for q in quantities if q not in by_quantity.index]
        if unknown:
            raise ValueError(f"report: open_questions[{topic!r}] = {unknown} not in assumptions "
                             f"quantities {sorted(by_quantity.index)}")
        rows = assumptions[assumptions["quantity"].isin(quantities)]
        out.append(f"<h3>{html.escape(topic)}</h3>"
                   + _table_html(rows[["quantity", "value", "unit", "reason", "source"]], None))
    return "\n".join(out)


def _table_html(df: pd.DataFrame, path: str | None) -> str:
    flags = virtual_rows(df)
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    rows = []
    for flag, (_, row) in zip(flags, df.iterrows()):
        cells = "".join(f"<td>{html.escape(_cell(v))}</td>" for v in row)
        rows.append(f'<tr class="virtual">{cells}</tr>' if flag else f"<tr>{cells}</tr>")
    caption = f"<p><code>{html.escape(path)}</code>, {len(df)} rows</p>" if path else ""
    badge = (f"<p>{VIRTUAL_BADGE} {int(flags.sum())} rows built on virtual data</p>"
             if flags.any() else "")
    return f"{caption}{badge}<table><tr>{head}</tr>{''.join(rows)}</table>"


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def _figure(path: Path, virtual: bool) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    pdf = path.with_suffix(".pdf").as_posix()
    badge = f" {VIRTUAL_BADGE}" if virtual else ""
    return (f'<figure id="{html.escape(path.stem)}"><img alt="{html.escape(path.stem)}" '
            f'src="data:image/png;base64,{data}"><figcaption><code>{html.escape(path.as_posix())}'
            f"</code> (PDF: <code>{html.escape(pdf)}</code>){badge}</figcaption></figure>")


def _costs(benchmark_root: str | Path, unbenchmarked: Sequence[str],
           stage_of: Mapping[str, str] | None) -> str:
    df = stage_costs(benchmark_root, stage_of)
    unmeasured = ("" if not unbenchmarked else
                  f'<p class="missing">Not measured (no <code>benchmark:</code> directive), so not '
                  f"in the sums: {', '.join(html.escape(r) for r in unbenchmarked)}.</p>")
    if df.empty:
        return (f'<p class="missing">No benchmark TSVs under '
                f"<code>{html.escape(str(benchmark_root))}</code>.</p>{unmeasured}")
    total = pd.DataFrame([{"stage": "total", "n_jobs": df["n_jobs"].sum(),
                           "wall_s": df["wall_s"].sum(), "cpu_s": df["cpu_s"].sum(min_count=1),
                           "max_rss_mb": df["max_rss_mb"].max()}])
    note = ("<p>Sum over the stage's jobs of each job's wall time (Snakemake benchmark "
            "<code>s</code>, mean over repeats): the serial-equivalent cost. Jobs run in parallel "
            "overlap, so elapsed time with <code>-j2</code> is shorter. Only rules with a "
            "<code>benchmark:</code> directive are counted; the report's own job appears from "
            "its previous run, if any.</p>")
    return note + _table_html(pd.concat([df, total], ignore_index=True), None) + unmeasured
