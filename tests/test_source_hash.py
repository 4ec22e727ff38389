"""The workflow's rerun key (cordsim.source_hash) follows what the code does: an edit to the
code changes it, a comment, a docstring or a reflowed line does not (issue: a comment in
analysis/_checks.py reran every simulation)."""

from pathlib import Path

import pytest

import cordsim

MODULE = '''"""A module docstring."""
import math


def area(r):
    """The area of a circle."""
    return math.pi * r**2  # pi r^2
'''


@pytest.fixture
def package(tmp_path, monkeypatch):
    (tmp_path / "shapes").mkdir()
    monkeypatch.setattr(cordsim, "_PACKAGE", tmp_path)
    return tmp_path / "shapes" / "circle.py"


def _hash_of(module: Path, text: str) -> str:
    module.write_text(text)
    return cordsim.source_hash("shapes")


def test_comments_docstrings_and_layout_leave_the_hash_unchanged(package):
    base = _hash_of(package, MODULE)
    assert _hash_of(package, MODULE.replace("# pi r^2", "# the disc")) == base
    assert _hash_of(package, MODULE.replace("The area of a circle.", "Disc area, m^2.")) == base
    assert _hash_of(package, MODULE.replace('"""A module docstring."""\n', "")) == base
    assert _hash_of(package, MODULE.replace("math.pi * r**2", "math.pi * (\n        r**2)")) == base


def test_a_code_change_changes_the_hash(package):
    base = _hash_of(package, MODULE)
    assert _hash_of(package, MODULE.replace("r**2", "r**3")) != base
    assert _hash_of(package, MODULE.replace("def area", "def disc_area")) != base
    assert _hash_of(package, MODULE + "\nUNIT = 'm'\n") != base


def test_a_string_that_is_not_a_docstring_is_code(package):
    base = _hash_of(package, MODULE)
    assert _hash_of(package, MODULE.replace("    return", "    'kept'\n    return")) != base


def test_a_file_moved_to_another_name_changes_the_hash(package):
    base = _hash_of(package, MODULE)
    package.rename(package.with_name("disc.py"))
    assert cordsim.source_hash("shapes") != base


def test_a_syntax_error_names_the_file(package):
    with pytest.raises(SyntaxError, match="circle.py"):
        _hash_of(package, "def broken(:\n")


def test_a_figure_rule_hashes_its_module_and_the_plotting_helpers_it_imports():
    from cordsim.reporting.plots import sources
    assert sources("impact") == ("reporting/plots/impact.py", "reporting/plots/common.py")
    assert sources("setup") == ("reporting/plots/setup.py",)
