"""The unstable (saddle) cycle between the equilibrium and the stable cycle, by edge tracking.

In a subcritical Hopf range V_n < V < V_c the stable equilibrium and the stable hunting cycle
coexist; the unstable (saddle) periodic orbit between them lies on the boundary of their basins
of attraction (its stable manifold *is* that boundary). Continuation of periodic orbits finds it
with a monodromy matrix (:mod:`railhunt.stability.cycle_continuation`), which fails where the
flow is not smooth enough (dry friction: monodromy errors 0.07-0.42 on the heavy-haul wagon,
``docs/heavy-haul.md``). This module finds it by simulation alone:

1. **Bisection of the disturbance amplitude** (the railway form: True & Jensen; Polach's
   bisection of the initial lateral offset for the nonlinear critical speed): runs started at
   ``x_eq + a e_y`` (``e_y``: the leading wheelset's lateral shift, as the sweep's start
   offsets, :meth:`railhunt.model.Model.initial_state`) either decay to the equilibrium or grow
   to the cycle; a bracket ``a_lo < a* < a_hi`` is halved until ``(a_hi - a_lo) <= tol a_hi``.
   Both bracket runs start within ``tol`` of the basin boundary, so they follow its stable
   manifold onto the saddle cycle and stay near it for about
   ``ln(1 / tol) / ln |mu_u|`` cycles (``mu_u`` its unstable Floquet multiplier) before they part.
2. **Edge tracking** (Skufca, Yorke & Eckhardt, Phys. Rev. Lett. 96 (2006) 174101, "edge of
   chaos"; Schneider, Eckhardt & Yorke, Phys. Rev. Lett. 99 (2007) 034502): from a time ``t*``
   on the lingering window the two states ``x_d(t*)`` (will decay) and ``x_g(t*)`` (will grow)
   span the segment ``x(s) = x_d + s (x_g - x_d)``, ``0 <= s <= 1``, which is bisected the same
   way; the new pair starts on the saddle (the fast stable directions have died out) and
   lingers from ``t = 0``.
3. **Measures on the lingering window**: per-cycle amplitudes ``A_k`` (half the rise from a
   minimum to the next maximum, as :func:`railhunt.assess.envelope.cycle_envelope`) of both
   bracket runs agree while both are near the saddle; they part at the first cycle where
   ``|A_k^d - A_k^g| > separation * max(A_k^d, A_k^g)``. Before that, the window is the run
   of cycles around the one of least envelope change ``|ln A_{k+1} - ln A_{k-1}| / 2`` whose
   amplitudes stay within ``window_tol`` of it. The saddle cycle's amplitude is the median
   of ``A_k`` over the window, for each lateral body; the reported one is the largest wheelset's
   (the quantity of the bifurcation diagrams: half peak-to-peak of the wheelset that moves
   most); its period is the mean spacing of the window's maxima, ``f = 1 / T``.

4. **Toward the stable cycle** (``toward="cycle"``, :func:`saddle_cycle_toward_cycle`): where
   the offset line misses the saddle's stable manifold (near the fold every offset decays) or
   crosses the boundary at a switch of a non-smooth element, the start family is the segment
   ``x(s) = x_e + s (x_c - x_e)`` from the equilibrium to a state ``x_c`` on the stable cycle
   (:func:`stable_cycle_run`: carried down in speed in small steps), which joins the two basins
   and so crosses their boundary; several phases of ``x_c`` are tried in turn
   (:func:`cycle_phase_states`). The sweep's ``toward-cycle:S`` disturbance starts on the same
   segment (:func:`segment_start`), where attractors between the two may lie.

Each run is classified by the existing machinery: :func:`railhunt.assess.regime.classify_regime`
on the run's end (extended one ``duration`` at a time while it has not settled, as the sweep's
runs, :func:`railhunt.stability.bifurcation.bifurcation_diagram`), then by the nearest of the two
reference end amplitudes (the decaying and the growing end of the first bracket). A run that
derails or diverges counts as **grew** (it left the equilibrium's basin; such a run is recorded
in :attr:`SaddleCycle.failed`), never as a crash. No bracket (both ends decay: below the fold,
or a supercritical Hopf point; both grow: above V_c, the equilibrium unstable) is a status, not
an error.

The core (:func:`edge_bisection`, :func:`saddle_cycle_of_flow`) takes any flow
``integrate(x0, duration) -> (t, X, status)``; :func:`saddle_cycle` binds it to a compiled
vehicle model, :func:`saddle_branch` runs it over a speed range.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import INTERRUPTS, InputError, reraise_unless_interrupt

__all__ = ["EdgeRun", "SaddleCycle", "edge_bisection", "lingering_window", "saddle_cycle_of_flow",
           "saddle_cycle_toward_cycle", "cycle_phase_states", "stable_cycle_run", "saddle_cycle",
           "saddle_branch", "saddle_branch_dict", "rest_state", "segment_start", "follow_cycle",
           "FollowedCycle", "OUTCOMES", "FAMILIES"]

#: start families of :func:`saddle_cycle` (``toward``)
FAMILIES = ("offset", "cycle")

#: outcomes of one run
OUTCOMES = ("decayed", "grew", "undecided")


@dataclass(frozen=True)
class EdgeRun:
    """One run of the bisection.

    Attributes
    ----------
    stage : int
        0: the bisection of the start offset; 1, 2, ...: the edge-tracking restarts.
    s : float
        The bisection parameter: the start offset [m] (stage 0) or the fraction along the
        segment between the decaying and the growing state [-] (later stages).
    outcome : str
        ``"decayed"``, ``"grew"`` or ``"undecided"`` (:data:`OUTCOMES`).
    status : str
        The run's status (``"ok"``, ``"derailed"``, ``"diverged"``, ...); a failed run grew.
    end_amplitude : float [m]
        Half peak-to-peak of the observed signal over the last ``window`` of the run.
    duration : float [s]
        Time simulated (extended while the motion had not settled).
    """

    stage: int
    s: float
    outcome: str
    status: str
    end_amplitude: float
    duration: float

    def to_json(self) -> dict:
        return {"stage": self.stage, "s": self.s, "outcome": self.outcome, "status": self.status,
                "end_amplitude_m": self.end_amplitude, "duration_s": self.duration}


@dataclass
class SaddleCycle:
    """The unstable (saddle) cycle at one speed, from basin-boundary bisection.

    Attributes
    ----------
    speed : float [m/s]
    status : str
        ``"ok"`` (measured), ``"no-bracket"`` (both ends of the start-offset bracket reach the
        same attractor: ``reason``), ``"not-measured"`` (bracketed, but the bracket runs did not
        linger long enough to measure a cycle: ``reason``), ``"attractor"`` (a run between the
        bracket ends settled on an oscillation that persisted unchanged for a further
        ``budget``: a third, stable cycle between the rest state and the stable cycle, whose
        amplitude, period and body amplitudes are reported in place of the saddle's;
        ``persistence``).
    bracketed : bool
        Whether the start offsets ``bracket`` enclose the basin boundary.
    amplitude : float [m]
        Half peak-to-peak lateral displacement of the observed body on the saddle cycle (median
        of the per-cycle amplitudes over the lingering window); NaN unless ``status == "ok"``.
    amplitude_spread : float [m]
        Half the range of those per-cycle amplitudes (how flat the window was).
    period : float [s]
    frequency : float [Hz]
    observed : str
        The observed signal (the wheelset that moves most on the window, ``wheelset3.y``).
    body_amplitude : dict of str -> float [m]
        Each lateral body's amplitude on the window.
    bracket : (float, float) [m]
        The last start offsets that decayed and grew (stage 0).
    end_amplitudes : (float, float) [m]
        Half peak-to-peak of the observed signal at the end of the first decaying and growing
        runs: the rest state's residual motion and the stable cycle (for a failed growing
        run, its start offset); NaN without a bracket.
    edge_amplitude : float [m]
        ``"not-measured"`` only: the common amplitude of the last bracket pair over the cycles
        before they parted (median per-cycle amplitude of the observed signal, the start cycle
        left out): where the runs cross the basin boundary, not a periodic orbit.
    reason : str
        Why there is no measure (``"both decayed: below the fold of the cycle branch, or no
        cycle (supercritical)"``, ...), else empty.
    lingering : float [s]
        Time the last bracket pair stayed together (near the saddle) before parting.
    window : (float, float) [s]
        The lingering window of the last stage (times in that stage's runs).
    n_runs : int
    runs : list of EdgeRun
    failed : list of dict
        Runs that derailed or diverged (counted as grown): ``stage``, ``s``, ``status``.
    stages : list of dict
        Per stage: ``amplitude_m``, ``period_s``, ``lingering_s``, ``runs``.
    wall_time : float [s]
    state : numpy.ndarray or None
        The state at the window's middle (on the lingering run): a start for Newton shooting
        or continuation of the saddle cycle (:func:`railhunt.stability.continuation.shoot_periodic_orbit`).
    family : str
        The start family of stage 0: ``"offset"`` (the leading wheelset's start offset about
        the equilibrium; ``bracket`` in m) or ``"cycle"`` (the segment from the equilibrium to a
        state on the stable cycle, :func:`saddle_cycle_toward_cycle`; ``bracket`` is the
        fraction ``s`` along it [-]).
    phase : int
        ``"cycle"`` only: which of the stable cycle's phase states gave the result (0-based).
    attempts : list of dict
        ``"cycle"`` only: one per phase tried, ``phase``, ``status``, ``bracket``,
        ``lingering_s``, ``edge_amplitude_m``, ``amplitude_m``, ``n_runs``.
    cycle_state : numpy.ndarray or None
        ``"cycle"`` only: the last state of the run on the stable cycle at this speed (carried
        to the next lower speed by :func:`saddle_branch`).
    stable_cycle : dict
        ``"cycle"`` only: how the stable cycle was reached, ``speeds_m_s`` (the runs, in
        order), ``found_at_m_s`` (where a start reached it), ``amplitude_m`` (its half
        peak-to-peak at this speed).
    persistence : dict
        Where the measure comes from one run that neither decayed nor grew within the budget
        (no bracket pair parted): that run continued for another budget
        (:func:`_persistence`), ``duration_s``, ``amplitude_start_m`` and ``amplitude_end_m``
        (half peak-to-peak of the observed signal over the end window before and after),
        ``persists``; empty otherwise. A saddle cycle, however weakly unstable, is left in the
        end; an oscillation that stays within ``tol`` is a stable cycle (``"attractor"``).
    """

    speed: float
    status: str
    bracketed: bool
    amplitude: float = float("nan")
    amplitude_spread: float = float("nan")
    period: float = float("nan")
    frequency: float = float("nan")
    observed: str = ""
    body_amplitude: dict = field(default_factory=dict)
    bracket: tuple = (float("nan"), float("nan"))
    end_amplitudes: tuple = (float("nan"), float("nan"))
    edge_amplitude: float = float("nan")
    reason: str = ""
    lingering: float = float("nan")
    window: tuple = (float("nan"), float("nan"))
    n_runs: int = 0
    runs: list = field(default_factory=list, repr=False)
    failed: list = field(default_factory=list)
    stages: list = field(default_factory=list)
    wall_time: float = float("nan")
    state: np.ndarray | None = field(default=None, repr=False)
    family: str = "offset"
    phase: int = -1
    attempts: list = field(default_factory=list)
    cycle_state: np.ndarray | None = field(default=None, repr=False)
    stable_cycle: dict = field(default_factory=dict)
    persistence: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """Plain dict (JSON keys with units)."""
        return {"speed_m_s": self.speed, "status": self.status, "bracketed": self.bracketed,
                "amplitude_m": self.amplitude, "amplitude_spread_m": self.amplitude_spread,
                "period_s": self.period, "frequency_hz": self.frequency,
                "observed": self.observed, "body_amplitude_m": dict(self.body_amplitude),
                "bracket_m": list(self.bracket) if self.family == "offset" else [float("nan")] * 2,
                "bracket_fraction": list(self.bracket) if self.family == "cycle" else None,
                "reason": self.reason,
                "end_amplitudes_m": list(self.end_amplitudes),
                "edge_amplitude_m": self.edge_amplitude,
                "lingering_s": self.lingering, "window_s": list(self.window),
                "n_runs": self.n_runs, "failed_runs": list(self.failed),
                "stages": list(self.stages), "wall_time_s": self.wall_time,
                "family": self.family, "phase": self.phase, "attempts": list(self.attempts),
                "stable_cycle": dict(self.stable_cycle), "persistence": dict(self.persistence)}


# ---------------------------------------------------------------------------------------------
# the generic core: any flow integrate(x0, duration) -> (t [s], X [n_t, n], status)
# ---------------------------------------------------------------------------------------------


class _Traj:
    """A run: sample times, states, status, and its outcome once decided."""

    def __init__(self, t, X, status):
        self.t = np.asarray(t, dtype=float)
        self.X = np.asarray(X, dtype=float)
        self.status = str(status)
        self.outcome = "undecided"
        self.end_amplitude = float("nan")
        self.sign = 0
        self.growing = False
        self.settled_end = False


def _run_extended(integrate, x0, duration, budget, decide):
    """``integrate`` from ``x0`` for ``duration``, continued from its end state one ``duration``
    at a time while ``decide(run)`` is ``"undecided"``, up to ``budget`` [s] in all; the run's
    ``outcome`` is set."""
    t, X, st = integrate(np.asarray(x0, dtype=float), duration)
    ts, Xs, total = [np.asarray(t, float)], [np.asarray(X, float)], duration
    while True:
        tr = _Traj(np.concatenate(ts), np.concatenate(Xs), st)
        tr.outcome = decide(tr)
        if tr.outcome != "undecided" or st != "ok" or total + duration > budget * (1 + 1e-12):
            return tr
        t, X, st = integrate(Xs[-1][-1], duration)
        ts.append(np.asarray(t, float)[1:] + total)
        Xs.append(np.asarray(X, float)[1:])
        total += duration


def _end_trend(tr: _Traj, observe, window):
    """``(settled, trend)`` of the observed motion over the last ``window`` [s]: whether it has
    settled (:func:`railhunt.assess.regime.classify_regime`) and the sign of a significant
    envelope trend (:func:`railhunt.assess.envelope.envelope_trend`: -1 decaying, +1 growing, 0
    none: less than three standard errors, or 0.1 % per cycle)."""
    from ..assess.envelope import envelope_trend
    from ..assess.regime import classify_regime

    keep = tr.t >= tr.t[-1] - window
    if keep.sum() < 16:
        return False, 0
    y = tr.X[keep]
    y = y if y.ndim == 1 else y
    reg = classify_regime(tr.t[keep], y)
    if reg.regime == "stationary":
        return True, -1
    et = envelope_trend(tr.t[keep], y)
    sign = 0
    if np.isfinite(et.per_cycle) and abs(et.per_cycle) > max(3.0 * et.stderr, 1e-3):
        sign = 1 if et.per_cycle > 0 else -1
    return reg.settled, sign


def _end_amplitude(tr: _Traj, observe, window) -> float:
    if tr.status != "ok" or tr.t.size < 2:
        return float("nan")
    keep = tr.t >= tr.t[-1] - window
    return 0.5 * float(np.ptp(observe(tr.X[keep])))


def _persistence(integrate, tr: _Traj, observe, duration: float, window: float,
                 tol: float = 0.01) -> dict:
    """Whether the oscillation a run ended on persists: ``tr`` continued from its last state for
    ``duration`` [s], its observed half peak-to-peak over the end ``window`` [s] before and
    after compared.

    A run that neither decays nor grows within the bisection's budget sits near the saddle
    cycle, whose unstable multiplier takes it away in the end (the more slowly the closer the
    speed is to the fold of the cycle branch), or on a third, stable cycle whose basin the
    family of starts crosses between the two ends. ``persists`` is True when the amplitude after
    the further ``duration`` differs by at most ``tol`` (relative) from the amplitude before.

    ``tr`` is a run of :func:`edge_bisection`, whose ``end_amplitude`` is already the observed
    half peak-to-peak over its end ``window``.

    Returns
    -------
    dict
        ``duration_s`` [s], ``amplitude_start_m``, ``amplitude_end_m`` [m], ``status`` (of the
        continued run), ``tol``, ``persists`` (bool).
    """
    a0 = tr.end_amplitude
    t, X, st = integrate(np.asarray(tr.X[-1], dtype=float), duration)
    a1 = _end_amplitude(_Traj(np.asarray(t, float), np.asarray(X, float), st), observe, window)
    persists = bool(st == "ok" and np.isfinite(a0) and a0 > 0 and np.isfinite(a1)
                    and abs(a1 - a0) <= tol * a0)
    return {"duration_s": float(duration), "amplitude_start_m": float(a0),
            "amplitude_end_m": float(a1), "status": str(st), "tol": float(tol),
            "persists": persists}


def edge_bisection(integrate: Callable, family: Callable, lo: float, hi: float, *,
                   observe: Callable, duration: float, budget: float, window: float,
                   tol: float = 1e-9, max_runs: int = 60, stage: int = 0,
                   references=None, runs: list | None = None, scale: float | None = None):
    """Bisect a one-parameter family of start states across the basin boundary.

    Parameters
    ----------
    integrate : callable
        ``integrate(x0, duration) -> (t [s], X [n_t, n] states, status)``; ``status`` ``"ok"``
        or a failure (a failed run counts as grown).
    family : callable
        ``family(s) -> x0``, the start state for the bisection parameter ``s``.
    lo, hi : float
        Parameters whose runs are expected to decay (``lo``) and to grow (``hi``).
    observe : callable
        ``observe(X) -> y``: the observed signal [m] of an array of states (the largest lateral
        excursion is not needed: any signal that carries the cycle).
    duration, budget, window : float [s]
        Run length, longest extended run, and the end window the outcome is judged on.
    tol : float [-]
        Stop when ``|hi - lo| <= tol * max(|lo|, |hi|, 1e-300)``.
    max_runs : int
        Runs of this call, the two end runs included.
    stage : int
        Recorded in each :class:`EdgeRun`.
    references : (float, float) or None [m]
        End amplitudes of a decayed and a grown run from an earlier stage; None: those of this
        call's end runs.
    runs : list or None
        :class:`EdgeRun` records are appended to it.
    scale : float or None [m]
        The amplitude the first bracket's thresholds compare end amplitudes with (a decayed
        end lies within 10 % of it, a growing small start below half of it); None:
        ``max(|lo|, |hi|)``, the parameter being a start offset [m]. A family whose parameter
        is no amplitude (a fraction along a segment) gives the stable cycle's amplitude.

    Returns
    -------
    dict
        ``status`` (``"ok"``, ``"both-decayed"``, ``"both-grew"``, ``"undecided"`` (an end run
        did not settle), ``lo``, ``hi`` (the final bracket), ``lo_run``, ``hi_run`` (the two
        trajectories, :class:`_Traj`), ``references`` (decayed, grown end amplitudes [m]),
        ``runs`` (count in this call), ``undecided`` (a run near the boundary had not settled
        by ``budget``: the bracket is as tight as the run length allows), ``lingering_run``
        (that run: it stayed near the saddle cycle for the whole budget).
    """
    runs = [] if runs is None else runs
    count = 0
    refs = list(references) if references is not None else None
    sc = max(abs(lo), abs(hi)) if scale is None else float(scale)

    def decide(tr):
        """The outcome of a run: a failed run grew; a run whose envelope still changes
        significantly goes with the sign of that trend (it has left the boundary: towards the
        rest state or the cycle); one within a quarter of the distance between the two
        reference end amplitudes of one of them goes with it; else (settled, or drifting
        slowly, far from both: near the saddle cycle) it is undecided."""
        if tr.status != "ok":
            return "grew"
        tr.end_amplitude = _end_amplitude(tr, observe, window)
        done, sign = _end_trend(_Obs(tr, observe), lambda z: z, window)
        tr.sign = sign
        if refs is None:
            if sign > 0 and not done and tr.end_amplitude <= 0.5 * sc:
                return "growing"  # a small offset that grows: the rest state is unstable
            # an end run of the first bracket: it must settle, or decay to within 10 % of the
            # larger start offset (near V_c the rest state attracts slowly)
            small = sign < 0 and tr.end_amplitude <= 0.1 * sc
            return "settled" if done or small else "undecided"
        a = tr.end_amplitude
        d_d, d_g = abs(a - refs[0]), abs(a - refs[1])
        near = min(d_d, d_g) <= 0.25 * abs(refs[1] - refs[0])
        if sign and not done:
            return "decayed" if sign < 0 else "grew"
        if near:
            return "decayed" if d_d <= d_g else "grew"
        # settled or drifting slowly far from both ends: still on (or near) the saddle cycle
        return "undecided"

    def do(s):
        nonlocal count
        tr = _run_extended(integrate, family(s), duration, budget, decide)
        tr.growing = tr.outcome == "growing"
        tr.settled_end = tr.outcome in ("settled", "growing")
        if tr.settled_end:
            tr.outcome = "undecided"  # (set below: an end run of the first bracket)
        tr.end_amplitude = _end_amplitude(tr, observe, window)
        count += 1
        return tr

    def record(s, tr):
        runs.append(EdgeRun(stage, float(s), tr.outcome, tr.status, tr.end_amplitude,
                            float(tr.t[-1] - tr.t[0]) if tr.t.size else 0.0))

    def result(status, lo, hi, r_lo, r_hi, undecided=False, lingering=None):
        return {"status": status, "lo": lo, "hi": hi, "lo_run": r_lo, "hi_run": r_hi,
                "references": tuple(refs) if refs else (np.nan, np.nan), "runs": count,
                "undecided": undecided, "lingering_run": lingering}

    r_lo, r_hi = do(lo), do(hi)
    if refs is None:
        ok_lo, ok_hi = r_lo.status == "ok", r_hi.status == "ok"
        if not ok_lo:
            # the decaying end failed: both left the equilibrium (a failed run grew)
            r_lo.outcome = "grew"
            r_hi.outcome = "grew" if not ok_hi or r_hi.end_amplitude > 0.1 * sc else "decayed"
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                record(sp, tr)
            return result("both-grew" if r_hi.outcome == "grew" else "reversed", lo, hi, r_lo, r_hi)
        if r_lo.growing:
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                tr.outcome = "grew"
                record(sp, tr)
            return result("both-grew", lo, hi, r_lo, r_hi)
        if not r_lo.settled_end or (ok_hi and not r_hi.settled_end):
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                record(sp, tr)
            return result("undecided", lo, hi, r_lo, r_hi, True)
        a_lo = r_lo.end_amplitude
        # a failed growing end: its start offset stands for the cycle's amplitude
        a_hi = r_hi.end_amplitude if ok_hi else (abs(hi) if scale is None else sc)
        if ok_hi and a_hi <= 0.1 * sc and a_lo <= 0.1 * sc:
            # the larger offset came to rest as well (its end within 10 % of its start offset)
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                tr.outcome = "decayed"
                record(sp, tr)
            return result("both-decayed", lo, hi, r_lo, r_hi)
        if ok_hi and abs(a_hi - a_lo) <= 0.2 * max(a_lo, a_hi):
            # both on one oscillating attractor
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                tr.outcome = "grew"
                record(sp, tr)
            return result("both-grew", lo, hi, r_lo, r_hi)
        if a_lo > a_hi:  # the 'lo' end grew: the family runs the other way
            r_lo.outcome, r_hi.outcome = "grew", "decayed"
            for sp, tr in ((lo, r_lo), (hi, r_hi)):
                record(sp, tr)
            return result("reversed", lo, hi, r_lo, r_hi)
        refs = [float(a_lo), float(a_hi)]
        r_lo.outcome, r_hi.outcome = "decayed", "grew"
    for sp, tr in ((lo, r_lo), (hi, r_hi)):
        record(sp, tr)
    if r_lo.outcome != "decayed" or r_hi.outcome != "grew":
        st = ("both-grew" if r_lo.outcome == "grew" else "both-decayed"
              if r_hi.outcome == "decayed" else "undecided")
        return result(st, lo, hi, r_lo, r_hi, st == "undecided")
    undecided, lingering = False, None
    while abs(hi - lo) > tol * max(abs(lo), abs(hi), 1e-300) and count < max_runs:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        tr = do(mid)
        record(mid, tr)
        if tr.outcome == "undecided":
            undecided, lingering = True, tr  # it stayed near the saddle for the whole budget
            break
        if tr.outcome == "decayed":
            lo, r_lo = mid, tr
        else:
            hi, r_hi = mid, tr
    return result("ok", lo, hi, r_lo, r_hi, undecided, lingering)


class _Obs:
    """A run seen through ``observe``: times ``t`` and the observed signal as ``X``."""

    def __init__(self, tr, observe):
        self.t = tr.t
        self.X = observe(tr.X) if tr.X.size else np.zeros(0)


def _envelope(t, y, prominence):
    """Per-cycle amplitude (half of each rise from a minimum to the next maximum) and the
    maxima's times; extrema of prominence below ``prominence`` [m] are left out."""
    from ..assess.signals import local_maxima

    imax = local_maxima(y, min_prominence=prominence)
    imin = local_maxima(-y, min_prominence=prominence)
    tm, am = [], []
    for i in imax:
        prev = imin[imin < i]
        if prev.size:
            tm.append(t[i])
            am.append(0.5 * (y[i] - y[prev[-1]]))
    return np.array(tm), np.array(am)


def lingering_window(t, y_decay, y_grow, *, separation: float = 0.02, window_tol: float = 0.005,
                     prominence: float = 0.05):
    """The window of cycles on which two bracket runs linger together near the saddle cycle.

    Parameters
    ----------
    t : array_like [s]
        Common sample times of both runs (their shorter length is used).
    y_decay, y_grow : array_like [m]
        Observed signal of the run that decays and of the one that grows.
    separation : float [-]
        The runs part at the first cycle where their amplitudes differ by more than this share
        of the larger.
    window_tol : float [-]
        Cycles whose amplitude lies within this share of the flattest cycle's belong to the
        window.
    prominence : float [-]
        Smallest extremum prominence, relative to the peak-to-peak of ``y_decay`` before the
        runs part (small fast oscillations riding on the cycle add no cycles).

    Returns
    -------
    dict or None
        ``t0``, ``t1`` (window [s]), ``t_part`` (time the runs part [s]), ``amplitude`` (median
        per-cycle amplitude [m]), ``spread`` [m], ``period`` [s] (mean spacing of the maxima),
        ``cycles`` (in the window); when fewer than three cycles precede the parting, only
        ``t_part`` (the first cycle where they differ) and ``amplitude`` NaN; None when either
        run has fewer than three cycles.
    """
    n = min(len(t), len(y_decay), len(y_grow))
    t = np.asarray(t, float)[:n]
    yd = np.asarray(y_decay, float)[:n]
    yg = np.asarray(y_grow, float)[:n]
    p = prominence * max(float(np.ptp(yd)), 1e-300)
    td, ad = _envelope(t, yd, p)
    tg, ag = _envelope(t, yg, p)
    if td.size < 3 or tg.size < 3:
        return None
    common = td <= min(td[-1], tg[-1])
    td, ad = td[common], ad[common]
    ag_i = np.interp(td, tg, ag)
    apart = np.abs(ad - ag_i) > separation * np.maximum(ad, ag_i)
    k_part = int(np.argmax(apart)) if apart.any() else td.size
    t_part = float(td[k_part - 1]) if 0 < k_part < td.size else (
        float(t[-1]) if k_part >= td.size else float(td[0]))
    def partial(tp):
        # no window: the time the runs parted (for a restart) and their common amplitude over
        # the cycles before it, the first (the start) left out
        sel = slice(1, max(2, k_part))
        return {"t_part": tp, "amplitude": float("nan"),
                "edge_amplitude": float(np.median(ad[sel])) if ad.size > 1 else float("nan"),
                "edge_period": (float((td[sel][-1] - td[0]) / (ad[sel].size))
                                if ad.size > 1 else float("nan"))}

    if k_part < 3:
        # parted within three cycles
        return partial(float(td[min(k_part, td.size - 1)]))
    # re-measure with the prominence of the part before the runs parted
    before = t <= t_part
    p = prominence * max(float(np.ptp(yd[before])), 1e-300)
    td, ad = _envelope(t[before], yd[before], p)
    if td.size < 3:
        return partial(t_part)
    la = np.log(np.maximum(ad, 1e-300))
    slope = np.full(ad.size, np.inf)
    slope[1:-1] = 0.5 * np.abs(la[2:] - la[:-2])
    k = int(np.argmin(slope))
    if not np.isfinite(slope[k]):
        k = ad.size // 2
    lo = hi = k
    while lo > 0 and abs(ad[lo - 1] / ad[k] - 1) <= window_tol:
        lo -= 1
    while hi < ad.size - 1 and abs(ad[hi + 1] / ad[k] - 1) <= window_tol:
        hi += 1
    sel = slice(lo, hi + 1)
    # mean spacing of the window's maxima (a median of single spacings would be quantised to
    # the sample step)
    period = float((td[hi] - td[lo]) / (hi - lo)) if hi > lo else float("nan")
    return {"t0": float(td[lo]), "t1": float(td[hi]), "t_part": t_part,
            "amplitude": float(np.median(ad[sel])), "spread": 0.5 * float(np.ptp(ad[sel])),
            "period": period, "cycles": hi - lo + 1, "index": (lo, hi, k)}


def _body_amplitudes(t, X, signals: dict, t0, t1, prominence=0.05):
    """Median per-cycle amplitude of each named signal (state index) over ``[t0, t1]`` [m]."""
    # a little beyond the window's maxima, so its first cycle keeps its minimum
    keep = (t >= t0 - 0.6 * (t1 - t0 + 1e-9) / 2) & (t <= t1)
    out = {}
    for name, idx in signals.items():
        y = X[keep, idx]
        tm, am = _envelope(t[keep], y, prominence * max(float(np.ptp(y)), 1e-300))
        am = am[(tm >= t0) & (tm <= t1)] if tm.size else am
        out[name] = float(np.median(am)) if am.size else 0.5 * float(np.ptp(y))
    return out


def _restart_index(rd, rg, win, gap):
    """Sample index of the edge-tracking restart (see ``restart_gap``); when the runs parted
    within three cycles (no window: a switch of a non-smooth element, stick-slip or flange
    contact, separates them at once), the last sample before they parted where their states
    differ by at most 10 % (past the switch, so the segment between them may cross a smooth
    part of the boundary)."""
    n = min(rd.X.shape[0], rg.X.shape[0])
    t = rd.t[:n]
    d = np.linalg.norm(rg.X[:n] - rd.X[:n], axis=1)
    size = np.maximum(np.linalg.norm(rd.X[:n], axis=1), 1e-300)
    if "t0" not in win:
        cand = np.nonzero((t <= win["t_part"]) & (d <= 0.1 * size) & (d >= gap * size))[0]
        return int(cand[-1]) if cand.size else int(min(np.searchsorted(t, win["t_part"]), n - 1))
    mid = 0.5 * (win["t0"] + win["t1"])
    cand = np.nonzero((t >= mid) & (t <= win["t_part"]) & (d >= gap * size))[0]
    if cand.size:
        return int(cand[0])
    return int(min(np.searchsorted(t, win["t_part"]), n - 1))


def saddle_cycle_of_flow(integrate: Callable, start: Callable, a_lo: float, a_hi: float, *,
                         observe: Callable, signals: dict | None = None, duration: float,
                         budget: float | None = None, window: float | None = None,
                         tol: float = 1e-9, segment_tol: float = 1e-9, refinements: int = 1,
                         max_runs: int = 60, separation: float = 0.02, window_tol: float = 0.005,
                         restart_gap: float = 1e-5, speed: float = float("nan"),
                         scale: float | None = None) -> SaddleCycle:
    """The saddle cycle of any flow between a decaying and a growing start amplitude.

    Parameters
    ----------
    integrate : callable
        ``integrate(x0, duration) -> (t [s], X [n_t, n], status)`` (uniform samples from 0).
    start : callable
        ``start(a) -> x0``: the start state for the disturbance amplitude ``a``.
    a_lo, a_hi : float
        Amplitudes whose runs decay and grow (a bracket of the basin boundary).
    observe : callable
        ``observe(X) -> y [m]``: the signal the bisection and the window use.
    signals : dict of str -> int or None
        Named state indices measured on the window (the lateral bodies); the largest is the
        reported amplitude. None: the observed signal only (``"observed"``).
    duration : float [s]
        Run length; ``budget`` (default ``3 * duration``) the longest extended run;
        ``window`` (default ``duration / 4``) the end window an outcome is judged on.
    tol : float [-]
        Relative width of the start-amplitude bracket at which stage 0 stops.
    segment_tol : float [-]
        Width of the bracket along the segment (of length 1) at which a restart stops.
    refinements : int
        Edge-tracking restarts from the lingering window (0: the amplitude bisection only).
    max_runs : int
        Runs per stage.
    separation, window_tol : float [-]
        See :func:`lingering_window`.
    restart_gap : float [-]
        A restart takes the two states at the first time of the window (after its middle)
        where they differ by at least this share of the state's size: a restart does not
        repeat the integrator's steps, so the two starts must be further apart than its
        error (``rtol``), or both would go the same way.
    speed : float [m/s]
        Recorded in the result.
    scale : float or None [m]
        See :func:`edge_bisection` (None: ``a_lo``, ``a_hi`` are start offsets [m]).

    Returns
    -------
    SaddleCycle
    """
    t_start = time.perf_counter()
    budget = 3.0 * duration if budget is None else float(budget)
    window = 0.25 * duration if window is None else float(window)
    if not (a_hi > a_lo):
        raise InputError("a_hi", a_hi, f"an amplitude above a_lo = {a_lo!r}")
    runs: list = []
    res = edge_bisection(integrate, start, a_lo, a_hi, observe=observe, duration=duration,
                         budget=budget, window=window, tol=tol, max_runs=max_runs, stage=0,
                         runs=runs, scale=scale)
    out = SaddleCycle(speed, "no-bracket", False, bracket=(float(res["lo"]), float(res["hi"])),
                      runs=runs)

    def finish():
        out.n_runs = len(runs)
        out.failed = [{"stage": r.stage, "s": r.s, "status": r.status} for r in runs
                      if r.status != "ok"]
        out.wall_time = time.perf_counter() - t_start
        return out

    st = res["status"]
    if st != "ok":
        out.reason = {
            "both-decayed": "both start offsets decay to the equilibrium: below the fold of the "
                            "cycle branch, no cycle in reach, or a supercritical Hopf point",
            "both-grew": "both start offsets leave the equilibrium: it is unstable (above the "
                         "linear critical speed V_c) or its basin is smaller than the lower offset",
            "reversed": "the smaller offset grew and the larger decayed: no single basin "
                        "boundary between them",
            "undecided": "an end run had not settled within the run budget",
        }.get(st, st)
        return finish()
    out.bracketed = True
    refs = res["references"]
    out.end_amplitudes = (float(refs[0]), float(refs[1]))
    stages = []
    win = None
    x_d = x_g = None
    for stage in range(refinements + 1):
        if stage > 0:
            if res.get("lingering_run") is not None:
                break  # a run already stayed near the saddle for the whole budget
            k = _restart_index(res["lo_run"], res["hi_run"], win, restart_gap)
            x_d, x_g = res["lo_run"].X[k].copy(), res["hi_run"].X[k].copy()
            seg = (lambda xd, xg: (lambda s: xd + s * (xg - xd)))(x_d, x_g)
            nxt = edge_bisection(integrate, seg, 0.0, 1.0, observe=observe, duration=duration,
                                 budget=budget, window=window, tol=segment_tol,
                                 max_runs=max_runs, stage=stage, references=refs, runs=runs)
            if nxt["status"] != "ok":
                break  # keep the previous stage's measure
            res = nxt
        rd, rg = res["lo_run"], res["hi_run"]
        if res.get("lingering_run") is not None:
            # a run that neither decayed nor grew within the budget: measured on its own
            rd = rg = res["lingering_run"]
            res = dict(res, lo_run=rd, hi_run=rd)
        w = lingering_window(rd.t, observe(rd.X), observe(rg.X), separation=separation,
                             window_tol=window_tol)
        measured = w is not None and np.isfinite(w["amplitude"])
        stages.append({"stage": stage, "runs": sum(1 for r in runs if r.stage == stage),
                       "undecided": bool(res["undecided"]),
                       "parted_s": float(w["t_part"]) if w is not None else float("nan"),
                       "amplitude_m": w["amplitude"] if measured else float("nan"),
                       "period_s": w["period"] if measured else float("nan"),
                       "cycles": w["cycles"] if measured else 0})
        if not measured:
            if w is not None and stage < refinements and (win is None or "t0" not in win):
                win = w  # no window yet: restart past the parting (see _restart_index)
                continue
            break  # keep the previous stage's measure, if any
        win, last = w, res
    if win is None or "t0" not in win:
        out.status = "not-measured"
        tp = win["t_part"] if win is not None else float("nan")
        if w is not None and "edge_amplitude" in w:
            out.edge_amplitude = w["edge_amplitude"]
        elif win is not None:
            out.edge_amplitude = win.get("edge_amplitude", float("nan"))
        out.reason = ("the bracket runs parted within three cycles"
                      + (f" (at {tp:.2f} s)" if np.isfinite(tp) else "")
                      + ": the boundary along the start offsets is a switch of a non-smooth "
                      "element (stick-slip, flange contact) or the bisection did not get close "
                      "enough, not the stable manifold of a saddle cycle the runs follow")
        out.stages = stages
        return finish()
    rd = last["lo_run"]
    kmid = int(min(np.searchsorted(rd.t, 0.5 * (win["t0"] + win["t1"])), rd.X.shape[0] - 1))
    out.state = rd.X[kmid].copy()
    sig = signals or {}
    if sig:
        amps = _body_amplitudes(rd.t, rd.X, sig, win["t0"], win["t1"])
        body = max(amps, key=amps.get)
        amp = amps[body]
    else:
        amps, body, amp = {}, "observed", win["amplitude"]
    if not (np.isfinite(win["period"]) and win["period"] > 0 and np.isfinite(amp) and amp > 0):
        # the runs stayed together, but not on an oscillation (at rest or on a slow drift):
        # nothing periodic to report
        out.status = "not-measured"
        out.edge_amplitude = float(win["amplitude"]) if np.isfinite(win["amplitude"]) else float(amp)
        out.reason = ("the bracket runs stayed together on no oscillation (period "
                      f"{win['period']:.3g} s, amplitude {amp:.3g} m): a slow drift or the rest "
                      "state, not a saddle cycle")
        out.stages = stages
        return finish()
    out.status = "ok"
    if last.get("lingering_run") is not None:
        # the measure is one run that stayed for the whole budget: a saddle, or a third cycle?
        out.persistence = _persistence(integrate, last["lingering_run"], observe, budget, window)
        if out.persistence["persists"]:
            p = out.persistence
            out.status = "attractor"
            out.reason = (f"a run between the bracket ends settled on an oscillation of "
                          f"{p['amplitude_start_m'] * 1e3:.3g} mm that was "
                          f"{p['amplitude_end_m'] * 1e3:.3g} mm after a further "
                          f"{p['duration_s']:g} s: a third, stable cycle between the rest state "
                          "and the stable cycle (its basin crosses the family of starts), not "
                          "the saddle")
    out.amplitude = float(amp)
    out.amplitude_spread = float(win["spread"] * (amp / win["amplitude"]) if win["amplitude"] > 0
                                 else win["spread"])
    out.period = float(win["period"])
    out.frequency = 1.0 / out.period if out.period > 0 else float("nan")
    out.observed = body
    out.body_amplitude = amps
    out.lingering = float(win["t_part"])
    out.window = (float(win["t0"]), float(win["t1"]))
    out.stages = stages
    return finish()


def cycle_phase_states(t, X, observe: Callable, phases: int = 3) -> list:
    """States spread over the last period of a run that has settled on a cycle.

    Parameters
    ----------
    t : array_like [s]
        Sample times of the run.
    X : array_like
        States ``[n_t, n]``.
    observe : callable
        ``observe(X) -> y [m]``, the signal whose maxima give the period.
    phases : int
        How many states.

    Returns
    -------
    list of numpy.ndarray
        ``phases`` states at ``t_end - k T / phases``, ``k = 0 .. phases - 1`` (``T``: mean
        spacing of the maxima over the run's last quarter; the last quarter's length when
        fewer than two maxima lie there), the run's last state first.
    """
    t = np.asarray(t, float)
    X = np.asarray(X, float)
    keep = t >= t[-1] - 0.25 * (t[-1] - t[0])
    y = observe(X[keep])
    tm, _ = _envelope(t[keep], y, 0.05 * max(float(np.ptp(y)), 1e-300))
    T = float((tm[-1] - tm[0]) / (tm.size - 1)) if tm.size >= 2 else 0.25 * (t[-1] - t[0])
    out = []
    for k in range(max(1, int(phases))):
        i = int(np.clip(np.searchsorted(t, t[-1] - k * T / max(1, int(phases))), 0, t.size - 1))
        out.append(X[i].copy())
    return out


def saddle_cycle_toward_cycle(integrate: Callable, rest, cycle_states, *, observe: Callable,
                              cycle_amplitude: float, duration: float, s_lo: float = 0.0,
                              speed: float = float("nan"), **kwargs) -> SaddleCycle:
    """The saddle cycle by bisection along the segment from the equilibrium to the stable cycle.

    Where the start-offset line misses the saddle's stable manifold (near the fold the boundary
    crosses it beyond the largest sensible offset, or at a dry-friction switch), the segment
    ``x(s) = x_e + s (x_c - x_e)``, ``0 <= s <= 1``, from the equilibrium ``x_e`` (decays) to a
    state ``x_c`` on the stable cycle (stays on it) joins the two basins, so it crosses their
    boundary somewhere. :func:`saddle_cycle_of_flow` bisects ``s`` there, then measures and
    restarts as for the offset. The crossing point depends on the cycle's phase at ``x_c``:
    the states ``cycle_states`` are tried in turn until one gives a measured cycle
    (``status == "ok"``); otherwise the result is a third, stable cycle found on the way
    (``"attractor"``), else the one whose bracket runs stayed together longest.

    Parameters
    ----------
    integrate : callable
        ``integrate(x0, duration) -> (t [s], X [n_t, n], status)``.
    rest : array_like
        The equilibrium state ``x_e``.
    cycle_states : sequence of array_like
        States on the stable cycle (:func:`cycle_phase_states`), tried in order.
    observe : callable
        ``observe(X) -> y [m]``.
    cycle_amplitude : float [m]
        Half peak-to-peak of the observed signal on the stable cycle: the scale of the first
        bracket's thresholds (:func:`edge_bisection`'s ``scale``).
    duration : float [s]
    s_lo : float [-]
        The lower end of the segment parameter (0: the equilibrium itself).
    speed : float [m/s]
    **kwargs
        Passed to :func:`saddle_cycle_of_flow` (``signals``, ``tol``, ``segment_tol``,
        ``refinements``, ``budget``, ...).

    Returns
    -------
    SaddleCycle
        ``family = "cycle"``, ``bracket`` the fractions ``s`` [-], ``phase`` the state used,
        ``attempts`` every phase tried; ``n_runs``, ``runs`` and ``wall_time`` over all of them.
    """
    t_start = time.perf_counter()
    rest = np.asarray(rest, dtype=float)
    if not (np.isfinite(cycle_amplitude) and cycle_amplitude > 0):
        raise InputError("cycle_amplitude", cycle_amplitude, "a positive amplitude in m")
    if len(cycle_states) == 0:
        raise InputError("cycle_states", [], "at least one state on the stable cycle")
    best, attempts, runs = None, [], []

    def rank(r):
        # a measured cycle first, then a third (stable) cycle found on the way, then a
        # bracket whose runs stayed together longest
        return (r.status == "ok", r.status == "attractor", r.bracketed,
                r.lingering if np.isfinite(r.lingering) else -1.0,
                max((float(np.nan_to_num(g.get("parted_s", -1.0), nan=-1.0))
                     for g in r.stages), default=-1.0))

    for j, xc in enumerate(cycle_states):
        xc = np.asarray(xc, dtype=float)
        fam = (lambda xe, xc: (lambda s: xe + s * (xc - xe)))(rest, xc)
        r = saddle_cycle_of_flow(integrate, fam, float(s_lo), 1.0, observe=observe,
                                 duration=duration, speed=speed, scale=cycle_amplitude, **kwargs)
        r.family, r.phase = "cycle", j
        if r.status == "no-bracket" and r.reason.startswith("both start offsets decay"):
            r.reason = ("the start on the stable cycle (s = 1) decays as well: no stable cycle "
                        "at this speed (the state given was a slow transient, as below the fold "
                        "of the cycle branch)")
        elif r.status == "no-bracket" and r.reason.startswith("both start offsets leave"):
            r.reason = ("the start at the equilibrium's end of the segment leaves it as well: "
                        "the equilibrium is unstable (above V_c)")
        runs += r.runs
        attempts.append({"phase": j, "status": r.status, "bracket": list(r.bracket),
                         "lingering_s": r.lingering, "edge_amplitude_m": r.edge_amplitude,
                         "amplitude_m": r.amplitude, "n_runs": r.n_runs,
                         "parted_s": [g.get("parted_s") for g in r.stages]})
        if best is None or rank(r) > rank(best):
            best = r
        if r.status == "ok" or (r.status == "no-bracket" and "s = 1" in r.reason):
            break  # measured, or no stable cycle at all (every phase would decay alike)
    best.attempts = attempts
    best.runs = runs
    best.n_runs = len(runs)
    best.failed = [{"stage": x.stage, "s": x.s, "status": x.status} for x in runs
                   if x.status != "ok"]
    best.wall_time = time.perf_counter() - t_start
    return best


# ---------------------------------------------------------------------------------------------
# a compiled vehicle model
# ---------------------------------------------------------------------------------------------


def _model_flow(model, rtol=1e-8, atol=1e-11):
    """``integrate(x0, duration)`` of a model at its current speed (states on the layout)."""
    from ..simulate.result import simulate

    names = model.layout.names

    def integrate(x0, duration):
        r = simulate(model, duration, x0=x0, outputs=False, rtol=rtol, atol=atol)
        X = np.column_stack([r.state(n) for n in names]) if r.time.size else np.zeros((0, len(names)))
        return r.time, X, r.status.label

    return integrate


def _largest_wheelset_signal(model) -> Callable:
    """``observe(X) -> y [m]``: the lateral displacement of the wheelset that moves most in ``X``
    (:func:`railhunt.stability.cycle_continuation.largest_wheelset`), the bifurcation diagrams'
    quantity; ``X`` one state or states ``[n_t, n]``."""
    from .cycle_continuation import largest_wheelset

    def observe(X):
        X = np.atleast_2d(X)
        return X[:, largest_wheelset(model, X)]

    return observe


def _on_cycle_run(flow, x0, observe, duration, budget, threshold):
    """A run from ``x0`` for ``duration`` [s], extended up to ``budget`` while its observed
    envelope still changes; ``(run, on_cycle)``: whether it ended on an oscillation above
    ``threshold`` [m] half peak-to-peak. A run still decaying slowly at the budget counts as on
    the cycle (near the fold a state carried from a faster cycle relaxes slowly onto the slower
    one); the bisection's end run from it (``s = 1``) decides whether it stays."""
    window = 0.25 * duration

    def decide(tr):
        if tr.status != "ok":
            return "failed"
        done, sign = _end_trend(_Obs(tr, observe), lambda z: z, window)
        tr.sign, tr.settled_end = sign, done
        return "settled" if done or sign == 0 else "undecided"

    tr = _run_extended(flow, x0, duration, budget, decide)
    tr.end_amplitude = _end_amplitude(tr, observe, window)
    on = tr.status == "ok" and np.isfinite(tr.end_amplitude) and tr.end_amplitude > threshold
    return tr, on


def stable_cycle_run(model, speed: float, *, x0=None, x0_speed: float | None = None,
                     x_base=None, disturbance: float | None = None, settle: float = 8.0,
                     speed_step: float = 0.02, carry_step: float = 0.0025, max_steps: int = 8,
                     rtol: float = 1e-8, atol: float = 1e-11):
    """A run on the stable (large) hunting cycle at ``speed``, the cycle carried down in speed
    where the start offset does not reach it there.

    The run at ``speed`` starts from ``x0`` (a state on the cycle at a nearby speed) or, without
    one, from ``x_base`` plus the offset ``disturbance`` of the leading wheelset
    (:meth:`railhunt.model.Model.initial_state`). Where that start does not end on a cycle
    (near the fold the offset start lies in the equilibrium's basin), the offset start is run at
    ``speed (1 + speed_step)^k``, ``k = 1, 2, ...`` up to ``max_steps``, until one ends on a
    cycle. A cycle is carried from the speed where it was found (or ``x0_speed``) to ``speed``
    in steps of at most ``carry_step * speed``, a run of ``settle`` seconds each from the
    previous run's end (the speed-reducing method in steps: near the fold the stable cycle's
    basin is thin, and a state of the cycle 1 % faster can lie outside it).

    Parameters
    ----------
    model : railhunt.model.Model
    speed : float [m/s]
    x0 : array_like or None
        A state on (or near) the stable cycle.
    x0_speed : float or None [m/s]
        The speed of ``x0``'s cycle (None: ``speed``).
    x_base : array_like or None
        The state the offset is added to (None: zeros).
    disturbance : float or None [m]
        Start offset (None: :meth:`railhunt.model.Model.default_disturbance`).
    settle : float [s]
        Each run's length, extended up to three times while its envelope still changes.
    speed_step : float [-]
        Relative speed step of the search upwards.
    carry_step : float [-]
        Largest relative speed step of the carrying down.
    max_steps : int
        Steps of the search upwards.
    rtol, atol : float
        Integrator tolerances.

    Returns
    -------
    (run, info)
        ``run``: the last run, with ``t`` [s], ``X`` (states), ``status``, ``end_amplitude``
        [m] (half peak-to-peak of the wheelset that moves most over its last quarter), or None
        when no cycle was found or it did not survive the carrying down; ``info``: dict with
        ``speeds_m_s`` (the speeds run, in order), ``found_at_m_s``, ``reason``.
    """
    m = model.copy().set_speed(speed)
    observe = _largest_wheelset_signal(m)

    a = m.default_disturbance() if disturbance is None else float(disturbance)
    base = np.zeros(m.layout.size) if x_base is None else np.asarray(x_base, float)
    thr = 0.1 * a  # a cycle: above a tenth of the nominal offset (the rest state's residual is far below)
    info = {"speeds_m_s": [], "found_at_m_s": float("nan"), "reason": ""}

    def at(v, start):
        info["speeds_m_s"].append(float(v))
        return _on_cycle_run(_model_flow(m.copy().set_speed(v), rtol, atol), start, observe,
                             settle, 3.0 * settle, thr)

    def carry(v_from, tr):
        """From ``tr``'s end at ``v_from`` down to ``speed`` in steps of ``carry_step``."""
        n = max(0, int(np.ceil(abs(v_from - speed) / (carry_step * speed) - 1e-9)))
        for v in np.linspace(v_from, speed, n + 1)[1:]:
            tr, on = at(v, tr.X[-1])
            if not on:
                info["reason"] = (f"the stable cycle carried down from {v_from:g} m/s was lost "
                                  f"at {v:g} m/s (below the fold of its branch)")
                return None
        return tr

    if x0 is not None:
        v0 = speed if x0_speed is None else float(x0_speed)
        tr, on = at(v0, np.asarray(x0, float))
        if on:
            info["found_at_m_s"] = v0
            out = carry(v0, tr)
            if out is not None:
                return out, info
    ladder = [speed * (1.0 + speed_step) ** k for k in range(0, int(max_steps) + 1)]
    for k, v in enumerate(ladder):
        if k == 0 and x0 is not None and (x0_speed is None or x0_speed == speed):
            continue
        tr, on = at(v, m.initial_state(a, base))
        if on:
            info["found_at_m_s"] = float(v)
            break
    else:
        info["reason"] = (f"no start offset of {a * 1e3:g} mm ended on a cycle from "
                          f"{speed:g} up to {ladder[-1]:g} m/s")
        return None, info
    out = carry(float(v), tr)
    return out, info


@dataclass
class FollowedCycle:
    """A stable cycle followed in speed by simulation (:func:`follow_cycle`).

    Attributes
    ----------
    speeds : list of float [m/s]
        The speeds where the cycle was found, in the order followed.
    amplitudes : list of float [m]
        Half peak-to-peak of the wheelset that moves most over each run's last quarter (the
        bifurcation diagrams' quantity).
    observed : list of str
        That wheelset at each speed.
    frequencies : list of float [Hz]
        Mean spacing of the observed maxima over the last quarter, inverted.
    wheelset_amplitudes : list of dict
        Every wheelset's half peak-to-peak [m] at each speed (which bogie carries the cycle).
    settled : list of bool
        Whether each run had settled at its end (a run near a fold may still relax slowly).
    status : str
        ``"ok"`` (followed over every speed asked), ``"lost"`` (at ``lost_at``: ``reason``),
        ``"no-cycle"`` (the start did not end on a cycle) or ``"interrupted"``.
    lost_at : float [m/s]
        The first speed where the cycle was not found (NaN when followed to the end).
    reason : str
        Why it was lost: decayed to rest, jumped to another attractor (with the amplitude it
        ended at), or the run failed.
    states : list of numpy.ndarray
        Each speed's last state (on the cycle at that speed); :attr:`end_state` is the last
        of them (to follow it on), None when there is none.
    wall_time : float [s]
    """

    speeds: list = field(default_factory=list)
    amplitudes: list = field(default_factory=list)
    observed: list = field(default_factory=list)
    frequencies: list = field(default_factory=list)
    wheelset_amplitudes: list = field(default_factory=list)
    settled: list = field(default_factory=list)
    status: str = "ok"
    lost_at: float = float("nan")
    reason: str = ""
    states: list = field(default_factory=list, repr=False)
    wall_time: float = 0.0

    @property
    def end_state(self) -> np.ndarray | None:
        """The last state on the cycle (None when the start did not reach one)."""
        return self.states[-1] if self.states else None

    def to_json(self) -> dict:
        """Plain dict (speeds in m/s, amplitudes in m)."""
        return {"speed_m_s": [float(v) for v in self.speeds],
                "amplitude_m": [float(a) for a in self.amplitudes],
                "observed": list(self.observed),
                "frequency_hz": [float(f) for f in self.frequencies],
                "wheelset_amplitude_m": [{k: float(v) for k, v in d.items()}
                                         for d in self.wheelset_amplitudes],
                "settled": [bool(x) for x in self.settled], "status": self.status,
                "lost_at_m_s": float(self.lost_at), "reason": self.reason,
                "wall_time_s": float(self.wall_time)}


def follow_cycle(model, x0, speeds, *, settle: float = 15.0, max_change: float = 0.25,
                 threshold: float = 5e-4, rtol: float = 1e-8, atol: float = 1e-11,
                 progress: Callable | None = None) -> FollowedCycle:
    """Follow a stable hunting cycle in speed by simulation: natural-parameter continuation
    with a run as the corrector (the speed-reducing method in steps, Polach's and True's
    constant-speed runs from the previous speed's end state).

    Continuation of periodic orbits with a monodromy matrix
    (:mod:`railhunt.stability.cycle_continuation`) follows a cycle past its folds, stable or
    not, but needs a flow smooth enough for the monodromy matrix (not the dry friction of a
    three-piece bogie); this follows only the stable part, by simulation, and so works with
    any flow. At ``speeds[0]`` the run starts from ``x0``; at each next speed from the previous
    run's end state. Each run lasts ``settle`` [s], extended up to three times while its
    envelope still changes. The start must settle on a cycle (a run from ``x0`` still decaying
    at the end of its budget is not on one: near the saddle a start lingers and decays slowly).
    The cycle is **lost** at the first speed where the run fails
    (derails, diverges), ends below ``threshold`` (decayed to rest), or ends with an amplitude
    that differs from the previous speed's by more than ``max_change`` of it: settled, it
    jumped to another attractor (from seed 000's small ring to the large one, say); still
    changing, it is leaving the cycle (just past a fold the motion lingers near the cycle's
    ghost and decays slowly). The cycle's last speed lies within one step of the fold. A
    switch to another attractor of about the same amplitude (the other bogie, say) is not
    seen: ``observed`` and ``wheelset_amplitudes`` show which wheelset carries it.

    Parameters
    ----------
    model : railhunt.model.Model
        On its steady track case.
    x0 : array_like
        A state on (or near) the cycle at ``speeds[0]`` (e.g. from
        :func:`segment_start`, :func:`stable_cycle_run`, or a sweep run's end).
    speeds : array_like [m/s]
        The speeds to follow it over, in order (up or down; steps small enough that the
        cycle's amplitude changes by much less than ``max_change`` per step).
    settle : float [s]
        Run length.
    max_change : float [-]
        Largest relative change of the amplitude from one speed to the next on one cycle.
    threshold : float [m]
        Half peak-to-peak below which a run has decayed to rest (0.5 mm: half the ramp's
        hunting threshold; a dry-friction wagon's rest state keeps a residual of up to 0.2 mm).
    rtol, atol : float
        Integrator tolerances.
    progress : callable or None
        Called with each speed [m/s] once its run is done.

    Returns
    -------
    FollowedCycle
    """
    from .. import quantities as Q

    speeds = [Q.speed(float(v), "speeds") for v in np.atleast_1d(np.asarray(speeds, float))]
    if not speeds:
        raise InputError("speeds", speeds, "at least one speed in m/s")
    if not 0.0 < max_change < 1.0:
        raise InputError("max_change", max_change, "a relative change between 0 and 1")
    if not threshold > 0.0:
        raise InputError("threshold", threshold, "a positive amplitude in m")
    settle = Q.duration(settle, "settle")
    if getattr(model, "on_route", False):
        raise InputError("model", "on a route", "a model on its steady track case (the cycle is "
                         "a periodic orbit of the autonomous flow)")
    t_start = time.perf_counter()
    m = model.copy()
    observe = _largest_wheelset_signal(m)
    wheelsets = {w: m.layout.index(f"{w}.y") for w in m.wheelset_names if f"{w}.y" in m.layout}
    out = FollowedCycle()
    x = np.asarray(x0, float)
    try:
        for k, v in enumerate(speeds):
            mv = m.copy().set_speed(v)
            tr, _ = _on_cycle_run(_model_flow(mv, rtol, atol), x, observe, settle, 3.0 * settle,
                                  threshold)
            a = float(tr.end_amplitude)
            why = ""
            decaying = not tr.settled_end and tr.sign < 0
            if tr.status != "ok":
                why = f"the run ended {tr.status}"
            elif not (np.isfinite(a) and a > threshold):
                why = "decayed to rest"
            elif decaying and not out.amplitudes:
                why = (f"still decaying at the end of {tr.t[-1] - tr.t[0]:.0f} s ({a * 1e3:.3g} "
                       "mm): not on a cycle")
            elif out.amplitudes and abs(a - out.amplitudes[-1]) > max_change * out.amplitudes[-1]:
                was = f"{out.amplitudes[-1] * 1e3:.3g} mm at {out.speeds[-1]:g} m/s"
                why = (f"jumped to another attractor ({a * 1e3:.3g} mm against {was})"
                       if tr.settled_end else
                       f"left the cycle: still {'decaying' if a < out.amplitudes[-1] else 'growing'}"
                       f" at the end of {tr.t[-1] - tr.t[0]:.0f} s ({a * 1e3:.3g} mm against {was})")
            if why:
                out.status = "lost" if out.speeds else "no-cycle"
                out.lost_at, out.reason = float(v), why
                break
            keep = tr.t >= tr.t[-1] - 0.25 * (tr.t[-1] - tr.t[0])
            amps = {w: 0.5 * float(np.ptp(tr.X[keep, i])) for w, i in wheelsets.items()}
            y = observe(tr.X[keep])
            tm, _ = _envelope(tr.t[keep], y, 0.05 * max(float(np.ptp(y)), 1e-300))
            out.speeds.append(float(v))
            out.amplitudes.append(a)
            out.observed.append(max(amps, key=amps.get) if amps else "")
            out.frequencies.append(float((tm.size - 1) / (tm[-1] - tm[0])) if tm.size >= 2
                                   else float("nan"))
            out.wheelset_amplitudes.append(amps)
            out.settled.append(bool(tr.settled_end))
            out.states.append(tr.X[-1].copy())
            x = tr.X[-1]
            if progress is not None:
                progress(float(v))
    except INTERRUPTS as exc:  # Ctrl-C: the speeds followed so far
        reraise_unless_interrupt(exc)
        out.status = "interrupted"
    out.wall_time = time.perf_counter() - t_start
    return out


def rest_state(model) -> np.ndarray:
    """The state the start offsets and segments are taken about: the equilibrium at the model's
    speed on a curve (:func:`railhunt.stability.equilibrium.find_equilibrium`, the curving
    equilibrium, as the ramp starts: the best state found, when finite, since with dry friction
    Newton may stop short of its tolerance), zeros on tangent track."""
    x = np.zeros(model.layout.size)
    if model.track.curvature != 0.0:
        from .equilibrium import find_equilibrium

        eq = find_equilibrium(model)
        if np.all(np.isfinite(eq.x)):
            x = np.asarray(eq.x, float)
    return x


def segment_start(model, fraction: float, *, settle: float = 8.0, rtol: float = 1e-8,
                  atol: float = 1e-11):
    """A start state on the segment from the equilibrium to the stable hunting cycle:
    ``x(s) = x_e + s (x_c - x_e)`` (the family of ``saddle_cycle(toward="cycle")``), for a
    sweep run that is to reach the attractors *between* the rest state and the stable cycle
    (seed 000's "small ring" beside the "large ring", whose basin offsets about the rest state
    reach only by chance).

    ``x_e`` is :func:`rest_state`; ``x_c`` the last state of :func:`stable_cycle_run` at the
    model's speed from the default offset about ``x_e`` (the cycle found up to 17 % faster and
    carried down in 0.25 % steps where the offset does not reach it at this speed). Its runs
    last ``settle``, up to three times that while their envelope still changes: near the fold
    an offset run that decays slowly past the saddle is still far from rest after a short
    budget and would be taken for the cycle, so ``settle`` should be at least the sweep's run
    length.

    Parameters
    ----------
    model : railhunt.model.Model
        At its speed, on its steady track case.
    fraction : float [-]
        ``s``, strictly between 0 (the equilibrium) and 1 (the state on the stable cycle).
    settle : float [s]
        Run length of :func:`stable_cycle_run`.
    rtol, atol : float
        Integrator tolerances of those runs.

    Returns
    -------
    (x0, info)
        ``x0``: the start state (numpy array on the model's layout), or None when there is no
        stable cycle at this speed (below the fold of its branch); ``info``: dict with
        ``cycle_amplitude_m`` (half peak-to-peak of the wheelset that moves most on the stable
        cycle, NaN without one), ``found_at_m_s`` and ``reason`` (why there is no start).
    """
    if not 0.0 < float(fraction) < 1.0:
        raise InputError("fraction", fraction, "a fraction of the segment strictly between 0 "
                         "(the equilibrium) and 1 (the stable cycle)")
    x_e = rest_state(model)
    run, info = stable_cycle_run(model, model.speed, x_base=x_e, settle=settle, rtol=rtol,
                                 atol=atol)
    out = {"found_at_m_s": info["found_at_m_s"], "reason": info["reason"],
           "cycle_amplitude_m": float(run.end_amplitude) if run is not None else float("nan")}
    if run is None:
        return None, out
    return x_e + float(fraction) * (run.X[-1] - x_e), out


def saddle_cycle(model, speed: float, *, a_lo: float | None = None, a_hi: float | None = None,
                 base: str = "equilibrium", duration: float = 30.0, budget: float | None = None,
                 tol: float = 1e-9, segment_tol: float = 1e-9, refinements: int = 1,
                 max_runs: int = 60, rtol: float = 1e-8, atol: float = 1e-11,
                 toward: str = "offset", cycle_state=None, cycle_speed: float | None = None,
                 phases: int = 3, speed_step: float = 0.02) -> SaddleCycle:
    """The unstable (saddle) hunting cycle of a vehicle at one speed, by bisection of the start
    offset and edge tracking (module docstring).

    Parameters
    ----------
    model : railhunt.model.Model
        On its steady track case (an autonomous flow; a model on a route is refused).
    speed : float [m/s]
    a_lo, a_hi : float or None [m]
        Start offsets of the leading wheelset that decay and grow. Defaults: 0.1 mm and
        :meth:`railhunt.model.Model.default_disturbance` (8 mm, less where that would put the
        wheelset onto its flange), the nominal offset of the sweep and the ramp.
    base : {"equilibrium", "zeros"}
        The state the offset is added to: the equilibrium at this speed
        (:func:`railhunt.stability.equilibrium.find_equilibrium`: the curving equilibrium on a
        curve, as the ramp starts; zeros on tangent track) or the centred state (the sweep's
        start).
    duration : float [s]
        Run length (extended up to ``budget``, default ``3 * duration``, while a run has not
        settled).
    tol, segment_tol, refinements, max_runs : see :func:`saddle_cycle_of_flow`
    rtol, atol : float
        Tolerances of the adaptive integrator (tighter than the sweep's: the runs must follow
        the boundary for ``ln(1/tol)`` unstable e-foldings).
    toward : {"offset", "cycle"}
        The start family. ``"offset"``: the leading wheelset's start offset between ``a_lo``
        and ``a_hi``. ``"cycle"``: the segment from the equilibrium to a state on the stable
        cycle at this speed (:func:`saddle_cycle_toward_cycle`), for speeds where the offset
        line misses the saddle's stable manifold (near the fold); the cycle comes from
        ``cycle_state`` or is carried down in speed (:func:`stable_cycle_run`, runs of
        ``duration``).
    cycle_state : array_like or None
        ``"cycle"``: a state on (or near) the stable cycle, e.g. at a slightly higher speed
        (:attr:`SaddleCycle.cycle_state` of that speed).
    cycle_speed : float or None [m/s]
        ``"cycle"``: the speed of ``cycle_state``'s cycle (None: ``speed``); the cycle is carried
        from there in steps of 0.25 % (:func:`stable_cycle_run`).
    phases : int
        ``"cycle"``: how many states over the stable cycle's last period are tried, in turn,
        until one gives a measured cycle.
    speed_step : float [-]
        ``"cycle"``: relative speed step of :func:`stable_cycle_run`.

    Returns
    -------
    SaddleCycle
        ``observed`` is the wheelset that moves most on the window, ``amplitude`` its half
        peak-to-peak (the bifurcation diagrams' quantity); every lateral body in
        ``body_amplitude``. ``"cycle"`` without a stable cycle: status ``"no-bracket"``, the
        reason why.
    """
    from .. import quantities as Q

    speed = Q.speed(speed, "speed")
    if base not in ("equilibrium", "zeros"):
        raise InputError("base", base, "'equilibrium' or 'zeros'")
    if toward not in FAMILIES:
        raise InputError("toward", toward, " or ".join(repr(f) for f in FAMILIES))
    if int(phases) != phases or phases < 1:
        raise InputError("phases", phases, "a whole number of phase states, at least 1")
    if not (0.0 < speed_step < 0.5):
        raise InputError("speed_step", speed_step, "a relative speed step between 0 and 0.5")
    if getattr(model, "on_route", False):
        raise InputError("model", "on a route", "a model on its steady track case (the "
                         "saddle cycle is a periodic orbit of the autonomous flow)")
    m = model.copy().set_speed(speed)
    a_hi = m.default_disturbance() if a_hi is None else Q.disturbance(a_hi, "a_hi")
    a_lo = 1e-4 if a_lo is None else Q.disturbance(a_lo, "a_lo")
    if not (0 <= a_lo < a_hi):
        raise InputError("a_lo", a_lo, f"an offset from 0 up to below a_hi = {a_hi * 1e3:g} mm")
    x_base = rest_state(m) if base == "equilibrium" else np.zeros(m.layout.size)
    # the wheelset that carries the cycle: the one with the largest lateral motion on average
    wheelsets = {f"{w}.y": m.layout.index(f"{w}.y") for w in m.wheelset_names
                 if f"{w}.y" in m.layout}
    # every body with a lateral coordinate (as railhunt.stability.bifurcation.lateral_bodies)
    bodies = {n: m.layout.index(n) for n in m.layout.names if n.endswith(".y")}

    observe = _largest_wheelset_signal(m)
    common = dict(observe=observe, signals=bodies, duration=duration, budget=budget, tol=tol,
                  segment_tol=segment_tol, refinements=refinements, max_runs=max_runs, speed=speed)
    if toward == "offset":
        res = saddle_cycle_of_flow(_model_flow(m, rtol, atol), lambda a: m.initial_state(a, x_base),
                                   a_lo, a_hi, **common)
    else:
        t_start = time.perf_counter()
        run, info = stable_cycle_run(m, speed, x0=cycle_state, x_base=x_base, disturbance=a_hi,
                                     x0_speed=None if cycle_speed is None else
                                     Q.speed(cycle_speed, "cycle_speed"),
                                     settle=duration, speed_step=speed_step, rtol=rtol, atol=atol)
        if run is None:
            res = SaddleCycle(speed, "no-bracket", False, family="cycle",
                              reason="no stable cycle to bisect toward: " + info["reason"])
            res.wall_time = time.perf_counter() - t_start
            return res
        states = cycle_phase_states(run.t, run.X, observe, phases)
        res = saddle_cycle_toward_cycle(_model_flow(m, rtol, atol), x_base, states,
                                        cycle_amplitude=float(run.end_amplitude), **common)
        res.cycle_state = run.X[-1].copy()
        res.wall_time = time.perf_counter() - t_start
        res.stable_cycle = {"speeds_m_s": info["speeds_m_s"],
                            "found_at_m_s": info["found_at_m_s"],
                            "amplitude_m": float(run.end_amplitude)}
    if res.status in ("ok", "attractor"):
        # the reported amplitude: the wheelset that moves most (the diagrams' quantity)
        ws = {k: v for k, v in res.body_amplitude.items() if k in wheelsets}
        body = max(ws, key=ws.get)
        res.amplitude_spread *= ws[body] / res.amplitude if res.amplitude > 0 else 1.0
        res.amplitude, res.observed = ws[body], body
    return res


def saddle_branch(model, speeds, *, progress: Callable | None = None, **kwargs) -> list:
    """:func:`saddle_cycle` at each speed (the unstable branch of a bifurcation diagram).

    Parameters
    ----------
    model : railhunt.model.Model
    speeds : array_like [m/s]
    progress : callable or None
        Called with each finished :class:`SaddleCycle`.
    **kwargs
        Passed to :func:`saddle_cycle`. With ``toward="cycle"`` the speeds are computed from the
        highest down, each one's stable cycle carried from the previous speed's
        (:attr:`SaddleCycle.cycle_state`; the speed-reducing method in steps; a ``cycle_state``
        given is the highest speed's start).

    Returns
    -------
    list of SaddleCycle
        One per speed, in the given order; Ctrl-C returns the finished ones.
    """
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.size == 0:
        raise InputError("speeds", speeds.tolist(), "at least one speed in m/s")
    carry = kwargs.get("toward", "offset") == "cycle"
    order = np.argsort(-speeds, kind="stable") if carry else np.arange(speeds.size)
    done = {}
    try:
        state, v_state = kwargs.get("cycle_state"), kwargs.get("cycle_speed")
        for i in order:
            kw = dict(kwargs, cycle_state=state, cycle_speed=v_state) if carry else kwargs
            r = saddle_cycle(model, float(speeds[i]), **kw)
            done[int(i)] = r
            if carry and r.cycle_state is not None:
                state, v_state = r.cycle_state, r.speed
            if progress is not None:
                progress(r)
    except INTERRUPTS as exc:
        reraise_unless_interrupt(exc)
    return [done[i] for i in range(speeds.size) if i in done]


def saddle_branch_dict(results, label: str = "unstable cycle (bisection)",
                       status: str = "ok") -> dict:
    """A bifurcation-diagram branch (:class:`railhunt.stability.bifurcation.BifurcationDiagram`)
    of the measured saddle cycles (``status="ok"``), or of the third, stable cycles the
    bisection ran into (``status="attractor"``): ``speed_m_s``, ``amplitude_m`` (half
    peak-to-peak of the wheelset that moves most), ``stable`` (False for saddles, True for
    attractors), ``period_s``, ``carried_by``, ``method`` = ``"bisection"``; other speeds are
    left out (they are in ``saddle_cycles`` of the diagram's JSON)."""
    ok = [r for r in results if r.status == status]
    return {"label": label, "speed_m_s": [r.speed for r in ok],
            "amplitude_m": [r.amplitude for r in ok], "stable": [status == "attractor"] * len(ok),
            "period_s": [r.period for r in ok], "carried_by": [[r.observed[:-2]] for r in ok],
            "method": "bisection"}
