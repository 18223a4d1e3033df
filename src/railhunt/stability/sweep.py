"""Constant-speed sweeps with several disturbances; coexisting attractors as branches.

Each speed is run with one or more disturbances (initial lateral offsets, an isolated
irregularity, the transition curve), the transient is discarded and the steady motion is
measured (max |y|, peak-to-peak y, dominant frequency) and classified
(:func:`railhunt.assess.regime.classify_regime`). This is the method of
``/work/shared/seeds/002_c45842bddca7d516.txt`` (15 s runs, stability maps) and, with several
disturbances per speed, the way to find coexisting limit cycles such as the "large ring" and
"small ring" of ``/work/shared/seeds/000_2b6f7eae83ccc432.txt``.

The sweep takes a ``run(speed, disturbance)`` callable that returns sample times, the observed
signal and a status string, so it works with any model (and with the Bautin normal form in the
tests). A derailed or diverged run is recorded with its status; it never stops the sweep.

What a sweep may claim (:func:`sweep_verdict`): only runs that ended on a **settled**
oscillation are attractors (a run still growing or decaying is ``"transient"``,
:func:`railhunt.assess.regime.classify_regime`), and only such attractors form branches
(:func:`attractor_branches`). A derailment is a failure of the run, reported as such, never
hunting. The nonlinear critical speed of a sweep is the lowest speed of a branch of settled
cycles, bracketed by the speed below it; when that speed is the lowest of the range, or lies
above the linear critical speed, the sweep gives only a bound, and says so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial
from typing import Callable

import numpy as np

from ..errors import INTERRUPTS, InputError, reraise_unless_interrupt
from ..assess.regime import OSCILLATING, classify_regime
from ..executor import map_cases

__all__ = ["SweepPoint", "constant_speed_sweep", "sweep_dataset", "attractor_branches",
           "sweep_critical_speed", "sweep_verdict", "SweepVerdict", "carrying_bodies", "NO_CYCLE"]

#: a run's status where its start needs a stable cycle at its speed and there is none (a
#: ``toward-cycle`` start below the fold of the cycle's branch,
#: :func:`railhunt.stability.bifurcation.parse_disturbance`): no run was made, which is neither
#: a failure of the vehicle nor hunting
NO_CYCLE = "no-cycle"


def carrying_bodies(amplitudes: dict, fraction: float = 0.2) -> list:
    """Bodies that carry an oscillation: those whose lateral amplitude is at least ``fraction``
    of the largest one.

    Parameters
    ----------
    amplitudes : dict of str -> float [m]
        Lateral amplitude of each body.
    fraction : float [-]
        Share of the largest amplitude above which a body counts (20 %).

    Returns
    -------
    list of str
        In the order of ``amplitudes``.
    """
    vals = [a for a in amplitudes.values() if np.isfinite(a)]
    if not vals or max(vals) <= 0:
        return []
    top = max(vals)
    return [b for b, a in amplitudes.items() if np.isfinite(a) and a >= fraction * top]


@dataclass(frozen=True)
class SweepPoint:
    """Measures of one constant-speed run (one speed, one disturbance).

    Attributes
    ----------
    speed : float [m/s]
    disturbance : float [m] or str
        Initial lateral offset, or the label of another disturbance (an irregularity, the
        transition; :func:`railhunt.stability.bifurcation.parse_disturbance`).
    status : str
        ``"ok"`` or the run's failure status (``"derailed"``, ``"diverged"``, ...).
    regime : str
        Regime of the motion at the end of the run
        (:data:`railhunt.assess.regime.REGIMES`: ``"transient"`` when it was still growing or
        decaying); for a failed run its status (``"derailed"``, ``"diverged"``, ...).
    period : int
    max_abs : float [m]
    peak_to_peak : float [m]
    mean : float [m]
        Mean of the retained signal (the curving offset on a curve).
    frequency : float [Hz]
    settled : bool
        Whether the motion had settled by the end of the run (see
        :class:`railhunt.assess.regime.Regime`).
    body_amplitude : dict or None
        Half peak-to-peak lateral displacement of each body over the retained part [m], when the
        run reported the bodies' signals.
    carried_by : tuple of str
        Bodies whose amplitude is at least 20 % of the largest (:func:`carrying_bodies`): which
        bogie (or wheelsets) carries the motion.
    trend : float [-]
        Relative change of the cycle envelope per cycle over the retained part (negative:
        decaying; :func:`railhunt.assess.envelope.envelope_trend`), NaN when not measured.
    duration : float [s]
        Time simulated (a run that had not settled may have been extended), NaN when the run
        did not say.
    message : str
        The run's status message (for a derailment: what happened, when and where).
    """

    speed: float
    disturbance: float
    status: str
    regime: str
    period: int
    max_abs: float
    peak_to_peak: float
    mean: float
    frequency: float
    settled: bool = True
    body_amplitude: dict | None = None
    carried_by: tuple = ()
    trend: float = float("nan")
    duration: float = float("nan")
    message: str = ""

    def to_record(self) -> dict:
        """The point as a case-store record (:class:`railhunt.study.CaseStore`, JSON lines)."""
        return {"speed_m_s": self.speed, "disturbance_m": self.disturbance, "status": self.status,
                "regime": self.regime, "peak_to_peak_m": self.peak_to_peak, "mean_m": self.mean,
                "max_abs_m": self.max_abs, "frequency_hz": self.frequency, "settled": self.settled,
                "carried_by": list(self.carried_by), "body_amplitude_m": self.body_amplitude,
                "trend_per_cycle": self.trend, "duration_s": self.duration,
                "message": self.message}

    @classmethod
    def from_record(cls, r: dict) -> "SweepPoint":
        """The point of a case-store record written by :meth:`to_record` (missing or null
        values become NaN; the period is not stored)."""
        def num(key):
            v = r.get(key)
            return np.nan if v is None else float(v)

        return cls(r["speed_m_s"], r["disturbance_m"], r.get("status", "ok"), r["regime"], 0,
                   num("max_abs_m"), num("peak_to_peak_m"), num("mean_m"), num("frequency_hz"),
                   bool(r.get("settled", True)), r.get("body_amplitude_m"),
                   tuple(r.get("carried_by") or ()), num("trend_per_cycle"), num("duration_s"),
                   str(r.get("message") or ""))


def _dist_key(d):
    """A disturbance as a sweep key: a float offset [m] or a label (str)."""
    if isinstance(d, (int, float, np.integer, np.floating)) and not isinstance(d, bool):
        return float(d)
    return str(d)


def _dist_array(disturbances) -> np.ndarray:
    keys = [_dist_key(d) for d in np.atleast_1d(np.asarray(disturbances, dtype=object))]
    if all(isinstance(k, float) for k in keys):
        return np.array(keys, dtype=float)
    return np.array([str(k) for k in keys], dtype=object)


def _measure(speed, disturbance, t, y, status, discard, stationary_tol, bodies=None, info=None):
    info = info or {}
    dur = float(info.get("duration_s", np.nan))
    msg = str(info.get("message", ""))
    if status != "ok":
        # a failed run: its status is its regime (a derailment is not hunting)
        return SweepPoint(speed, disturbance, status, status, 0, np.nan, np.nan, np.nan, np.nan,
                          False, duration=dur, message=msg)
    r = classify_regime(t, y, discard=discard, stationary_tol=stationary_tol)
    keep = np.asarray(t) >= np.asarray(t)[0] + discard
    mean = float(np.mean(np.asarray(y)[keep]))
    amps, carried = None, ()
    if bodies:
        amps = {name: 0.5 * float(np.ptp(np.asarray(sig)[keep])) if keep.any() else float("nan")
                for name, sig in bodies.items()}
        if r.regime in OSCILLATING:
            carried = tuple(carrying_bodies(amps))
    return SweepPoint(speed, disturbance, "ok", r.regime, r.period, r.max_abs, r.peak_to_peak, mean,
                      r.frequency, r.settled, amps, carried, r.trend, dur, msg)


def _run_and_measure(run, discard, stationary_tol, case):
    v, d = case
    res = run(v, d)
    t, y, st = res[:3]
    return _measure(v, d, t, y, st, discard, stationary_tol, res[3] if len(res) > 3 else None,
                    res[4] if len(res) > 4 else None)


def constant_speed_sweep(run: Callable, speeds, disturbances, *, discard: float, stationary_tol: float = 1e-4,
                         on_point: Callable[[SweepPoint], None] | None = None, done=None,
                         workers: int | None = 1, scheduler=None):
    """Run every (speed, disturbance) case and measure its steady motion.

    Parameters
    ----------
    run : callable
        ``run(speed, disturbance) -> (t [s], y [m], status)``; ``status`` is ``"ok"`` or a
        failure status. Exceptions from ``run`` propagate (a physical failure must be a status).
        It may return a fourth item, ``{body: lateral signal [m]}``, to have each body's
        amplitude and the bodies carrying the motion reported, and a fifth, a dict with
        ``duration_s`` (time simulated [s]) and ``message`` (the status message).
    speeds : array_like [m/s]
        Speeds.
    disturbances : array_like
        Disturbances per speed: initial lateral offsets [m] (floats), or labels (str) that
        ``run`` understands; the Dataset's ``disturbance`` coordinate holds them.
    discard : float [s]
        Transient discarded from each run.
    stationary_tol : float [m]
        Peak-to-peak value below which a motion counts as stationary.
    on_point : callable or None
        Called with each finished :class:`SweepPoint` at once (for a store that keeps finished
        points when the sweep is interrupted).
    done : iterable of (speed, disturbance) or None
        Cases already finished (resuming); they are skipped.
    workers : int or None
        Local worker processes (:func:`railhunt.executor.map_cases`): 1 (default) runs every case
        here, ``None`` or 0 uses every core. ``on_point`` is called here, in this process, as
        each case finishes (in the order they finish).
    scheduler : str, distributed.Client or None
        Run the cases on a Dask cluster instead (``tcp://HOST:PORT``; optional extra
        ``railhunt[dask]``; :func:`railhunt.executor.map_cases`); ``run`` must then be picklable
        by cloudpickle (closures over a compiled model are).

    Returns
    -------
    xarray.Dataset
        Its attribute ``status`` is ``"ok"``, or ``"interrupted"`` after Ctrl-C (the points
        finished by then; the others are NaN / empty).
        Variables ``status``, ``regime``, ``period``, ``max_abs_lateral``, ``peak_to_peak_lateral``,
        ``mean_lateral``, ``frequency``, ``settled``, ``trend_per_cycle``, ``duration``,
        ``message`` on dimensions ``(speed, disturbance)``; with body signals
        also ``body_amplitude`` on ``(speed, disturbance, body)`` and ``carried_by``
        (comma-separated body names); skipped cases are NaN / empty.
    """
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    dists = _dist_array(disturbances)
    if speeds.size == 0 or dists.size == 0:
        raise InputError("speeds/disturbances", (speeds.size, dists.size), "at least one speed and one disturbance")
    skip = {(float(a), _dist_key(b)) for a, b in (done or [])}
    cases = [(float(v), _dist_key(d)) for v in speeds for d in dists if (float(v), _dist_key(d)) not in skip]
    work = partial(_run_and_measure, run, discard, stationary_tol)
    points = []
    status = "ok"
    try:
        for _, p in map_cases(work, cases, workers=workers, scheduler=scheduler):
            points.append(p)
            if on_point is not None:
                on_point(p)
    except INTERRUPTS as exc:  # Ctrl-C: the finished points (the pool is shut down)
        reraise_unless_interrupt(exc)
        status = "interrupted"
    ds = sweep_dataset(speeds, dists, points, discard)
    ds.attrs["status"] = status
    return ds


def sweep_dataset(speeds, disturbances, points, discard: float):
    """The Dataset of a constant-speed sweep from its finished points (see
    :func:`constant_speed_sweep`, Returns); cases without a point are NaN / empty.

    Parameters
    ----------
    speeds : array_like [m/s]
    disturbances : array_like
    points : iterable of SweepPoint
        In any order (a resumed store, parallel workers).
    discard : float [s]
        Transient discarded from each run (an attribute).
    """
    import xarray as xr

    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    dists = _dist_array(disturbances)
    where = {(float(v), _dist_key(d)): (i, j) for i, v in enumerate(speeds) for j, d in enumerate(dists)}
    shape = (speeds.size, dists.size)
    out = {k: np.full(shape, np.nan) for k in ("max_abs", "peak_to_peak", "mean", "frequency", "period",
                                               "trend", "duration")}
    message = np.full(shape, "", dtype=object)
    status = np.full(shape, "", dtype=object)
    regime = np.full(shape, "", dtype=object)
    settled = np.zeros(shape, dtype=bool)
    carried = np.full(shape, "", dtype=object)
    body_names: list = []
    body_amp: dict = {}
    for p in points:
        i, j = where[(float(p.speed), _dist_key(p.disturbance))]
        for k in out:
            out[k][i, j] = getattr(p, k)
        status[i, j], regime[i, j], settled[i, j] = p.status, p.regime, p.settled
        message[i, j] = p.message
        carried[i, j] = ",".join(p.carried_by)
        if p.body_amplitude:
            for name in p.body_amplitude:
                if name not in body_names:
                    body_names.append(name)
            body_amp[(i, j)] = p.body_amplitude
    dims = ("speed", "disturbance")
    ds = xr.Dataset(
        {
            "status": (dims, status.astype(str)),
            "regime": (dims, regime.astype(str)),
            "period": (dims, out["period"]),
            "max_abs_lateral": (dims, out["max_abs"], {"units": "m"}),
            "peak_to_peak_lateral": (dims, out["peak_to_peak"], {"units": "m"}),
            "mean_lateral": (dims, out["mean"], {"units": "m"}),
            "frequency": (dims, out["frequency"], {"units": "Hz"}),
            "settled": (dims, settled),
            "trend_per_cycle": (dims, out["trend"], {"units": "1"}),
            "duration": (dims, out["duration"], {"units": "s"}),
            "message": (dims, message.astype(str)),
        },
        coords={"speed": ("speed", speeds, {"units": "m/s"}),
                "disturbance": ("disturbance", dists if dists.dtype == float else dists.astype(str))},
        attrs={"discard_s": float(discard), "method": "constant-speed sweep"},
    )
    if body_names:
        amp = np.full(shape + (len(body_names),), np.nan)
        for (i, j), d in body_amp.items():
            for k, name in enumerate(body_names):
                v = d.get(name)
                amp[i, j, k] = np.nan if v is None else v
        ds["body_amplitude"] = (dims + ("body",), amp, {"units": "m"})
        ds = ds.assign_coords(body=("body", body_names))
        ds["carried_by"] = (dims, carried.astype(str))
    return ds


def attractor_branches(ds, *, rel_tol: float = 0.1, abs_tol: float = 2e-4):
    """Group the oscillating runs of a sweep into branches of coexisting attractors.

    At each speed the runs that ended on a settled oscillation (periodic, quasi-periodic or
    chaotic; transient runs, still growing or decaying at their end, and failed runs such as
    derailments are left out) are clustered by (peak-to-peak amplitude, mean offset); two runs
    belong to the same attractor when
    both differ by less than ``max(abs_tol, rel_tol * amplitude)``. Clusters are then linked from
    speed to speed by nearest amplitude into branches, largest first ("large ring" before "small
    ring" on a curve).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`constant_speed_sweep`.
    rel_tol : float [-]
        Relative amplitude tolerance for one attractor.
    abs_tol : float [m]
        Absolute tolerance (0.2 mm).

    Returns
    -------
    list of dict
        Each with ``speed_m_s`` (list), ``peak_to_peak_m`` (list), ``mean_m`` (list), ``regime``
        (list), ``carried_by`` (list of lists of body names; empty without body signals) and
        ``stable`` (True: reached by simulation, so attracting).
    """
    speeds = ds["speed"].values
    per_speed = []
    for i, v in enumerate(speeds):
        pts = []
        for j in range(ds.sizes["disturbance"]):
            reg = str(ds["regime"].values[i, j])
            ok = bool(ds["settled"].values[i, j]) if "settled" in ds else True
            if ok and reg in OSCILLATING:
                cb = str(ds["carried_by"].values[i, j]) if "carried_by" in ds else ""
                pts.append((float(ds["peak_to_peak_lateral"].values[i, j]), float(ds["mean_lateral"].values[i, j]), reg, cb))
        clusters = []
        for a, m, reg, cb in sorted(pts, reverse=True):
            for c in clusters:
                tol = max(abs_tol, rel_tol * c[0])
                if abs(c[0] - a) <= tol and abs(c[1] - m) <= tol:
                    break
            else:
                clusters.append((a, m, reg, cb))
        per_speed.append(clusters)
    branches = []
    open_br = []
    for i, v in enumerate(speeds):
        used = set()
        new_open = []
        for br in open_br:
            last_a, last_m = br["peak_to_peak_m"][-1], br["mean_m"][-1]
            best, bd = None, np.inf
            for k, (a, m, reg, cb) in enumerate(per_speed[i]):
                if k in used:
                    continue
                d = abs(a - last_a) + abs(m - last_m)
                if d < bd and d <= max(3 * abs_tol, 0.35 * last_a):
                    best, bd = k, d
            if best is not None:
                used.add(best)
                a, m, reg, cb = per_speed[i][best]
                br["speed_m_s"].append(float(v))
                br["peak_to_peak_m"].append(a)
                br["mean_m"].append(m)
                br["regime"].append(reg)
                br["carried_by"].append(cb.split(",") if cb else [])
                new_open.append(br)
        for k, (a, m, reg, cb) in enumerate(per_speed[i]):
            if k not in used:
                br = {"speed_m_s": [float(v)], "peak_to_peak_m": [a], "mean_m": [m], "regime": [reg],
                      "carried_by": [cb.split(",") if cb else []], "stable": True}
                branches.append(br)
                new_open.append(br)
        open_br = new_open
    branches.sort(key=lambda b: -max(b["peak_to_peak_m"]))
    return branches


@dataclass
class SweepVerdict:
    """What a sweep says about the nonlinear critical speed (:func:`sweep_verdict`).

    Attributes
    ----------
    speed : float [m/s]
        V_n: the lowest speed of a branch of settled cycles, when the sweep brackets it (NaN
        otherwise).
    status : str
        ``"ok"`` (bracketed: ``bracket``), ``"bound"`` (only an upper bound, ``bound``: the
        lowest settled cycle lies at the lowest speed of the range, or above the linear
        critical speed) or ``"no-hunting"`` (no settled cycle at any speed).
    bound : float [m/s]
        Upper bound on V_n for ``"bound"`` (NaN otherwise).
    bracket : (float, float) or None [m/s]
        The speed below the lowest settled cycle and that cycle's speed: V_n lies between.
    warnings : list of str
        Everything a reader must know: derailed and failed cases, transient runs, a branch of
        a single speed, the bound.
    derailed : list of dict
        Each failed run: ``speed_m_s``, ``disturbance``, ``status``, ``message``.
    transient : list of dict
        Each run still growing or decaying at its end: ``speed_m_s``, ``disturbance``,
        ``trend_per_cycle``, ``duration_s``.
    not_run : list of dict
        Each case without a run (status :data:`NO_CYCLE`): ``speed_m_s``, ``disturbance``,
        ``message``.
    """

    speed: float
    status: str
    bound: float = float("nan")
    bracket: tuple | None = None
    warnings: list = field(default_factory=list)
    derailed: list = field(default_factory=list)
    transient: list = field(default_factory=list)
    not_run: list = field(default_factory=list)


def _fmt_dist(d) -> str:
    return f"{d * 1e3:g} mm" if isinstance(d, (float, np.floating)) else str(d)


def sweep_verdict(ds, linear_critical_speed: float = float("nan"), branches=None) -> SweepVerdict:
    """The nonlinear critical speed a constant-speed sweep supports, with its warnings.

    Rules (issue 12): a V_n needs a branch of settled cycles (:func:`attractor_branches`);
    transient runs (still growing or decaying) and failed runs (derailed, diverged) are never
    hunting and are listed. The lowest speed of a settled-cycle branch is V_n, bracketed by the
    speed below it, unless

    * it is the lowest speed of the range: V_n is at or below it (an upper bound);
    * it lies above the linear critical speed V_c: the equilibrium is unstable from V_c on, so
      hunting sets in at V_c at the latest, and the sweep's disturbances did not reach a cycle
      below it (or the bifurcation is supercritical): V_n <= V_c (an upper bound).

    A sweep sees only the cycles its disturbances reach: below its V_n a cycle may still exist
    outside their basins (continuation from the cycle, or the ramp, checks that).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`constant_speed_sweep`.
    linear_critical_speed : float [m/s]
        V_c (NaN when unknown).
    branches : list of dict or None
        :func:`attractor_branches` of ``ds`` when already computed.

    Returns
    -------
    SweepVerdict
    """
    speeds = np.asarray(ds["speed"].values, dtype=float)
    dists = list(ds["disturbance"].values)
    reg = ds["regime"].values
    status = ds["status"].values
    msg = ds["message"].values if "message" in ds else np.full(reg.shape, "", dtype=object)
    trend = ds["trend_per_cycle"].values if "trend_per_cycle" in ds else np.full(reg.shape, np.nan)
    dur = ds["duration"].values if "duration" in ds else np.full(reg.shape, np.nan)
    failed, transient, not_run, warnings = [], [], [], []
    for i, v in enumerate(speeds):
        for j, d in enumerate(dists):
            st = str(status[i, j])
            if st == NO_CYCLE:
                not_run.append({"speed_m_s": float(v), "disturbance": _dist_key(d),
                                "message": str(msg[i, j])})
            elif st and st != "ok":
                failed.append({"speed_m_s": float(v), "disturbance": _dist_key(d), "status": st,
                               "message": str(msg[i, j])})
            elif str(reg[i, j]) == "transient":
                transient.append({"speed_m_s": float(v), "disturbance": _dist_key(d),
                                  "trend_per_cycle": float(trend[i, j]),
                                  "duration_s": float(dur[i, j])})
    n_cases = int(np.sum((status != "") & (status != NO_CYCLE)))
    if not_run:
        warnings.append(
            f"{len(not_run)} start(s) toward the stable cycle had no stable cycle at their speed "
            "and were not run (at " + ", ".join(f"{c['speed_m_s']:g} m/s with "
                                                f"{_fmt_dist(c['disturbance'])}" for c in not_run[:6])
            + (", ..." if len(not_run) > 6 else "") + "): below the fold of its branch")
    if failed:
        kinds = sorted({f["status"] for f in failed})
        ex = failed[0]
        warnings.append(
            f"{len(failed)} of {n_cases} runs ended {'/'.join(kinds)} (at "
            + ", ".join(f"{f['speed_m_s']:g} m/s with {_fmt_dist(f['disturbance'])}" for f in failed[:6])
            + (", ..." if len(failed) > 6 else "") + f"; e.g. {ex['message'] or ex['status']}): "
            "a derailment is not hunting and is not counted as a branch")
    if transient:
        warnings.append(
            f"{len(transient)} of {n_cases} runs had not settled by their end (still growing or "
            "decaying: at " + ", ".join(f"{c['speed_m_s']:g} m/s with {_fmt_dist(c['disturbance'])}"
                                        for c in transient[:6])
            + (", ..." if len(transient) > 6 else "") + "): they are neither cycles nor rest "
            "(lengthen --duration)")
    br = attractor_branches(ds) if branches is None else branches
    if not br:
        warnings.append("no settled hunting cycle at any speed of the range: no nonlinear critical "
                        "speed from this sweep (a sweep sees only the cycles its disturbances "
                        "reach; the ramp and continuation of critical-speed find others)")
        return SweepVerdict(float("nan"), "no-hunting", warnings=warnings, derailed=failed,
                            transient=transient, not_run=not_run)
    low = min(br, key=lambda b: min(b["speed_m_s"]))
    v_low = float(min(low["speed_m_s"]))
    if len(low["speed_m_s"]) == 1:
        warnings.append(f"the lowest settled cycle ({v_low:g} m/s) was found at one speed only: "
                        "refine the speed step to see its branch")
    vc = float(linear_critical_speed) if linear_critical_speed is not None else float("nan")
    if v_low <= speeds.min():
        warnings.append(f"a settled cycle already at the lowest speed of the range ({v_low:g} m/s): "
                        f"V_n is at or below it (an upper bound); extend the range down")
        bound = min(v_low, vc) if np.isfinite(vc) else v_low
        return SweepVerdict(float("nan"), "bound", bound, None, warnings, failed, transient,
                            not_run)
    if np.isfinite(vc) and v_low > vc:
        warnings.append(f"the lowest settled cycle ({v_low:g} m/s) lies above the linear critical "
                        f"speed ({vc:.2f} m/s): the equilibrium is unstable from V_c on, so V_n <= V_c "
                        "(an upper bound); no disturbance reached a cycle below V_c (or the Hopf "
                        "bifurcation is supercritical)")
        return SweepVerdict(float("nan"), "bound", vc, None, warnings, failed, transient, not_run)
    below = float(speeds[speeds < v_low].max())
    unsure = [c for c in transient if c["speed_m_s"] == below]
    if unsure:
        warnings.append(f"at {below:g} m/s, the speed below the lowest settled cycle, {len(unsure)} "
                        "run(s) had not settled: the cycle may live there too")
    return SweepVerdict(v_low, "ok", float("nan"), (below, v_low), warnings, failed, transient,
                        not_run)


def sweep_critical_speed(ds, linear_critical_speed: float = float("nan")) -> float:
    """Nonlinear critical speed from a sweep [m/s]: the lowest speed of a branch of settled
    cycles when the sweep brackets it, NaN otherwise (no settled cycle, or only a bound: see
    :func:`sweep_verdict` for the bound and the warnings). Derailed, diverged and transient runs
    never count as hunting.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`constant_speed_sweep`.
    linear_critical_speed : float [m/s]
        V_c (NaN when unknown): a lowest cycle above it gives only a bound.
    """
    return sweep_verdict(ds, linear_critical_speed).speed
