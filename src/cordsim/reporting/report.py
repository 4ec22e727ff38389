"""The study report: one self-contained HTML page a person reads first (``results/report.html``).

Laid out for a reader: a banner first (the configuration, SMOKE in large type for the smoke
configuration, commit, date, machine: :class:`Banner`), the verdict (every reported number: paper,
ours, tolerance, within), a table of contents, the figures in the paper's order with what each shows
beside the paper's caption (:data:`cordsim.reporting.plots.captions.FIGURES`), then the tables, the
open questions (``data/paper/assumptions.csv`` rows) and the cost of each stage (Snakemake's
benchmark TSVs).

It shows what the workflow gave it and nothing it did not: every input path is listed, each
expected figure or table that is absent is named as missing (never skipped in silence), and
figures are embedded as base64 PNGs (the page has no external files). Anything built on virtual
data is flagged: a figure named in ``virtual_figures`` and every table row whose ``source`` or
``note`` column says virtual (the material-fit rows of the reproduction table say it in their
note).
"""

from __future__ import annotations

import base64
import datetime
import html
import math
import os
import platform
import re
import subprocess
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from cordsim.reporting.costs import stage_costs
from cordsim.reporting.plots.captions import FIGURES

VIRTUAL_BADGE = '<span class="virtual">VIRTUAL DATA: generated, not measured</span>'

STYLE = """
body { font-family: sans-serif; max-width: 72rem; margin: 2rem auto; color: #222; }
table { border-collapse: collapse; font-size: 0.8rem; margin: 0.5rem 0 1.5rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.4rem; text-align: left; vertical-align: top; }
th { background: #eee; }
tr.virtual td { background: #fff3cd; }
td.within-true { background: #d4edda; }
td.within-false { background: #f8d7da; }
.banner { border: 2px solid #444; padding: 0.5rem 1rem; margin-bottom: 1rem; background: #f6f6f6; }
.banner.smoke { border-color: #b00020; background: #fde8e8; }
.smoke-flag { font-size: 3rem; font-weight: bold; color: #b00020; margin: 0; }
.virtual { background: #ffc107; color: #000; font-weight: bold; padding: 0 0.3rem; }
.missing { color: #b00020; font-weight: bold; }
figure { margin: 1rem 0 2rem; }
figure img { max-width: 100%; border: 1px solid #ddd; }
"""


#: config file stems that mark the smoke configuration (``--configfile config/smoke.yaml``)
SMOKE_CONFIGS = ("smoke",)


@dataclass(frozen=True)
class Banner:
    """Which run the page reports: the config files (the base first, then the overlays Snakemake
    merged onto it), the git commit (``None`` without one), the date and the machine."""

    config_files: tuple[str, ...]
    commit: str | None
    date: str
    machine: str

    @property
    def name(self) -> str:
        """The configuration's name: its files' stems in merge order (``config + smoke``)."""
        return " + ".join(Path(f).stem for f in self.config_files)

    @property
    def smoke(self) -> bool:
        """True when a smoke config file is among the files (no key in the config says so)."""
        return any(Path(f).stem in SMOKE_CONFIGS for f in self.config_files)

    @classmethod
    def collect(cls, config_files: Sequence[str | Path], cwd: str | Path = ".") -> Banner:
        """The banner of a report written now, here, from ``config_files``."""
        now = datetime.datetime.now().astimezone()
        return cls(tuple(str(f) for f in config_files), git_commit(cwd),
                   now.strftime("%Y-%m-%d %H:%M %Z"),
                   f"{platform.node()} ({cpu_model()}, {platform.system()} "
                   f"{platform.machine()}, {os.cpu_count()} CPUs)")


def cpu_model() -> str:
    """The processor's name (``/proc/cpuinfo``'s first ``model name``), else the platform's."""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown processor"


def git_commit(cwd: str | Path = ".") -> str | None:
    """HEAD's short hash, with ``+ local changes`` when tracked files differ from it; ``None``
    without git or outside a repository (a copied results tree still gets its report)."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=cwd, check=True,
                              capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "diff", "--quiet", "HEAD"], cwd=cwd,
                               capture_output=True).returncode == 1
    except (OSError, subprocess.CalledProcessError):
        return None
    return head + (" + local changes" if dirty else "")


def virtual_rows(df: pd.DataFrame) -> pd.Series:
    """True for each row whose ``source`` or ``note`` column names virtual data."""
    flags = pd.Series(False, index=df.index)
    for column in ("source", "note"):
        if column in df.columns:
            flags |= df[column].astype(str).str.contains("virtual", case=False, na=False)
    return flags


def render(inputs: Sequence[str | Path], *, banner: Banner, verdict: str, expected: Sequence[str],
           tables: Mapping[str, str], assumptions: pd.DataFrame,
           open_questions: Mapping[str, Sequence[str]], virtual_figures: Sequence[str],
           benchmark_root: str | Path, title: str, unbenchmarked: Sequence[str] = (),
           stage_of: Mapping[str, str] | None = None) -> str:
    """The report page as one HTML string.

    ``inputs``: every file the report was given; ``banner``: the run it reports; ``verdict``: the
    reproduction table's path (``results/tables/reproduction.csv``, judged columns,
    :data:`cordsim.validation.reproduction.JUDGED_COLUMNS`); ``expected``: the paths a complete
    study has (absent ones are listed as missing); ``tables``: section heading -> CSV path, rendered
    in that order after the figures, before any other CSV input (or marked missing);
    ``open_questions``: topic -> quantities of ``assumptions`` (its ``quantity`` column) that answer
    it; ``virtual_figures``: figure stems (``fig4``) built on virtual data (flagged where present);
    ``unbenchmarked``: rules without a ``benchmark:`` directive, whose cost the stage sums cannot
    include (named, not hidden); ``stage_of``: benchmark path (relative to ``benchmark_root``) ->
    the stage its cost counts for (:func:`stage_costs`)."""
    paths = [Path(p) for p in inputs]
    given = {p.as_posix() for p in paths}
    missing = [p for p in expected if Path(p).as_posix() not in given]
    stems = {p.stem for p in paths if p.suffix == ".png"}
    virtual_figures = [f for f in virtual_figures if f in stems]
    named = {Path(p).as_posix() for p in (verdict, *tables.values())}
    other_tables = {p.as_posix(): p.as_posix() for p in paths
                    if p.suffix == ".csv" and p.as_posix() not in named}
    sections = [("Verdict: every number the paper reports", _verdict(verdict, given)),
                ("Completeness", _summary(paths, missing, virtual_figures)),
                ("Figures, in the order of the paper",
                 _figures(paths, missing, set(virtual_figures), banner.smoke))]
    sections += [(heading, _csv_table(path, given))
                 for heading, path in {**tables, **other_tables}.items()]
    sections += [("Open questions answered", _open_questions(assumptions, open_questions)),
                 ("Cost of each stage", _costs(benchmark_root, unbenchmarked, stage_of)),
                 ("Inputs given", "<ul>" + "".join(
                     f"<li><code>{html.escape(p.as_posix())}</code></li>" for p in paths)
                  + "</ul>")]
    body = [_banner(banner, title), _section(*sections[0]), _contents(sections),
            *(_section(h, c) for h, c in sections[1:])]
    page_title = ("SMOKE: " if banner.smoke else "") + title
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(page_title)}</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")


def _anchor(heading: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", heading.lower()).strip("-")


def _section(heading: str, content: str) -> str:
    return (f'<section id="{_anchor(heading)}"><h2>{html.escape(heading)}</h2>\n{content}'
            "</section>")


def _contents(sections: Sequence[tuple[str, str]]) -> str:
    items = "".join(f'<li><a href="#{_anchor(h)}">{html.escape(h)}</a></li>' for h, _ in sections)
    return f'<nav id="contents"><h2>Contents</h2><ol>{items}</ol></nav>'


def _banner(banner: Banner, title: str) -> str:
    smoke = ('<p class="smoke-flag">SMOKE</p><p>The smoke configuration: coarse meshes and short '
             "runs so that every rule runs in minutes. No number on this page is a study "
             "result.</p>" if banner.smoke else "")
    facts = [("configuration", f"{banner.name} ({', '.join(banner.config_files)})"),
             ("commit", banner.commit or "unknown (not a git checkout)"),
             ("date", banner.date), ("machine", banner.machine)]
    rows = "".join(f"<tr><th>{k}</th><td>{html.escape(v)}</td></tr>" for k, v in facts)
    return (f'<header class="banner{" smoke" if banner.smoke else ""}" id="banner">{smoke}'
            f"<h1>{html.escape(title)}</h1><table>{rows}</table></header>")


def _verdict(path: str, given: set[str]) -> str:
    """The reproduction table, verdict first: counts, then every row with paper, ours,
    tolerance and within (``rel_diff`` shown in percent)."""
    if Path(path).as_posix() not in given:
        return _csv_table(path, given)
    df = pd.read_csv(path, keep_default_na=False, na_values=[""])
    within = df["within"].map(lambda v: "" if pd.isna(v) else str(v).lower())
    judged = int((within != "").sum())
    counts = (f"<p><b>{int((within == 'true').sum())} of {judged}</b> judged numbers are within "
              f"their tolerance, {int((within == 'false').sum())} outside; {len(df) - judged} "
              "not judged (no project value or no tolerance; the note says why). Tolerances "
              "are in each row's unit (<code>data/paper/tolerances.csv</code>).</p>")
    shown = df.assign(rel_diff=100 * df["rel_diff"], within=within).rename(
        columns={"project": "ours", "rel_diff": "rel_diff_%"})
    return counts + _table_html(shown, path)


def _csv_table(path: str, given: set[str]) -> str:
    if Path(path).as_posix() in given:
        return _table_html(pd.read_csv(path, keep_default_na=False, na_values=[""]), path)
    return f'<p class="missing">missing: <code>{html.escape(path)}</code> was not given</p>'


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
                     + ". Table rows whose source or note says virtual are yellow.</p>")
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
        cells = "".join(_td(c, v) for c, v in row.items())
        rows.append(f'<tr class="virtual">{cells}</tr>' if flag else f"<tr>{cells}</tr>")
    caption = f"<p><code>{html.escape(path)}</code>, {len(df)} rows</p>" if path else ""
    badge = (f"<p>{VIRTUAL_BADGE} {int(flags.sum())} rows built on virtual data (yellow: their "
             "source or note says virtual)</p>" if flags.any() else "")
    return f"{caption}{badge}<table><tr>{head}</tr>{''.join(rows)}</table>"


def _td(column, value) -> str:
    """One cell; a ``within`` verdict is coloured (green true, red false)."""
    text = _cell(value)
    if column == "within" and text in ("true", "false"):
        return f'<td class="within-{text}">{text}</td>'
    return f"<td>{html.escape(text)}</td>"


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def _figures(paths: Sequence[Path], missing: Sequence[str], virtual: set[str],
             smoke: bool) -> str:
    """Every figure given, the paper's (:data:`FIGURES` order) first, then the project's; a
    paper figure that was expected but not given is named in its place."""
    pngs = {p.stem: p for p in paths if p.suffix == ".png"}
    absent = {Path(m).stem for m in missing if m.endswith(".png")}
    order = [s for s in FIGURES if s in pngs or s in absent] + sorted(set(pngs) - set(FIGURES))
    return "".join(_figure(pngs[s], s in virtual, smoke) if s in pngs else
                   f'<figure id="{html.escape(s)}"><h3>{html.escape(FIGURES[s].title)}</h3>'
                   f'<p class="missing">missing: not produced by this configuration</p></figure>'
                   for s in order)


def _figure(path: Path, virtual: bool, smoke: bool) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    caption = FIGURES.get(path.stem)
    title = caption.title if caption else path.stem
    text = (f"<p><b>Shows:</b> {html.escape(caption.ours)}</p>"
            f"<p><b>The paper:</b> {html.escape(caption.paper)}</p>" if caption else
            '<p class="missing">no caption recorded (cordsim.reporting.plots.captions.FIGURES)</p>')
    flags = (f" {VIRTUAL_BADGE}" if virtual else "") + (
        ' <span class="missing">SMOKE configuration: not a study result</span>' if smoke else "")
    pdf = path.with_suffix(".pdf").as_posix()
    return (f'<figure id="{html.escape(path.stem)}"><h3>{html.escape(title)}</h3>'
            f'<img alt="{html.escape(title)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{text}<p><code>{html.escape(path.as_posix())}</code> (PDF: "
            f"<code>{html.escape(pdf)}</code>){flags}</p></figcaption></figure>")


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
