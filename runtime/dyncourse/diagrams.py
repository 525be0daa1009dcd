"""Free-body and frame diagrams the notebooks draw: the heavy top, the rotating table, the bead on a hoop,
the propeller's frames and the mass-spring-damper.

Each draws on a matplotlib ``Axes`` (a new figure when none is given) and returns it.  Pictures only: no
function here computes anything a check grades.  matplotlib is imported when a diagram is drawn, so that
importing the runtime stays cheap.
"""

from __future__ import annotations

__all__ = ["hoop_free_body_diagram", "mass_spring_damper_diagram", "propeller_frames_diagram",
           "rotating_table_free_body_diagram", "top_free_body_diagram"]


def top_free_body_diagram(ax=None, *, theta=0.5235987755982988, lever=1.0):
    """Draw the free-body diagram of a heavy symmetric top on a fixed pivot, seen side on.

    The view is the vertical plane that holds the symmetry axis: the upward vertical ``n3`` points up, the
    axis leans to the right at ``theta`` from it, the centre of mass ``G`` sits at ``lever`` up the axis.
    Drawn: the pivot ``O``, the axis and the disc, the weight ``-m g n3`` at ``G``, the pivot's reaction at
    ``O`` (its direction is unknown, so it is drawn as a generic arrow), the tilt ``theta``, the unit vectors
    ``e2`` and ``e3`` of the frame that follows the axis, and ``e1`` (along the line of nodes, into the page),
    the direction of the moment ``m g l sin(theta) e1`` of the weight about ``O``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is made when omitted.
    theta : float, optional
        Tilt of the axis from the upward vertical, radians, in (0, pi/2]. Default 30 degrees.
    lever : float, optional
        Distance ``l`` from the pivot to the centre of mass, in drawing units (> 0).

    Returns
    -------
    ax : matplotlib.axes.Axes
        The axes drawn on.
    geometry : dict
        Points and vectors of the drawing in its plane, as ``(horizontal, vertical)`` arrays: ``"O"``,
        ``"G"``, ``"weight"`` (the weight's arrow, from ``G``), ``"e2"``, ``"e3"``, and ``"e1_into_page"``
        (True: ``e1 = e2 x e3`` points into the page in this view).
    """
    import math

    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Arc, Polygon

    if not 0.0 < theta <= math.pi / 2:
        raise ValueError(f"theta must lie in (0, pi/2], got {theta!r}")
    if not lever > 0.0:
        raise ValueError(f"lever must be positive, got {lever!r}")
    if ax is None:
        _, ax = plt.subplots(figsize=(5.2, 5.2))
    s, c = math.sin(theta), math.cos(theta)
    O = np.zeros(2)
    e3 = np.array([s, c])              # along the symmetry axis
    e2 = np.array([-c, s])             # in the vertical plane, perpendicular to the axis: n3 = s e2 + c e3
    G = O + lever * e3
    L = lever

    # Pivot on a hatched support, the vertical, the axis, the disc (seen edge on) and the centre of mass.
    ax.add_patch(Polygon([[0.0, 0.0], [-0.12 * L, -0.18 * L], [0.12 * L, -0.18 * L]], closed=True,
                         facecolor="0.85", edgecolor="k", lw=1))
    ax.plot([-0.25 * L, 0.25 * L], [-0.18 * L, -0.18 * L], color="k", lw=1.5)
    ax.plot([0.0, 0.0], [0.0, 1.55 * L], color="0.5", ls="--", lw=1)
    ax.annotate(r"$\hat n_3$ (up)", xy=(0.0, 1.55 * L), xytext=(0.03 * L, 1.5 * L), fontsize=10, color="0.3")
    tip = O + 1.45 * L * e3
    ax.plot([O[0], tip[0]], [O[1], tip[1]], color="k", lw=2.5)
    half = 0.45 * L
    ax.plot([G[0] - half * e2[0], G[0] + half * e2[0]], [G[1] - half * e2[1], G[1] + half * e2[1]],
            color="C0", lw=7, solid_capstyle="butt", alpha=0.8)
    ax.plot(*G, "ko", ms=6, zorder=5)
    ax.annotate("G", xy=G, xytext=G + 0.08 * L * np.array([1.0, -0.6]), fontsize=12)
    ax.annotate("O", xy=O, xytext=O + np.array([-0.14 * L, 0.02 * L]), fontsize=12)
    mid = 0.5 * L * e3 + 0.06 * L * np.array([c, -s])
    ax.annotate(r"$l$", xy=mid, fontsize=12)

    # The tilt theta between the vertical and the axis.
    ax.add_patch(Arc((0.0, 0.0), 0.7 * L, 0.7 * L, theta1=90.0 - math.degrees(theta), theta2=90.0, color="C2"))
    lab = 0.42 * L * np.array([math.sin(theta / 2), math.cos(theta / 2)])
    ax.annotate(r"$\theta$", xy=lab, fontsize=13, color="C2", ha="center", va="center")

    # Forces: the weight at G, the pivot's reaction at O.
    weight = np.array([0.0, -0.75 * L])
    arrow = dict(arrowstyle="-|>", lw=2, mutation_scale=16)
    ax.annotate("", xy=G + weight, xytext=G, arrowprops=dict(arrow, color="C3"))
    ax.annotate(r"$-mg\,\hat n_3$", xy=G + weight, xytext=G + weight + np.array([0.06 * L, 0.0]),
                color="C3", fontsize=12, va="center")
    reaction = np.array([-0.35 * L, 0.55 * L])
    ax.annotate("", xy=O + reaction, xytext=O, arrowprops=dict(arrow, color="C4"))
    ax.annotate(r"$\vec R$ (pivot)", xy=O + reaction, xytext=O + reaction + np.array([-0.32 * L, 0.04 * L]),
                color="C4", fontsize=11)

    # The frame E that follows the axis: e3 along it, e2 across it, e1 into the page at O.
    base = tip
    for vec, name in ((e3, r"$\hat e_3$"), (e2, r"$\hat e_2$")):
        ax.annotate("", xy=base + 0.35 * L * vec, xytext=base, arrowprops=dict(arrow, lw=1.5, color="C1"))
        ax.annotate(name, xy=base + 0.4 * L * vec, fontsize=12, color="C1", ha="center", va="center")
    ax.plot(*base, marker="o", ms=13, mfc="white", mec="C1", mew=1.5, zorder=6)
    ax.plot(*base, marker="x", ms=8, mec="C1", mew=1.5, zorder=7)
    ax.annotate(r"$\hat e_1$ (into the page)", xy=base, xytext=base + np.array([0.1 * L, -0.12 * L]),
                fontsize=10, color="C1")
    ax.text(0.02, 0.02, r"moment of the weight about O: $\vec M_O = mgl\sin\theta\,\hat e_1$ (tips the axis over)",
            transform=ax.transAxes, fontsize=9)

    ax.set_aspect("equal")
    ax.set_xlim(-0.9 * L, 1.6 * L)
    ax.set_ylim(-0.35 * L, 1.9 * L)
    ax.axis("off")
    ax.set_title("Free-body diagram of the top (side view, plane of the axis)")
    return ax, {"O": O, "G": G, "weight": weight, "e2": e2, "e3": e3, "e1_into_page": True}


def _diagram_axes(ax, size):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=size)
    return ax


def _arrow(ax, start, end, color, lw=2.0, style="-|>", ls="-"):
    """An arrow from ``start`` to ``end`` in data coordinates (annotate draws it above the other artists)."""
    return ax.annotate("", xy=tuple(end), xytext=tuple(start),
                       arrowprops=dict(arrowstyle=style, lw=lw, color=color, mutation_scale=16, linestyle=ls,
                                       shrinkA=0, shrinkB=0))


def _turn_arrow(ax, centre, radius, start_deg, end_deg, color, label=None, label_at=None):
    """A curved arrow round ``centre`` (counter-clockwise from ``start_deg`` to ``end_deg``): a rate of turning."""
    import math

    from matplotlib.patches import FancyArrowPatch

    a0, a1 = math.radians(start_deg), math.radians(end_deg)
    p0 = (centre[0] + radius * math.cos(a0), centre[1] + radius * math.sin(a0))
    p1 = (centre[0] + radius * math.cos(a1), centre[1] + radius * math.sin(a1))
    bend = math.tan((a1 - a0) / 4.0)  # arc3's rad: this bend puts the curve on the circle's arc
    patch = FancyArrowPatch(p0, p1, connectionstyle=f"arc3,rad={bend:.4f}", arrowstyle="-|>", mutation_scale=15,
                            lw=1.8, color=color)
    ax.add_patch(patch)
    if label:
        ax.annotate(label, xy=label_at, fontsize=12, color=color, ha="center", va="center")
    return patch


def rotating_table_free_body_diagram(ax=None, *, angle=0.6, track=0.65):
    """Draw the free-body diagram of the mass on the turning table (top view), the guide's 6.3.

    The table turns counter-clockwise at ``Omega`` about its centre ``O``; the mass runs round the concentric
    track of radius ``r`` at ``v`` relative to the table.  Drawn: the table and the track, the turning rate,
    the mass's frame (``c1`` from the centre to the mass, ``c2`` along the track in the sense of ``Omega``), its
    velocity relative to the table, and the only horizontal force on it, the track's push ``R`` toward the
    centre.  Gravity and the table's upward push act at right angles to the page and balance.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is made when omitted.
    angle : float, optional
        Where the mass is on the track, radians from the drawing's x axis.
    track : float, optional
        Radius of the track as a fraction of the table's, in (0, 1).

    Returns
    -------
    ax : matplotlib.axes.Axes
    geometry : dict
        ``"O"``, ``"mass"``, the unit vectors ``"c1"``, ``"c2"`` and the force direction ``"R"`` as
        length-2 arrays in the plane of the drawing.
    """
    import math

    import numpy as np
    from matplotlib.patches import Circle

    if not 0.0 < track < 1.0:
        raise ValueError(f"track must lie in (0, 1), got {track!r}")
    if not math.isfinite(angle):
        raise ValueError(f"angle must be finite, got {angle!r}")
    ax = _diagram_axes(ax, (5.4, 5.0))
    O = np.zeros(2)
    c1 = np.array([math.cos(angle), math.sin(angle)])
    c2 = np.array([-c1[1], c1[0]])
    mass = track * c1
    ax.add_patch(Circle(O, 1.0, facecolor="0.93", edgecolor="0.4", lw=1.5))
    ax.add_patch(Circle(O, track, fill=False, edgecolor="0.45", lw=1.2, ls="--"))
    ax.plot(*O, "k+", ms=10, mew=1.5)
    ax.annotate("O", xy=O, xytext=(-0.12, -0.1), fontsize=12)
    ax.plot([0, mass[0]], [0, mass[1]], color="0.5", lw=1)
    ax.annotate(r"$r$", xy=0.5 * mass - 0.07 * c2, fontsize=12, color="0.3", ha="center", va="center")
    _turn_arrow(ax, O, 0.28, 200.0, 320.0, "C2", r"$\Omega$", (-0.05, -0.38))
    ax.plot(*mass, "o", ms=14, color="k", zorder=5)
    ax.annotate(r"$m$", xy=mass + 0.1 * c1 - 0.1 * c2, fontsize=12, ha="center", va="center")
    for vec, name in ((c1, r"$\hat c_1$"), (c2, r"$\hat c_2$")):
        _arrow(ax, mass, mass + 0.3 * vec, "C1", lw=1.5)
        ax.annotate(name, xy=mass + 0.38 * vec + 0.08 * c1, fontsize=12, color="C1", ha="center", va="center")
    _arrow(ax, mass - 0.1 * c1, mass - 0.1 * c1 + 0.5 * c2, "C0", lw=1.5, ls="--")
    ax.annotate(r"$v$ (relative to the table)", xy=mass - 0.1 * c1 + 0.55 * c2, fontsize=10, color="C0",
                ha="right")
    _arrow(ax, mass, mass - 0.42 * c1, "C3", lw=2.5)
    ax.annotate(r"$\vec R$ (track on mass)", xy=mass - 0.25 * c1 - 0.3 * c2, fontsize=11, color="C3")
    ax.text(0.0, -1.15, r"weight $-mg\hat k$ and the table's push $+mg\hat k$ act at right angles to the page "
            "and balance", fontsize=9, ha="center")
    ax.set_aspect("equal")
    ax.set_xlim(-1.15, 1.45)
    ax.set_ylim(-1.25, 1.15)
    ax.axis("off")
    ax.set_title("Free-body diagram: mass on the turning table (top view)")
    return ax, {"O": O, "mass": mass, "c1": c1, "c2": c2, "R": -c1}


def hoop_free_body_diagram(ax=None, *, theta=0.8):
    """Draw the free-body diagram of the bead on the spinning hoop, in the hoop's plane.

    The hoop (radius ``R``, centre ``C``) turns at ``Omega`` about its vertical diameter; the bead is at
    ``theta`` from the bottom.  Drawn: the hoop and its axis of rotation, the angle ``theta``, the tangent
    ``e_t`` (the direction of increasing ``theta``) and ``e_in`` (from the bead to ``C``), and the forces on
    the bead over the ground: its weight, the hoop's push in the hoop's plane (along ``e_in``, either sign)
    and the hoop's push at right angles to its plane (the dot-in-a-circle: the part that supplies the
    Coriolis acceleration).  No force acts along the wire: it is smooth.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is made when omitted.
    theta : float, optional
        The bead's angle from the bottom of the hoop, radians, in (0, pi/2).

    Returns
    -------
    ax : matplotlib.axes.Axes
    geometry : dict
        ``"C"``, ``"bead"``, ``"e_t"``, ``"e_in"`` and ``"weight"`` (a direction) as length-2 arrays in the
        hoop's plane (horizontal, vertical), hoop radius 1.
    """
    import math

    import numpy as np
    from matplotlib.patches import Arc, Circle

    if not 0.0 < theta < math.pi / 2:
        raise ValueError(f"theta must lie in (0, pi/2), got {theta!r}")
    ax = _diagram_axes(ax, (5.6, 5.6))
    C = np.zeros(2)
    s, c = math.sin(theta), math.cos(theta)
    bead = np.array([s, -c])
    e_t = np.array([c, s])
    e_in = -bead
    ax.add_patch(Circle(C, 1.0, fill=False, edgecolor="0.25", lw=3))
    ax.plot([0, 0], [-1.35, 1.45], color="0.45", ls="-.", lw=1.2)
    _turn_arrow(ax, np.array([0.0, 1.25]), 0.18, 200.0, 340.0, "C2", r"$\Omega$", (0.32, 1.32))
    ax.plot(*C, "k+", ms=9, mew=1.5)
    ax.annotate("C", xy=C, xytext=(-0.16, 0.04), fontsize=12)
    ax.plot([0, bead[0]], [0, bead[1]], color="0.5", lw=1)
    ax.add_patch(Arc((0.0, 0.0), 0.6, 0.6, theta1=-90.0, theta2=-90.0 + math.degrees(theta), color="C2"))
    ax.annotate(r"$\theta$", xy=0.4 * np.array([math.sin(theta / 2), -math.cos(theta / 2)]), fontsize=13,
                color="C2", ha="center", va="center")
    ax.annotate(r"$R$", xy=0.25 * bead + 0.1 * e_t, fontsize=12, color="0.3")
    ax.plot(*bead, "o", ms=13, color="k", zorder=5)
    _arrow(ax, bead, bead + 0.35 * e_t, "C1", lw=1.5)
    ax.annotate(r"$\hat e_t$", xy=bead + 0.43 * e_t, fontsize=12, color="C1", ha="center", va="center")
    _arrow(ax, bead, bead + 0.45 * e_in, "C3", lw=2.2)
    ax.annotate("$N\\,\\hat e_\\mathrm{in}$\n(hoop, in its plane)", xy=bead + 0.4 * e_in - 0.12 * e_t,
                fontsize=10, color="C3", ha="right", va="top")
    _arrow(ax, bead, bead + np.array([0.0, -0.55]), "C3", lw=2.2)
    ax.annotate(r"$m\vec g$", xy=bead + np.array([0.06, -0.5]), fontsize=12, color="C3")
    out = bead + np.array([0.3, 0.05])
    ax.plot(*out, marker="o", ms=14, mfc="white", mec="C3", mew=1.8, zorder=6)
    ax.plot(*out, marker=".", ms=6, color="C3", zorder=7)
    ax.annotate(r"$N_\perp$ (hoop, out of its plane)", xy=out, xytext=out + np.array([0.14, -0.03]),
                fontsize=10, color="C3", va="center")
    ax.text(0.0, -1.55, "smooth wire: no force along $\\hat e_t$", fontsize=9, ha="center")
    ax.set_aspect("equal")
    ax.set_xlim(-1.25, 1.9)
    ax.set_ylim(-1.65, 1.55)
    ax.axis("off")
    ax.set_title("Free-body diagram: bead on the spinning hoop")
    return ax, {"C": C, "bead": bead, "e_t": e_t, "e_in": e_in, "weight": np.array([0.0, -1.0])}


def propeller_frames_diagram(ax=None):
    """Draw the chain of frames of a propeller on a plane (side view): ground, fuselage, propeller.

    Drawn: the ground frame ``O1``; the fuselage (frame ``O2``) with its reference point ``O``, its velocity
    ``v_O`` and its angular velocity ``omega_plane``; the hub, fixed in the fuselage at ``r_hub`` from ``O``;
    the propeller (frame ``O3``) turning at ``omega_prop`` relative to the fuselage about its axis; and a tip,
    fixed in the propeller at ``r_tip`` from the hub.  It is a kinematic diagram (the vectors the exercises
    take), not a list of forces.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is made when omitted.

    Returns
    -------
    ax : matplotlib.axes.Axes
    geometry : dict
        ``"O"``, ``"hub"``, ``"tip"``, ``"r_hub"``, ``"r_tip"`` as length-2 arrays in the drawing's plane.
    """
    import numpy as np
    from matplotlib.patches import Ellipse, Polygon

    ax = _diagram_axes(ax, (9.0, 3.8))
    O = np.array([0.0, 0.0])
    hub = np.array([2.6, 0.1])
    tip = hub + np.array([0.0, 1.2])
    body = [[-2.6, 0.25], [-1.8, 0.5], [1.8, 0.45], [2.5, 0.25], [2.5, -0.1], [1.8, -0.35], [-2.0, -0.3],
            [-2.7, 0.0]]
    ax.add_patch(Polygon(body, closed=True, facecolor="0.9", edgecolor="0.35", lw=1.5))
    ax.add_patch(Polygon([[-2.5, 0.25], [-2.9, 1.0], [-2.4, 1.0], [-1.9, 0.45]], closed=True, facecolor="0.9",
                         edgecolor="0.35", lw=1.2))
    ax.add_patch(Polygon([[-0.4, 0.0], [0.6, 0.0], [0.1, -0.9], [-0.2, -0.9]], closed=True, facecolor="0.85",
                         edgecolor="0.35", lw=1.2))
    ax.add_patch(Ellipse(hub + np.array([0.0, -0.0]), 0.18, 2.5, facecolor="0.65", edgecolor="0.3", lw=1))
    ax.plot(*O, "ko", ms=6, zorder=5)
    ax.annotate("O", xy=O, xytext=(-0.25, -0.25), fontsize=12)
    ax.plot(*hub, "ko", ms=6, zorder=5)
    ax.annotate("hub", xy=hub, xytext=hub + np.array([-0.55, 0.12]), fontsize=10)
    ax.plot(*tip, "o", ms=8, color="C3", zorder=5)
    ax.annotate("tip", xy=tip, xytext=tip + np.array([0.12, 0.05]), fontsize=11, color="C3")
    _arrow(ax, O, hub, "C0", lw=2)
    ax.annotate(r"$\vec r_\mathrm{hub}$ (fixed in the fuselage)", xy=(0.25, -0.2), fontsize=9, color="C0")
    _arrow(ax, hub, tip, "C3", lw=2)
    ax.annotate(r"$\vec r_\mathrm{tip}$ (fixed in the propeller)", xy=tip + np.array([0.2, -0.55]), fontsize=10,
                color="C3")
    _arrow(ax, hub + np.array([0.15, 0.0]), hub + np.array([1.3, 0.0]), "C2", lw=2, style="-|>")
    _turn_arrow(ax, hub + np.array([0.95, 0.0]), 0.16, 100.0, 260.0, "C2")
    ax.annotate(r"$\vec\omega_\mathrm{prop}$ (relative to the fuselage)", xy=hub + np.array([0.2, -0.45]),
                fontsize=10, color="C2")
    _arrow(ax, O + np.array([0.0, 0.05]), O + np.array([0.9, 0.75]), "C1", lw=2)
    ax.annotate(r"$\vec v_O$", xy=(0.95, 0.8), fontsize=12, color="C1")
    _arrow(ax, O, O + np.array([-0.6, 0.9]), "C4", lw=2)
    ax.annotate(r"$\vec\omega_\mathrm{plane}$", xy=(-1.05, 0.95), fontsize=12, color="C4")
    g0 = np.array([-3.0, -1.3])
    for d, name in ((np.array([0.5, 0.0]), "x"), (np.array([0.0, 0.5]), "z")):
        _arrow(ax, g0, g0 + d, "0.3", lw=1.2)
        ax.annotate(name, xy=g0 + 1.15 * d + np.array([0.04, -0.02]), fontsize=10, color="0.3")
    ax.annotate(r"$O_1$: the ground (inertial)", xy=g0 + np.array([0.15, -0.3]), fontsize=9, color="0.3")
    ax.text(-2.2, 0.05, r"$O_2$: fuselage", fontsize=9, color="0.3")
    ax.text(2.8, -1.1, r"$O_3$: propeller", fontsize=9, color="0.3")
    ax.set_aspect("equal")
    ax.set_xlim(-3.2, 6.0)
    ax.set_ylim(-1.75, 1.7)
    ax.axis("off")
    ax.set_title("A chain of frames: ground, fuselage, propeller (side view)")
    return ax, {"O": O, "hub": hub, "tip": tip, "r_hub": hub - O, "r_tip": tip - hub}


def mass_spring_damper_diagram(ax=None, *, base=False):
    """Draw the mass-spring-damper of chapter 07, driven by a force or through a moving base.

    A mass on a smooth floor, joined to a support by a spring ``k`` (above) and a viscous damper ``c``
    (below); ``x`` is measured from the equilibrium position.  With ``base=False`` the support is a wall and
    a force ``F(t)`` acts on the mass; with ``base=True`` the support is a base that moves as ``y(t)``, so the
    spring and the damper act on the *relative* motion ``x - y``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is made when omitted.
    base : bool, optional
        Draw the base-excited system instead of the force-driven one.

    Returns
    -------
    ax : matplotlib.axes.Axes
    geometry : dict
        ``"support"`` (x of the support's face), ``"mass"`` ((left, right) of the block), ``"spring"`` and
        ``"damper"`` (the y of each).
    """
    import numpy as np
    from matplotlib.patches import Rectangle

    ax = _diagram_axes(ax, (6.4, 2.6))
    face, left, right, ys, yd = 0.0, 3.0, 4.2, 0.75, 0.25
    if base:
        ax.add_patch(Rectangle((-0.6, -0.1), 0.6, 1.2, facecolor="0.8", edgecolor="k", lw=1.2))
        for xw in (-0.45, -0.15):
            ax.plot(xw, -0.17, "o", ms=7, mfc="white", mec="k")
        _arrow(ax, (-0.6, 1.25), (0.2, 1.25), "C2", lw=1.8)
        ax.annotate(r"$y(t) = Y\cos\omega t$ (base)", xy=(-0.6, 1.35), fontsize=11, color="C2")
    else:
        ax.add_patch(Rectangle((-0.25, -0.2), 0.25, 1.4, facecolor="0.85", edgecolor="none", hatch="///"))
        ax.plot([face, face], [-0.2, 1.2], color="k", lw=2)
    # spring: a zigzag between the support and the mass
    xs = np.linspace(0.5, 2.5, 13)
    zig = ys + 0.12 * np.array([0, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, 0])
    ax.plot(np.r_[face, xs, left], np.r_[ys, zig, ys], color="k", lw=1.5)
    ax.annotate(r"$k$", xy=(1.45, ys + 0.22), fontsize=12)
    # damper: a piston in an open cylinder
    ax.plot([face, 1.2], [yd, yd], color="k", lw=1.5)
    ax.plot([1.2, 2.0, 2.0, 1.2], [yd + 0.15, yd + 0.15, yd - 0.15, yd - 0.15], color="k", lw=1.5)
    ax.plot([1.75, 1.75], [yd - 0.11, yd + 0.11], color="k", lw=2.5)
    ax.plot([1.75, left], [yd, yd], color="k", lw=1.5)
    ax.annotate(r"$c$", xy=(1.5, yd - 0.4), fontsize=12)
    ax.add_patch(Rectangle((left, -0.1), right - left, 1.1, facecolor="C0", alpha=0.35, edgecolor="k", lw=1.5))
    ax.annotate(r"$m$", xy=(0.5 * (left + right), 0.45), fontsize=14, ha="center", va="center")
    ax.plot([-0.8, 5.6], [-0.1, -0.1], color="k", lw=1) if not base else ax.plot([-0.8, 5.6], [-0.25, -0.25],
                                                                              color="k", lw=1)
    ax.plot([left, left], [-0.45, -0.15], color="0.4", lw=1, ls=":")
    _arrow(ax, (left, -0.35), (left + 0.9, -0.35), "C1", lw=1.8)
    ax.annotate(r"$x$ (from equilibrium)", xy=(left + 0.95, -0.42), fontsize=10, color="C1")
    if not base:
        _arrow(ax, (right, 0.45), (right + 0.9, 0.45), "C3", lw=2)
        ax.annotate(r"$F(t) = F_0\cos\omega t$", xy=(right + 0.1, 0.6), fontsize=11, color="C3")
    ax.set_aspect("equal")
    ax.set_xlim(-1.0, 6.4)
    ax.set_ylim(-0.7, 1.6)
    ax.axis("off")
    ax.set_title("base excitation: spring and damper act on x - y" if base else "the mass-spring-damper")
    return ax, {"support": face, "mass": (left, right), "spring": ys, "damper": yd}
