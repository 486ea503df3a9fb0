"""The stubs `_native.pyi` match the compiled module (mypy.stubtest)."""

import subprocess
import sys

import pytest


def test_stubtest_native_module():
    pytest.importorskip("mypy")
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "humanoid_balance._native", "--concise"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_pure_python_modules_type_check():
    pytest.importorskip("mypy")
    # `-p` finds the installed (or editable) package through its py.typed.
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--no-error-summary", "-p", "humanoid_balance"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
