"""Bifurcation diagrams of a compiled vehicle model: amplitude of the hunting motion vs speed.

Three ways, all returning a :class:`BifurcationDiagram`:

* ``"sweep"``: constant-speed runs with several disturbances per speed
  (:func:`railhunt.stability.sweep.constant_speed_sweep`); every settled attractor found is a
  stable branch point, coexisting cycles (seed 000's "large ring" and "small ring") become
  separate branches, largest first (:func:`railhunt.stability.sweep.attractor_branches`). A run
  that has not settled by the end of ``duration`` is extended, one ``duration`` at a time, up to
  ``max_duration``; one still growing or decaying then is ``transient`` and no branch point.
  A ``toward-cycle:S`` disturbance starts between the equilibrium and the stable cycle, where
  attractors lie that no offset reaches;
  Derailed runs are listed, never counted as hunting; V_n and its status and warnings come from
  :func:`railhunt.stability.sweep.sweep_verdict`;
* ``"ramp"``: one speed-reducing run; its cycle envelope is drawn from the start speed down to
  V_n only (below V_n the ramp's envelope is the lag of a dying motion, not a branch);
* ``"continuation"``: the periodic-orbit branch by shooting, stable and unstable parts with
  Floquet multipliers (:func:`railhunt.stability.cycle_continuation.continuation_critical_speed`);
* ``"bisection"``: the unstable (saddle) cycle between the equilibrium and the stable cycle at
  each speed, by bisection of the start offset and edge tracking, no monodromy matrix
  (:func:`railhunt.stability.edge_tracking.saddle_branch`); the sweep adds the same branch with
  ``unstable_branch=True``;
* ``"follow"``: the stable cycle that one disturbance reaches at one speed (``follow_from``),
  followed down and up the speed grid by constant-speed runs from each speed's end state
  (:func:`railhunt.stability.edge_tracking.follow_cycle`): the branch of *that* cycle, with
  the speed where it is lost (decays, jumps to another attractor), no monodromy matrix (so
  with dry friction too). V_n is the lowest speed of the followed cycle, bracketed by the
  speed where it was lost.

The linear critical speed (Hopf point of the equilibrium) is added from
:func:`railhunt.stability.linear.linear_critical_speed`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .settings import ContinuationSettings, RampSettings, with_changes
from .sweep import NO_CYCLE, _dist_key, carrying_bodies

__all__ = ["BifurcationDiagram", "bifurcation_diagram", "sweep_diagram", "BIFURCATION_METHODS",
           "OBSERVED_LARGEST", "body_amplitudes", "parse_disturbance", "disturbance_keys",
           "check_disturbances", "follow_start", "TOWARD_CYCLE", "NO_CYCLE"]

BIFURCATION_METHODS = ("sweep", "ramp", "continuation", "bisection", "follow")
OBSERVED_LARGEST = "largest wheelset y"


@dataclass
class BifurcationDiagram:
    """Branches of the hunting motion against speed.

    Attributes
    ----------
    branches : list of dict
        Each with ``label``, ``speed_m_s`` (list), ``amplitude_m`` (list: half peak-to-peak of the
        observed lateral displacement), ``stable`` (list of bool), optionally ``mean_m``,
        ``period_s``, ``carried_by`` (bodies whose lateral amplitude exceeds 20 % of the largest).
    linear_critical_speed : float [m/s]
    nonlinear_critical_speed : float [m/s]
        V_n (NaN when the method gives only a bound or nothing); ``"follow"``: the lowest speed
        of the followed cycle (other cycles may live lower).
    method : str
    observed : str
        Name of the observed state: a wheelset's ``y``, or ``OBSERVED_LARGEST`` (sweep and
        continuation of a vehicle with several wheelsets: per point, the wheelset that moves
        most).
    data : object
        The underlying result (sweep Dataset, ramp result, orbit branch, or the pair of
        :class:`railhunt.stability.edge_tracking.FollowedCycle` down and up, the second None
        when not followed up).
    status : str
        ``"ok"``, ``"bound"`` (V_n only bounded from above: ``bound``), ``"no-hunting"``, or
        the method's own status (``"no fold found (...)"``, ``"interrupted"``, ...).
    warnings : list of str
        What a reader must know about the result (derailed and transient runs, bounds).
    bound : float [m/s]
        Upper bound on V_n when ``status`` is ``"bound"`` (NaN otherwise).
    extra : dict
        Further JSON keys (a sweep: ``derailed_cases``, ``transient_cases``,
        ``nonlinear_critical_speed_bracket_m_s``).
    """

    branches: list
    linear_critical_speed: float
    nonlinear_critical_speed: float
    method: str
    observed: str
    data: object = field(default=None, repr=False)
    status: str = "ok"
    warnings: list = field(default_factory=list)
    bound: float = float("nan")
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """Plain dict following the CLI contract's ``bifurcation`` keys."""
        speeds = sorted({v for b in self.branches for v in b["speed_m_s"]})
        out = {
            "method": self.method,
            "observed": self.observed,
            "speed_m_s": speeds,
            "branches": self.branches,
            "nonlinear_critical_speed_m_s": self.nonlinear_critical_speed,
            "linear_critical_speed_m_s": self.linear_critical_speed,
            "status": self.status,
            "warnings": list(self.warnings),
        }
        if np.isfinite(self.bound):
            out["nonlinear_critical_speed_upper_bound_m_s"] = self.bound
        out.update(self.extra)
        return out

    def to_dataset(self):
        """The branches as an :class:`xarray.Dataset` (dimension ``point``, variable ``branch``)."""
        import xarray as xr

        rows = [(k, v, a, s) for k, b in enumerate(self.branches)
                for v, a, s in zip(b["speed_m_s"], b["amplitude_m"], b["stable"])]
        k, v, a, s = (np.array(c) for c in zip(*rows)) if rows else (np.zeros(0),) * 4
        return xr.Dataset(
            {"branch": ("point", k.astype(int)), "speed": ("point", v, {"units": "m/s"}),
             "amplitude": ("point", a, {"units": "m"}), "stable": ("point", s.astype(bool))},
            attrs={"method": self.method, "observed": self.observed,
                   "linear_critical_speed_m_s": float(self.linear_critical_speed),
                   "nonlinear_critical_speed_m_s": float(self.nonlinear_critical_speed),
                   "status": self.status, "warnings": list(self.warnings),
                   "nonlinear_critical_speed_upper_bound_m_s": float(self.bound),
                   "labels": [b["label"] for b in self.branches]},
        )


def sweep_diagram(ds, linear_critical_speed: float, observed: str) -> BifurcationDiagram:
    """Bifurcation diagram from a constant-speed sweep Dataset (every settled attractor a stable
    branch point; V_n, status and warnings from :func:`railhunt.stability.sweep.sweep_verdict`).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`railhunt.stability.sweep.constant_speed_sweep` (or the same variables
        rebuilt from a case store).
    linear_critical_speed : float [m/s]
        Marked on the diagram; a lowest cycle above it gives V_n only as a bound.
    observed : str
        Name of the observed state.
    """
    from .sweep import attractor_branches, sweep_verdict

    raw = attractor_branches(ds)
    branches = [{"label": f"attractor {k + 1}" if len(raw) > 1 else "hunting cycle",
                 "speed_m_s": b["speed_m_s"], "amplitude_m": [0.5 * a for a in b["peak_to_peak_m"]],
                 "mean_m": b["mean_m"], "regime": b["regime"], "carried_by": b["carried_by"],
                 "stable": [True] * len(b["speed_m_s"])}
                for k, b in enumerate(raw)]
    vd = sweep_verdict(ds, linear_critical_speed, branches=raw)
    extra = {"derailed_cases": vd.derailed, "transient_cases": vd.transient,
             "not_run_cases": vd.not_run,
             "nonlinear_critical_speed_bracket_m_s": list(vd.bracket) if vd.bracket else None}
    return BifurcationDiagram(branches, linear_critical_speed, vd.speed, "sweep", observed, ds,
                              vd.status, vd.warnings, vd.bound, extra)


def lateral_bodies(layout) -> list:
    """Names of the bodies that have a lateral coordinate (``body.y`` states), in state order."""
    return [name[:-2] for name in layout.names if name.endswith(".y")]


def body_amplitudes(layout, amplitude) -> dict:
    """Largest lateral amplitude of each body [m] from per-state amplitudes.

    Parameters
    ----------
    layout : railhunt.model.state.StateLayout
        Named states (``body.y`` entries are used).
    amplitude : array_like [state units]
        Amplitude of each state.
    """
    return {b: float(amplitude[layout.index(f"{b}.y")]) for b in lateral_bodies(layout)}


def parse_disturbance(item):
    """One disturbance of a constant-speed sweep (seed 002's three kinds).

    Parameters
    ----------
    item : float or str
        * a number [m] or a length string (``"8mm"``): initial lateral offset of the leading
          wheelset;
        * an irregularity in the ``--irregularity`` form, e.g. ``"half-sine:6mm:20m@50m"``
          (seed 002's 6 mm / 20 m half-sine), met on the run's route
          (:func:`railhunt.track.parse_irregularity`);
        * ``"transition"``: run from the start of the track case's route (tangent lead-in,
          transition, curve), centred on the tangent;
        * ``"toward-cycle:S"`` (``S`` a fraction, 0 < S < 1; ``"toward-cycle"``: 0.5): start
          the fraction ``S`` of the way from the equilibrium to a state on the stable hunting
          cycle at the run's speed (:func:`railhunt.stability.edge_tracking.segment_start`),
          which reaches attractors between the two that no offset about the rest state reaches
          (seed 000's small ring); on the steady track case only.

    Returns
    -------
    (kind, value)
        ``("offset", float [m])``, ``("irregularity", str)``, ``("transition", None)`` or
        ``("toward-cycle", float [-])``.
    """
    from ..quantities import disturbance

    key = _dist_key(item)
    if isinstance(key, float):
        return "offset", disturbance(key, "disturbances")
    text = key.strip()
    low = text.lower()
    if low == "transition":
        return "transition", None
    if low.startswith(TOWARD_CYCLE):
        rest = low[len(TOWARD_CYCLE):]
        try:
            frac = 0.5 if rest == "" else float(rest[1:]) if rest.startswith(":") else None
        except ValueError:
            frac = None
        if frac is None or not 0.0 < frac < 1.0:
            raise InputError("disturbances", item, "toward-cycle:S with S a fraction of the "
                             "segment from the equilibrium to the stable cycle, 0 < S < 1 "
                             "(e.g. toward-cycle:0.5)")
        return TOWARD_CYCLE, frac
    if low.startswith("half-sine") or ":" in low:
        from ..track import parse_irregularity

        parse_irregularity(text)  # raises InputError naming the bad part
        return "irregularity", text
    try:
        return "offset", float(disturbance(text, "disturbances"))
    except InputError as exc:
        raise InputError("disturbances", item, "a lateral offset (8mm, within +-50 mm), an "
                         "irregularity (half-sine:6mm:20m@50m), transition or toward-cycle:S"
                         + (f" ({exc.allowed})" if "unit" in exc.allowed else "")) from None


#: the disturbance kind that starts on the segment toward the stable cycle (parse_disturbance)
TOWARD_CYCLE = "toward-cycle"

#: the sweep's start offsets [m] when none are given, each through
#: :meth:`railhunt.model.Model.default_disturbance` (:func:`default_disturbances`)
DEFAULT_DISTURBANCES = (0.002, 0.008, 0.012)


def default_disturbances(model) -> tuple:
    """The sweep's default start offsets [m] for ``model``: :data:`DEFAULT_DISTURBANCES`, each
    reduced by :meth:`railhunt.model.Model.default_disturbance` where it would put the leading
    wheelset onto its flange (released there, a wheelset with a vertical coordinate is thrown
    off the flange and the run ends at once in wheel lift), offsets closer than 1 mm to one
    already kept left out.

    Returns
    -------
    tuple of float [m]
        E.g. (0.002, 0.008) for ``dtu-car`` (flange contact from 8.2 mm), (0.002, 0.0051) for
        the S1002/UIC60 1:40 presets (from 5.6 mm), (0.002, 0.008, 0.012) for a dead-band
        flange or a wheelset without a vertical coordinate.
    """
    out: list = []
    for d in DEFAULT_DISTURBANCES:
        d = model.default_disturbance(d)
        if all(abs(d - e) >= 1e-3 for e in out):
            out.append(d)
    return tuple(out)


def disturbance_keys(disturbances) -> list:
    """The sweep's disturbance coordinate: offsets [m] as floats when every disturbance is an
    offset, else a label (str) per disturbance (offsets as ``"8mm"``)."""
    items = list(np.atleast_1d(np.asarray(disturbances, dtype=object)))
    kinds = [parse_disturbance(d) for d in items]
    if all(k == "offset" for k, _ in kinds):
        return [v for _, v in kinds]
    return [f"{v * 1e3:g}mm" if k == "offset" else str(d).strip() for (k, v), d in zip(kinds, items)]


def check_disturbances(model, disturbances) -> None:
    """Refuse sweep disturbances the model's track case cannot run, before any run: a
    ``transition`` needs a route with a transition; a ``toward-cycle`` start the steady track
    case without an irregularity (the segment to the stable cycle is one of the autonomous
    flow). Raises :class:`railhunt.errors.InputError` (field ``disturbances``)."""
    kinds = {parse_disturbance(d)[0] for d in disturbances}
    if "transition" in kinds:
        _transition_route(model)
    if TOWARD_CYCLE in kinds and (model.on_route or model.track.irregularity.components):
        raise InputError("disturbances", TOWARD_CYCLE, "a track case without an irregularity "
                         "(the segment from the equilibrium to the stable cycle is one of the "
                         "steady curve's autonomous flow)")


def _transition_route(model):
    """The model's track case, when its route has a transition (else InputError)."""
    from ..track import Transition

    route = model.track
    if not any(isinstance(sg, Transition) for sg in route.layout.segments):
        raise InputError("disturbances", "transition", "a track case whose route has a "
                         "transition (e.g. --radius 1200m --cant 100mm --transition 100m)")
    return route


def _disturb(m, kind, value):
    """Prepare the model ``m`` (a copy, changed in place) for one sweep run; returns it and the
    start offset [m] (see parse_disturbance). An offset run is on the track case's steady curve,
    or on its route from ``s = 0`` when the case has an irregularity (which every run then
    meets); an irregularity disturbance replaces the case's irregularity on its route."""
    from ..track import parse_irregularity

    if kind == "offset":
        return (m.set_route() if m.track.irregularity.components else m), value
    if kind == "transition":
        return m.set_route(_transition_route(m)), 0.0
    if kind == TOWARD_CYCLE:
        return m, 0.0
    return m.set_route(m.track.replace(irregularity=parse_irregularity(value))), 0.0


def _end_state(r, layout) -> np.ndarray:
    """The last state of a finished run, in the layout's order."""
    return np.array([float(r.dataset[name].values[-1]) for name in layout.names])


def _settled_run(m, duration, discard, budget, offset, names, x0=None):
    """One sweep run on the prepared model ``m``: ``duration`` from the offset start (or from
    the state ``x0``), continued from its end state one ``duration`` at a time while the motion
    of the retained part has not settled, up to ``budget`` [s] in all. Returns the sweep's run
    tuple for the last piece (times, observed signal, status, body signals,
    ``{"duration_s", "message"}``)."""
    from ..assess.regime import classify_regime
    from ..simulate.result import simulate

    r = (simulate(m, duration, disturbance=offset, outputs=False) if x0 is None else
         simulate(m, duration, x0=x0, outputs=False))
    total = duration
    while r.status.label == "ok" and total + duration <= budget * (1 + 1e-12):
        y = r.state(r.most_moving_wheelset(discard))
        if classify_regime(r.time, y, discard=discard).settled:
            break
        x = _end_state(r, m.layout)
        if m.on_route:
            m.set_position(m.position + m.speed * duration)
        r = simulate(m, duration, x0=x, outputs=False)
        total += duration
    bodies = {b: r.state(f"{b}.y") for b in names}
    y = r.state(r.most_moving_wheelset(discard))
    return (r.time, y, r.status.label, bodies, {"duration_s": total, "message": r.message})


def _add_saddle_branch(diag, model, speeds, bisection, progress):
    """Append the bisection's unstable branch at ``speeds`` [m/s] to ``diag`` (in place): the
    branch, ``saddle_cycles`` (every speed's :meth:`SaddleCycle.to_json`) in ``extra`` and a
    warning per speed without a bracket or a measure."""
    from .edge_tracking import saddle_branch, saddle_branch_dict

    res = saddle_branch(model, speeds, progress=(lambda r: progress(r.speed)) if progress else None,
                        **dict(bisection or {}))
    diag.branches.append(saddle_branch_dict(res))
    if any(r.status == "attractor" for r in res):
        diag.branches.append(saddle_branch_dict(res, "stable cycle between (bisection)",
                                                status="attractor"))
    diag.extra["saddle_cycles"] = [r.to_json() for r in res]
    for r in res:
        if r.status != "ok":
            diag.warnings.append(f"bisection at {r.speed:g} m/s: {r.status} ({r.reason})")
    if len(res) < len(np.atleast_1d(speeds)):
        diag.status = "interrupted"


def follow_start(model, speeds, disturbances=None, follow_from=None):
    """The start of ``method="follow"`` (:func:`bifurcation_diagram`), checked before any run.

    Parameters
    ----------
    model : railhunt.model.Model
        On its steady track case without an irregularity.
    speeds : array_like [m/s]
        The speed grid (sorted).
    disturbances : sequence or None
        One disturbance: an offset or ``toward-cycle:S`` (:func:`parse_disturbance`); None: the
        model's default offset.
    follow_from : float or None [m/s]
        Within the grid's range (None: its highest speed).

    Returns
    -------
    (kind, value, v0, label)
        The disturbance's kind and value, the start speed [m/s] and the disturbance's label.
        Raises :class:`railhunt.errors.InputError` (fields ``disturbances``, ``track``,
        ``follow_from``).
    """
    from .. import quantities as Q

    items = [model.default_disturbance()] if disturbances is None else list(
        np.atleast_1d(np.asarray(disturbances, dtype=object)))
    if len(items) != 1:
        raise InputError("disturbances", [str(d) for d in items], "one disturbance (the start "
                         "of the cycle to follow): an offset (8mm) or toward-cycle:S")
    kind, value = parse_disturbance(items[0])
    if kind not in ("offset", TOWARD_CYCLE):
        raise InputError("disturbances", str(items[0]), "an offset (8mm) or toward-cycle:S (the "
                         "cycle is followed on the steady track case)")
    if model.on_route or model.track.irregularity.components:
        raise InputError("track", "with an irregularity", "a track case without an "
                         "irregularity (the followed cycle is one of the steady curve's flow)")
    lo, hi = float(np.min(speeds)), float(np.max(speeds))
    v0 = hi if follow_from is None else Q.speed(follow_from, "follow_from")
    if not lo - 1e-9 <= v0 <= hi + 1e-9:
        raise InputError("follow_from", follow_from, f"a speed within the range, {lo:g}-{hi:g} m/s")
    label = f"{value * 1e3:g} mm" if kind == "offset" else str(items[0]).strip()
    return kind, value, v0, label


def _follow_diagram(model, speeds, start, duration, vc, observed, progress) -> BifurcationDiagram:
    """``method="follow"`` of :func:`bifurcation_diagram` from its checked ``start``
    (:func:`follow_start`)."""
    from .edge_tracking import follow_cycle, segment_start

    kind, value, v0, dist_label = start
    m0 = model.copy().set_speed(v0)
    if kind == TOWARD_CYCLE:
        x0, info = segment_start(m0, value, settle=duration)
        if x0 is None:
            diag = BifurcationDiagram([], vc, float("nan"), "follow", observed, None, NO_CYCLE,
                                      [f"no stable cycle at {v0:g} m/s to start toward: "
                                       + info["reason"]])
            diag.extra["followed"] = {"from_m_s": v0, "disturbance": dist_label}
            return diag
    else:
        x0 = m0.initial_state(value)
    down_v = [v0] + [float(v) for v in speeds[::-1] if v < v0 - 1e-9]
    up_v = [float(v) for v in speeds if v > v0 + 1e-9]
    dn = follow_cycle(model, x0, down_v, settle=duration, progress=progress)
    up = None
    if up_v and dn.speeds and dn.status != "interrupted":
        # from the cycle's state at v0, run there once more (the first run of a follow is its
        # start, checked for settling; each later one against the speed before); progress is
        # told each grid speed once
        again = (None if progress is None else
                 lambda v: None if abs(v - v0) < 1e-9 else progress(v))
        up = follow_cycle(model, dn.states[0], [v0] + up_v, settle=duration, progress=again)
    runs = [(v, a, o, f, w) for r, skip in ((dn, 0), (up, 1)) if r is not None
            for v, a, o, f, w in list(zip(r.speeds, r.amplitudes, r.observed, r.frequencies,
                                          r.wheelset_amplitudes))[skip:]]
    runs.sort(key=lambda t: t[0])
    branch = {"label": f"stable cycle followed from {v0:g} m/s ({dist_label})",
              "speed_m_s": [r[0] for r in runs], "amplitude_m": [r[1] for r in runs],
              "stable": [True] * len(runs), "observed": [r[2] for r in runs],
              "frequency_hz": [r[3] for r in runs],
              "carried_by": [carrying_bodies(r[4]) for r in runs]}
    warnings, status, vn, bound, bracket = [], "ok", float("nan"), float("nan"), None
    if dn.status == "interrupted" or (up is not None and up.status == "interrupted"):
        status = "interrupted"
    elif not dn.speeds:
        status = NO_CYCLE
        warnings.append(f"the start ({dist_label}) at {v0:g} m/s did not end on a cycle: {dn.reason}")
    elif dn.status == "lost":
        vn, bracket = dn.speeds[-1], [dn.lost_at, dn.speeds[-1]]
        warnings.append(f"followed down to {dn.speeds[-1]:g} m/s, lost at {dn.lost_at:g} m/s: "
                        f"{dn.reason}")
    else:
        status, bound = "bound", float(speeds[0])
        warnings.append(f"the cycle lives down to the lowest speed of the range ({speeds[0]:g} "
                        "m/s): its fold is at or below it (an upper bound); extend the range down")
    if up is not None and up.status == "lost":
        warnings.append(f"followed up to {up.speeds[-1] if up.speeds else v0:g} m/s, lost at "
                        f"{up.lost_at:g} m/s: {up.reason}")
    extra = {"followed": {"from_m_s": v0, "disturbance": dist_label, "down": dn.to_json(),
                          "up": up.to_json() if up is not None else None},
             "nonlinear_critical_speed_bracket_m_s": bracket}
    return BifurcationDiagram([branch], vc, vn, "follow", observed, (dn, up), status, warnings,
                              bound, extra)


def bifurcation_diagram(model, speeds, *, method: str = "sweep", disturbances=None,
                        duration: float = 15.0, discard: float = 10.0,
                        max_duration: float | None = None, linear: bool = True,
                        on_point=None, done=None, progress=None, workers: int | None = 1,
                        scheduler=None, settings=None, x0=None, unstable_branch: bool = False,
                        bisection=None, follow_from: float | None = None,
                        **changes) -> BifurcationDiagram:
    """Bifurcation diagram of a compiled model.

    Parameters
    ----------
    model : railhunt.model.Model
    speeds : array_like [m/s]
        Speeds of the sweep; for ``ramp`` and ``continuation`` their range (max: start speed,
        min: lowest speed).
    method : {"sweep", "ramp", "continuation", "bisection", "follow"}
    disturbances : sequence of float [m] or str
        Disturbances of the sweep's runs (:func:`parse_disturbance`): initial lateral offsets of
        the leading wheelset, irregularities such as ``"half-sine:6mm:20m@50m"``,
        ``"transition"`` (run in from the tangent through the route's transition), or
        ``"toward-cycle:S"`` (the fraction S of the way from the equilibrium to the stable
        cycle; a speed without a stable cycle gets the status ``"no-cycle"``, no run). None
        (default): :func:`default_disturbances` (2, 8 and 12 mm, less where an offset would
        put the leading wheelset onto its flange).
    duration, discard : float [s]
        Run length and discarded transient (sweep).
    max_duration : float or None [s]
        Sweep: a run whose motion has not settled at its end
        (:func:`railhunt.assess.regime.classify_regime`) is continued from its end state, one
        ``duration`` at a time, until it settles or has run this long in all (default
        ``4 * duration``; ``duration`` turns the extension off). Its measures are those of the
        last piece; one that never settles is ``transient``.
    linear : bool
        Also compute the linear critical speed.
    on_point, done : see :func:`railhunt.stability.sweep.constant_speed_sweep`
    progress : callable or None
        Called with the current speed [m/s] (sweep: after each finished case).
    workers : int or None
        Local processes for the sweep (1: here; ``None`` or 0: every core); see
        :func:`railhunt.stability.sweep.constant_speed_sweep`. For continuation: the processes
        of the adaptive monodromy (``floquet="adaptive"|"auto"``).
    scheduler : str, distributed.Client or None
        Run the sweep's cases on a Dask cluster (``tcp://HOST:PORT``) instead.
    x0 : array_like or None
        Continuation: a state on (or near) the cycle at the highest speed to start the branch
        from (e.g. a speed-reducing run's state), instead of settling from the centred state.
    settings : RampSettings, ContinuationSettings or None
        Ramp or continuation: the method's settings
        (:class:`railhunt.stability.settings.RampSettings`,
        :class:`~railhunt.stability.settings.ContinuationSettings`; continuation takes its
        ``workers`` from ``workers``).
    unstable_branch : bool
        Sweep: also the unstable (saddle) cycle at each speed below V_c by bisection
        (:func:`railhunt.stability.edge_tracking.saddle_branch`), a dashed branch labelled
        ``"unstable cycle (bisection)"``.
    bisection : dict or None
        Bisection (method ``"bisection"`` or ``unstable_branch``): keyword arguments of
        :func:`railhunt.stability.edge_tracking.saddle_cycle` (``duration``, ``tol``,
        ``refinements``, ...).
    follow_from : float or None [m/s]
        Follow: the speed where the disturbance (one: an offset about the centred state, as the
        sweep's, or ``toward-cycle:S``; None: the model's default offset) starts the cycle,
        within the range (None: the highest speed); the cycle is followed from there down and
        up the grid ``speeds``, runs of ``duration`` (extended up to three times while they
        change).
    **changes
        Ramp or continuation: fields of those settings to change (``threshold=1e-4``,
        ``floquet="auto"``, ...).
    """
    from ..simulate.result import simulate
    from .cycle_continuation import continuation_critical_speed
    from .linear import linear_critical_speed
    from .ramp import ramp_critical_speed
    from .sweep import constant_speed_sweep

    if method not in BIFURCATION_METHODS:
        raise InputError("method", method, "one of " + ", ".join(BIFURCATION_METHODS))
    if unstable_branch and method != "sweep":
        raise InputError("unstable_branch", unstable_branch, "only with the sweep (method "
                         "'bisection' gives the unstable branch alone)")
    if follow_from is not None and method != "follow":
        raise InputError("follow_from", follow_from, "only with method 'follow'")
    if method in ("sweep", "bisection", "follow") and (settings is not None or changes):
        raise InputError("settings", settings if settings is not None else sorted(changes)[0],
                         "none for the sweep (its settings are duration, discard and "
                         "disturbances); ramp and continuation settings with those methods")
    if method == "ramp":
        settings = with_changes(RampSettings, settings, changes)
    elif method == "continuation":
        settings = dataclasses.replace(with_changes(ContinuationSettings, settings, changes),
                                       workers=workers)
    from .. import quantities as Q

    speeds = np.sort(np.atleast_1d(np.asarray(speeds, dtype=float)))
    if speeds.size == 0:
        raise InputError("speeds", speeds.tolist(), "at least one speed in m/s")
    for v in (speeds[0], speeds[-1]):
        Q.speed(float(v), "speeds")
    if method in ("sweep", "follow"):
        duration = Q.duration(duration, "duration")
    if method == "sweep":
        discard = Q.transient(discard, duration, "discard")
    if method == "follow":  # before the linear critical speed: bad input fails at once
        start = follow_start(model, speeds, disturbances, follow_from)
    vc = float("nan")
    if linear:
        lc = linear_critical_speed(model, v_min=max(0.5, 0.2 * speeds[0]), v_max=max(3 * speeds[-1], 10.0))
        vc = float(lc.speed) if lc.status == "ok" else float("nan")
    # every wheelset is watched (on a car the hunting may live on one bogie only): a sweep point
    # reports the wheelset that moves most, a continuation orbit its largest wheelset amplitude
    ylat = model.wheelset_lateral_indices()
    observed = OBSERVED_LARGEST if ylat.size > 1 else model.lateral_state
    if method == "sweep":
        names = lateral_bodies(model.layout)
        disturbances = disturbance_keys(default_disturbances(model) if disturbances is None
                                        else disturbances)
        check_disturbances(model, disturbances)  # fails here, before any run

        budget = 4.0 * duration if max_duration is None else float(max_duration)
        if not budget >= duration:
            raise InputError("max_duration", max_duration, f"at least the run length ({duration} s)")

        def run(v, d):
            kind, value = parse_disturbance(d)
            mm, offset = _disturb(model.copy().set_speed(v), kind, value)
            x0 = None
            if kind == TOWARD_CYCLE:
                from .edge_tracking import segment_start

                x0, info = segment_start(mm, value, settle=duration)
                if x0 is None:
                    return (np.zeros(0), np.zeros(0), NO_CYCLE, {},
                            {"duration_s": 0.0, "message": "no stable cycle to start toward: "
                             + info["reason"]})
            return _settled_run(mm, duration, discard, budget, offset, names, x0)

        def finished(p):
            if progress is not None:
                progress(p.speed)
            if on_point is not None:
                on_point(p)

        ds = constant_speed_sweep(run, speeds, disturbances, discard=discard, on_point=finished,
                                  done=done, workers=workers, scheduler=scheduler)
        diag = sweep_diagram(ds, vc, observed)
        if unstable_branch:
            below = speeds[speeds < vc] if np.isfinite(vc) else speeds
            _add_saddle_branch(diag, model, below, bisection, progress)
        return diag
    if method == "follow":
        return _follow_diagram(model, speeds, start, duration, vc, observed, progress)
    if method == "bisection":
        diag = BifurcationDiagram([], vc, float("nan"), method, observed, None, "ok", [])
        _add_saddle_branch(diag, model, speeds, bisection, progress)
        if not diag.branches[0]["speed_m_s"]:
            diag.status = "no-bracket"
        return diag
    if method == "ramp":
        res = ramp_critical_speed(model, float(speeds[-1]), float(speeds[0]), settings,
                                  progress=progress)
        observed = f"{res.observed}.y" if res.observed else observed
        an = res.analysis
        vn = res.nonlinear_critical_speed
        # the envelope is a record of the run from the start speed down to V_n; below V_n the
        # run is leaving the vanished cycle (the ramp's lag), which is no branch
        keep = (an.amplitudes >= settings.threshold) & (an.speeds >= (vn if np.isfinite(vn) else np.inf))
        br = [{"label": "hunting cycle (speed-reducing run's envelope above V_n)",
               "speed_m_s": an.speeds[keep].tolist(), "amplitude_m": an.amplitudes[keep].tolist(),
               "stable": [True] * int(keep.sum()), "simulation": True}]
        warnings = list(res.warnings)
        status = res.status
        if res.kind == "threshold":
            warnings.append(f"the cycle shrinks continuously: V = {vn:.2f} m/s is where it passes the "
                            f"{settings.threshold * 1e3:g} mm threshold, not the fold (use "
                            "critical-speed, which follows it on, or --method continuation)")
            status, bound, vn = "bound", vn, float("nan")
        else:
            bound = float("nan")
        return BifurcationDiagram(br, vc, vn, method, observed, res, status, warnings, bound,
                                  {"hunting_threshold_m": settings.threshold})
    # continuation
    vn, branch = continuation_critical_speed(model, float(speeds[-1]), settings, v_min=float(speeds[0]),
                                             x0=x0, progress=(lambda o: progress(o.parameter)) if progress else None)
    amps = [body_amplitudes(model.layout, o.amplitude) for o in branch.orbits]
    br = [{"label": "periodic orbits (continuation)",
           "speed_m_s": branch.parameter.tolist(),
           "amplitude_m": np.max([branch.amplitude(j) for j in ylat], axis=0).tolist()
           if branch.orbits else [],
           "stable": branch.stable.tolist(),
           "period_s": branch.period.tolist(),
           "carried_by": [carrying_bodies(a) for a in amps],
           "floquet_max_abs": [float(np.sort(np.abs(o.multipliers))[-1]) for o in branch.orbits],
           "monodromy_error": [float(o.monodromy_error) for o in branch.orbits],
           "floquet_method": [o.floquet_method for o in branch.orbits]}]
    status, warnings = "ok", []
    if branch.status == "interrupted":
        status = "interrupted"
    elif not np.isfinite(vn):
        status = f"no fold found ({branch.status})"
        warnings.append(f"the continuation found no fold between {speeds[0]:g} and {speeds[-1]:g} m/s")
    err = [o.monodromy_error for o in branch.orbits]
    if err and max(err) > 1e-2 and settings.floquet == "shooting":
        warnings.append(f"the shooting's monodromy errors reach {max(err):.2g}: its multipliers, and "
                        "the stable flags, are not reliable (use --floquet auto)")
    return BifurcationDiagram(br, vc, vn, method, observed, branch, status, warnings)
