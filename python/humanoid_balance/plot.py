"""Phase-portrait helpers for the LIP / IP-on-cart models (sections 5.3, 5.4).

The numeric helpers (``lip_*``, ``*_bounds``) need only numpy; the drawing
helpers (``plot_*``, ``shade_*``, ``phase_portrait``) import matplotlib
lazily (install the ``plot`` extra: ``pip install "humanoid-balance[plot]"``)
and draw into a given ``matplotlib.axes.Axes`` (a new figure if ``ax`` is
None), returning the axes.

Coordinates are the gCoM phase plane ``(x_g, xdot_g)`` in m and m/s, as in
Figs. 5.5 and 5.9:

- the flow of the LIP (5.15): ``xdot_g' = omega^2 (x_g - x_p)``;
- the dynamic stability strip (5.2)/(5.30): ``-l_f < x_g + xdot_g/omega < l_f``,
  bounded by the lines ``xdot_g = omega (+-l_f - x_g)``;
- the constrained-control lines (5.31) of the best CoM-ZMP regulator,
  read as ``u = -k1 x_g - k2 xdot_g = +-l_f`` (the reading of (5.28) and of
  the gain formulas ``k1 = -(q1 q2 + 1)``, ``k2 = (q1 + q2)/omega``, see
  ``docs/errata.md``; the text prints the gains swapped in (5.27)/(5.31)).

The LIP formulas are those of the Rust core (through
:mod:`humanoid_balance.stability` and :mod:`humanoid_balance.stabilizers`,
broadcasting over the arrays in one call each); this module adds only the
drawing. Trajectories under a law come from
:func:`humanoid_balance.sim.lip_phase_trajectory`.

Everything takes plain numpy arrays, so it works with trajectories from the
simulator, from the stabilizers, or from anywhere else.

Example (Fig. 5.5 with data set (5.17))::

    >>> import numpy as np
    >>> from humanoid_balance import GRAVITY
    >>> omega = np.sqrt(GRAVITY / 0.279)
    >>> lo, hi = stability_strip_bounds(omega, 0.096, np.array([0.0]))
    >>> round(float(hi[0]), 4)  # xdot_g at x_g = 0 on the front boundary
    0.5693
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import stability as _st
from . import stabilizers as _sb

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ._native import ConvexPolygon

__all__ = [
    "lip_vector_field",
    "lip_flow",
    "stability_strip_bounds",
    "constrained_control_bounds",
    "plot_flow_field",
    "shade_stability_strip",
    "plot_constrained_control_lines",
    "plot_trajectories",
    "plot_polygon",
    "phase_portrait",
    "plot_run",
]

_F64 = NDArray[np.float64]


def _axes(ax: Optional["Axes"]) -> "Axes":
    if ax is not None:
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "humanoid_balance.plot needs matplotlib: pip install 'humanoid-balance[plot]'"
        ) from e
    _, new_ax = plt.subplots()
    return new_ax


def _positive(name: str, x: float) -> float:
    x = float(x)
    if not np.isfinite(x) or x <= 0.0:
        raise ValueError(f"{name}: must be finite and > 0, got {x}")
    return x


def _finite(name: str, x: ArrayLike) -> _F64:
    a = np.asarray(x, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: value is not finite")
    return a


def lip_vector_field(
    omega: float, x: ArrayLike, v: ArrayLike, *, x_p: float = 0.0
) -> Tuple[_F64, _F64]:
    """Vector field of the LIP (5.15) at gCoM states ``(x, v)`` (m, m/s)
    for a constant CoP ``x_p`` (m): returns ``(xdot, vdot) = (v,
    omega^2 (x - x_p))``, broadcast like ``x`` and ``v``."""
    omega = _positive("omega", omega)
    xa = _finite("x", x)
    va = _finite("v", v)
    x_p = float(_finite("x_p", x_p))
    xa, va = np.broadcast_arrays(xa, va)
    # (5.15) is (5.58) with the CoP as the CMP: xdd_g = omega^2 (x_g - x_p).
    return va.copy(), np.asarray(_sb.lrwp_gcom_acceleration(xa, x_p, omega), dtype=np.float64)


def lip_flow(
    omega: float, x0: float, v0: float, t: ArrayLike, *, x_p: float = 0.0
) -> Tuple[_F64, _F64]:
    """Closed-form LIP trajectory (5.16) from ``(x0, v0)`` under a constant
    CoP ``x_p``: returns ``(x_g(t), xdot_g(t))`` at times ``t`` (s)."""
    omega = _positive("omega", omega)
    x0 = float(_finite("x0", x0))
    v0 = float(_finite("v0", v0))
    x_p = float(_finite("x_p", x_p))
    ta = _finite("t", t)
    x, v = _st.lip_closed_form(x0, v0, x_p, omega, ta)
    return np.asarray(x, dtype=np.float64), np.asarray(v, dtype=np.float64)


def stability_strip_bounds(omega: float, l_f: float, x: ArrayLike) -> Tuple[_F64, _F64]:
    """Velocity bounds of the dynamic stability strip (5.2), (5.30) over
    gCoM positions ``x`` (m): ``-l_f <= x + v/omega <= l_f`` gives
    ``(v_low, v_high) = (omega (-l_f - x), omega (l_f - x))`` (m/s).
    ``l_f`` (m) is the half length of the BoS (``l_f^*`` relative to
    ``x_g^des`` in (5.30))."""
    omega = _positive("omega", omega)
    l_f = _positive("l_f", l_f)
    xa = _finite("x", x)
    lo, hi = _st.region_boundary_velocities(_st.Interval.symmetric(l_f), omega, xa)
    return np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)


def constrained_control_bounds(k1: float, k2: float, l_f: float, x: ArrayLike) -> Tuple[_F64, _F64]:
    """The constrained-control lines (5.31) of the best CoM-ZMP regulator
    over gCoM positions ``x`` (m), in the reading ``u = -k1 x - k2 v = +-l_f``
    (``k1`` dimensionless, ``k2`` in s; see the module docs): returns
    ``(v_minus, v_plus)`` with ``u = -l_f`` on the first line and ``u = +l_f``
    on the second. With poles ``(-1, q)`` (``k2 = k1/omega``) the lines are
    parallel to and inside the stability strip ("overlap"); other poles make
    them cross it ("intersect"), Fig. 5.9."""
    k1 = float(_finite("k1", k1))
    k2 = float(_finite("k2", k2))
    if k2 == 0.0:
        raise ValueError("k2: must be nonzero (the lines are vertical)")
    l_f = _positive("l_f", l_f)
    xa = _finite("x", x)
    return (l_f - k1 * xa) / k2, (-l_f - k1 * xa) / k2


def plot_flow_field(
    ax: Optional["Axes"] = None,
    *,
    omega: float,
    x_lim: Tuple[float, float],
    v_lim: Tuple[float, float],
    x_p: float = 0.0,
    n: int = 21,
    kind: str = "stream",
    **kwargs: Any,
) -> "Axes":
    """Draws the LIP flow (5.15) for a constant CoP ``x_p`` over the window
    ``x_lim`` x ``v_lim``: ``kind="stream"`` (streamlines) or ``"quiver"``
    (arrows). Extra keyword arguments go to matplotlib."""
    if kind not in ("stream", "quiver"):
        raise ValueError(f"kind: expected 'stream' or 'quiver', got {kind!r}")
    ax = _axes(ax)
    xs = np.linspace(x_lim[0], x_lim[1], n)
    vs = np.linspace(v_lim[0], v_lim[1], n)
    X, V = np.meshgrid(xs, vs)
    dX, dV = lip_vector_field(omega, X, V, x_p=x_p)
    kwargs.setdefault("color", "0.6")
    if kind == "stream":
        kwargs.setdefault("linewidth", 0.7)
        kwargs.setdefault("density", 1.0)
        ax.streamplot(X, V, dX, dV, **kwargs)
    else:
        ax.quiver(X, V, dX, dV, angles="xy", **kwargs)
    ax.set_xlim(*x_lim)
    ax.set_ylim(*v_lim)
    ax.set_xlabel(r"$x_g$ [m]")
    ax.set_ylabel(r"$\dot x_g$ [m/s]")
    return ax


def shade_stability_strip(
    ax: Optional["Axes"] = None,
    *,
    omega: float,
    l_f: float,
    x_lim: Tuple[float, float],
    color: str = "lightblue",
    alpha: float = 0.5,
    label: Optional[str] = "dynamic stability region (5.2)",
    **kwargs: Any,
) -> "Axes":
    """Shades the dynamic stability strip (5.2) ``|x_g + xdot_g/omega| <=
    l_f`` over ``x_lim`` and draws its boundary lines (Fig. 5.5)."""
    ax = _axes(ax)
    xs = np.linspace(x_lim[0], x_lim[1], 200)
    lo, hi = stability_strip_bounds(omega, l_f, xs)
    ax.fill_between(xs, lo, hi, color=color, alpha=alpha, label=label, linewidth=0, **kwargs)
    ax.plot(xs, lo, color=color, linewidth=1.0)
    ax.plot(xs, hi, color=color, linewidth=1.0)
    return ax


def plot_constrained_control_lines(
    ax: Optional["Axes"] = None,
    *,
    k1: float,
    k2: float,
    l_f: float,
    x_lim: Tuple[float, float],
    color: str = "tab:red",
    linestyle: str = "--",
    label: Optional[str] = "constrained control (5.31)",
    **kwargs: Any,
) -> "Axes":
    """Draws the two constrained-control lines (5.31), ``u = +-l_f``, of the
    best CoM-ZMP regulator with gains ``k1``, ``k2`` (Fig. 5.9)."""
    ax = _axes(ax)
    xs = np.linspace(x_lim[0], x_lim[1], 2)
    a, b = constrained_control_bounds(k1, k2, l_f, xs)
    ax.plot(xs, a, color=color, linestyle=linestyle, label=label, **kwargs)
    ax.plot(xs, b, color=color, linestyle=linestyle, **kwargs)
    return ax


def plot_trajectories(
    ax: Optional["Axes"] = None,
    trajectories: Iterable[Union[ArrayLike, Tuple[ArrayLike, ArrayLike]]] = (),
    *,
    mark_start: bool = True,
    **kwargs: Any,
) -> "Axes":
    """Draws phase-plane trajectories, each an ``(N, 2)`` array of rows
    ``(x_g, xdot_g)`` or a pair ``(x_g, xdot_g)`` of length-``N`` arrays;
    the start is marked with a dot."""
    ax = _axes(ax)
    kwargs.setdefault("linewidth", 1.2)
    for k, traj in enumerate(trajectories):
        if isinstance(traj, tuple) and len(traj) == 2:
            x = _finite(f"trajectories[{k}][0]", traj[0]).ravel()
            v = _finite(f"trajectories[{k}][1]", traj[1]).ravel()
            if x.shape != v.shape:
                raise ValueError(
                    f"trajectories[{k}]: x and v lengths differ ({x.size} vs {v.size})"
                )
        else:
            a = _finite(f"trajectories[{k}]", traj)
            if a.ndim != 2 or a.shape[1] != 2:
                raise ValueError(f"trajectories[{k}]: expected shape (N, 2), got {a.shape}")
            x, v = a[:, 0], a[:, 1]
        (line,) = ax.plot(x, v, **kwargs)
        if mark_start and x.size:
            ax.plot(x[:1], v[:1], "o", color=line.get_color(), markersize=3)
    return ax


def plot_polygon(
    ax: Optional["Axes"] = None,
    polygon: Union["ConvexPolygon", ArrayLike, None] = None,
    *,
    fill: bool = False,
    **kwargs: Any,
) -> "Axes":
    """Draws a polygon in the ground plane (e.g. a BoS, a stability or
    capture region): a :class:`~humanoid_balance.ConvexPolygon` or an
    ``(n, 2)`` vertex array. ``fill=True`` fills it."""
    if polygon is None:
        raise ValueError("polygon: required")
    verts: Any = getattr(polygon, "vertices", polygon)
    v = _finite("polygon", verts)
    if v.ndim != 2 or v.shape[1] != 2:
        raise ValueError(f"polygon: expected shape (n, 2), got {v.shape}")
    ax = _axes(ax)
    closed = np.vstack([v, v[:1]])
    if fill:
        ax.fill(closed[:, 0], closed[:, 1], **kwargs)
    else:
        ax.plot(closed[:, 0], closed[:, 1], **kwargs)
    ax.set_aspect("equal", adjustable="datalim")
    return ax


def phase_portrait(
    omega: float,
    l_f: float,
    *,
    x_p: float = 0.0,
    gains: Optional[Tuple[float, float]] = None,
    trajectories: Sequence[Union[ArrayLike, Tuple[ArrayLike, ArrayLike]]] = (),
    x_lim: Optional[Tuple[float, float]] = None,
    v_lim: Optional[Tuple[float, float]] = None,
    ax: Optional["Axes"] = None,
) -> "Axes":
    """A gCoM phase portrait like Figs. 5.5 and 5.9: the LIP flow for CoP
    ``x_p``, the stability strip (5.2) shaded, optionally the
    constrained-control lines (5.31) for ``gains = (k1, k2)``, and the given
    trajectories. The window defaults to ``2 l_f`` by ``2 omega l_f``."""
    omega = _positive("omega", omega)
    l_f = _positive("l_f", l_f)
    x_lim = x_lim if x_lim is not None else (-2.0 * l_f, 2.0 * l_f)
    v_lim = v_lim if v_lim is not None else (-2.0 * omega * l_f, 2.0 * omega * l_f)
    ax = _axes(ax)
    plot_flow_field(ax, omega=omega, x_lim=x_lim, v_lim=v_lim, x_p=x_p)
    shade_stability_strip(ax, omega=omega, l_f=l_f, x_lim=x_lim)
    if gains is not None:
        plot_constrained_control_lines(ax, k1=gains[0], k2=gains[1], l_f=l_f, x_lim=x_lim)
    plot_trajectories(ax, trajectories)
    ax.set_xlim(*x_lim)
    ax.set_ylim(*v_lim)
    return ax


def plot_run(
    result: Any,
    *,
    axis: int = 0,
    bos: Optional[Tuple[float, float]] = None,
    ax: Optional["Axes"] = None,
) -> "Axes":
    """Time plot of a simulator run (a :class:`humanoid_balance.sim.RunResult`
    or its ``log`` dict): the gCoM, the xCoM (5.12), the commanded and the
    actual CoP along ``axis`` (0: ``x``, 1: ``y``), and the BoS limits
    ``bos = (min, max)`` as dashed lines if given."""
    log = getattr(result, "log", result)
    if axis not in (0, 1):
        raise ValueError(f"axis: expected 0 or 1, got {axis!r}")
    t = _finite("log['t']", log["t"])
    ax = _axes(ax)
    ax.plot(t, log["com"][:, axis], label="gCoM")
    ax.plot(t, log["xcom"][:, axis], label="xCoM (5.12)")
    ax.plot(t, log["cop_cmd"][:, axis], label="CoP command", linestyle=":")
    ax.plot(t, log["cop"][:, axis], label="CoP")
    if bos is not None:
        for b in bos:
            ax.axhline(float(b), color="0.5", linestyle="--", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(("x" if axis == 0 else "y") + " [m]")
    ax.legend(loc="best", fontsize="small")
    return ax
