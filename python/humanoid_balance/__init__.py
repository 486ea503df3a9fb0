"""humanoid_balance: balance control for humanoid robots.

A Python front for the Rust crates ``balance-core`` (stability analysis,
stabilizers) and ``balance-sim`` (simulators), following the chapter
"Balance Control" (sections 5.1-5.14). Arrays are numpy float64, units SI,
z up, gravity 9.81 m/s^2.
"""

from . import _native
from ._native import __version__

__all__ = ["__version__"]
