"""Package layout: version, exports, exceptions."""

import re
from pathlib import Path

import humanoid_balance as hb
from humanoid_balance import _native


def _cargo_version() -> str:
    root = Path(__file__).resolve().parents[2]
    text = (root / "Cargo.toml").read_text()
    m = re.search(r'\[workspace\.package\][^\[]*?version\s*=\s*"([^"]+)"', text, re.S)
    assert m, "workspace version not found"
    return m.group(1)


def test_version_is_the_crate_version():
    assert hb.__version__ == _cargo_version()
    assert hb.__version__ == _native.__version__


def test_all_names_exist():
    for name in hb.__all__:
        assert hasattr(hb, name), name


def test_balance_error_is_an_exception_of_the_package():
    assert issubclass(hb.BalanceError, Exception)
    assert not issubclass(hb.BalanceError, ValueError)
    assert hb.BalanceError.__module__ == "humanoid_balance"
    assert hb.BalanceError is _native.BalanceError


def test_gravity_is_the_chapters():
    assert hb.GRAVITY == 9.81


def test_py_typed_and_stubs_ship():
    pkg = Path(hb.__file__).parent
    assert (pkg / "py.typed").exists()
    assert (pkg / "_native.pyi").exists()


def test_every_public_native_object_has_a_docstring():
    for name in _native.__all__:
        obj = getattr(_native, name)
        if not isinstance(obj, type):
            continue
        assert obj.__doc__, name
        if issubclass(obj, BaseException):
            continue
        for attr in vars(obj):
            if not attr.startswith("_"):
                assert getattr(obj, attr).__doc__, f"{name}.{attr}"


def _public_names(module):
    """The names a wrapper module exports: its ``__all__``, or else its
    public attributes (the ``from ._native import X as X`` re-exports)."""
    if hasattr(module, "__all__"):
        return list(module.__all__)
    return [n for n in vars(module) if not n.startswith("_") and not isinstance(getattr(module, n), type(hb))]


def test_every_native_name_is_reachable_from_a_public_module():
    from humanoid_balance import contact, distribution, linear, optimize, sim, stability, stabilizers, wholebody

    public = set(hb.__all__)
    for m in (contact, distribution, linear, optimize, sim, stability, stabilizers, wholebody):
        names = _public_names(m)
        assert names, m.__name__
        for name in names:
            assert hasattr(m, name), f"{m.__name__}.{name}"
        public |= {getattr(m, n).__name__ if hasattr(getattr(m, n), "__name__") else n for n in names}
        public |= set(names)
    missing = sorted(set(_native.__all__) - public)
    assert not missing, missing


def test_wrapper_modules_reexport_only_native_objects():
    # A wrapper re-exports (``X as X``) and defines nothing of its own, so
    # each public name is the compiled module's object (documented there).
    from humanoid_balance import contact, distribution, linear, optimize, sim, stability, stabilizers

    for m in (contact, distribution, linear, optimize, sim, stability, stabilizers):
        for name in _public_names(m):
            obj = getattr(m, name)
            native = getattr(_native, getattr(obj, "__name__", name))
            assert native is obj or (not callable(obj) and native == obj), f"{m.__name__}.{name}"


def test_capacity_of_derived_polygons_is_a_balance_error():
    # lrwp_region_2d of a 16-gon: the Minkowski sum with the square exceeds
    # MAX_VERTICES, a capacity (domain) error, not a bad argument.
    import numpy as np

    a = np.linspace(0, 2 * np.pi, hb.MAX_VERTICES, endpoint=False) + 0.1
    big = hb.ConvexPolygon(np.c_[np.cos(a), np.sin(a)])
    try:
        hb.stability.lrwp_region_2d(big, 2.0, 7.0)
    except hb.BalanceError as e:
        assert e.kind == "capacity_exceeded"
    else:
        raise AssertionError("expected BalanceError")
