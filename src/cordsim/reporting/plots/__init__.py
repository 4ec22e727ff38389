"""Figures of the study, one module per group of paper figures (matplotlib, Agg backend).

Plot functions take loaded data (curves, xarray Datasets) and return a ``Figure``; the workflow
saves it with :func:`cordsim.io.save_figure`. A figure built on virtual data says so in its title.
"""

import ast
from pathlib import Path

_HERE = Path(__file__).parent


def sources(name: str) -> tuple[str, ...]:
    """The package parts (for :func:`cordsim.source_hash`) that draw the figures of module
    ``name``: the module and the plotting modules it imports, so an edit of a shared helper
    redraws the figures that use it."""
    tree = ast.parse((_HERE / f"{name}.py").read_text())
    shared = {node.module.rsplit(".", 1)[1] for node in ast.walk(tree)
              if isinstance(node, ast.ImportFrom)
              and (node.module or "").startswith("cordsim.reporting.plots.")}
    return (f"reporting/plots/{name}.py",
            *sorted(f"reporting/plots/{m}.py" for m in shared - {name}))
