"""The examples in the docstrings run."""

import doctest

import pytest

import humanoid_balance
from humanoid_balance import _native, contact, distribution, linear, plot, sim, stability, stabilizers, wholebody


@pytest.mark.parametrize("module", [humanoid_balance, contact, distribution, linear, plot, sim, stability, stabilizers, wholebody])
def test_module_doctests(module):
    result = doctest.testmod(module, extraglobs={"ConvexPolygon": humanoid_balance.ConvexPolygon})
    assert result.failed == 0


def test_native_class_docstring_examples():
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner()
    tests = finder.find(_native.ConvexPolygon, "ConvexPolygon", globs={"ConvexPolygon": _native.ConvexPolygon})
    assert sum(len(t.examples) for t in tests) > 0
    for t in tests:
        runner.run(t)
    assert runner.failures == 0
