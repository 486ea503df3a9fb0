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
    import humanoid_balance

    from pathlib import Path

    pkg = Path(humanoid_balance.__file__).parent
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-error-summary", str(pkg)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
