"""The docstring examples of every module of the imported ``wmds`` package run as tests.

``python -m pytest`` from the repository root tests whatever ``import wmds`` finds (in CI the
non-editable install), so the modules are found by walking the imported package, not ``src/``.
One test per module; a module without examples passes (and still proves that it imports).
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import wmds

# Modules that must not be imported by a test: ``python -m wmds`` runs the CLI on import.
NOT_IMPORTED = {"wmds.__main__"}
OPTIONFLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE

_walk_errors: list[str] = []


def _on_error(name: str) -> None:  # walk_packages swallows a package's ImportError otherwise
    _walk_errors.append(name)


def _module_names() -> list[str]:
    names = ["wmds"]
    for info in pkgutil.walk_packages(wmds.__path__, prefix="wmds.", onerror=_on_error):
        if info.name in NOT_IMPORTED or info.name.rpartition(".")[2] == "__main__":
            continue
        names.append(info.name)
    return sorted(names)


MODULES = _module_names()


def test_walk_found_the_package():
    assert not _walk_errors, f"packages that failed to import while walking wmds: {_walk_errors}"
    assert len(MODULES) > 20 and "wmds.cli" in MODULES and "wmds.tyre._magic" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=OPTIONFLAGS, verbose=False)
    report: list[str] = []
    for test in sorted(finder.find(module, name), key=lambda t: t.name):
        runner.run(test, out=report.append)
    assert runner.failures == 0, (
        f"{runner.failures} of {runner.tries} docstring example(s) of {name} failed "
        f"({module.__file__}):\n" + "".join(report)
    )
