"""The stub `_native.pyi` is what the generator makes of the bindings, and
it matches the compiled module (mypy.stubtest)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REGENERATE = "cargo run -p balance-py --features stub-gen --bin stub_gen"


def test_committed_stub_is_what_the_generator_writes():
    if shutil.which("cargo") is None or not (ROOT / "crates/balance-py/Cargo.toml").exists():
        pytest.skip("needs cargo and the repository (not an installed package)")
    if sys.version_info < (3, 10):
        pytest.skip("the stub generator (pyo3-stub-gen) needs Python 3.10 or newer")
    proc = subprocess.run(
        ["cargo", "run", "--quiet", "-p", "balance-py", "--features", "stub-gen", "--bin", "stub_gen", "--", "--check"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=os.environ.copy(),
    )
    assert proc.returncode == 0, (
        f"python/humanoid_balance/_native.pyi is not what the bindings generate; run `{REGENERATE}`.\n"
        + proc.stderr[-3000:]
    )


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
