"""Saddle (unstable) cycles by basin-boundary bisection and edge tracking
(:mod:`railhunt.stability.edge_tracking`).

1. The bisection core on the Bautin normal form, where the unstable cycle is known in closed
   form: r' = r (mu + c r^2 - r^4), theta' = omega (Kuznetsov 2004, sec. 8.3); for c > 0 and
   -c^2/4 < mu < 0 the equilibrium r = 0 and the outer cycle are stable and the cycle of radius
   r_u^2 = (c - sqrt(c^2 + 4 mu)) / 2 between them is unstable (period 2 pi / omega).
2. The Cooperrider bogie (tangent track, smooth flange dead band), a vehicle whose continuation
   with Floquet multipliers is reliable (monodromy errors ~1e-5, docs/nonlinear.md): in its
   subcritical range V_n = 52.59 m/s < V < V_c = 54.05 m/s the bisection's amplitude and period
   must equal the continuation's unstable orbit at the same speed.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railhunt.stability.edge_tracking import (cycle_phase_states, saddle_cycle, saddle_cycle_of_flow,
                                              saddle_cycle_toward_cycle)
import validation

C, OMEGA = 2.0, 10.0


def _flow(rhs):
    """``integrate(x0, duration) -> (t, X, status)`` of ``rhs`` sampled at 50 Hz (DOP853,
    1e-10); a run beyond |x| = 10 counts as diverged."""
    def integrate(x0, duration):
        t = np.linspace(0.0, duration, int(round(duration * 50)) + 1)
        sol = solve_ivp(rhs, (0.0, duration), x0, t_eval=t, rtol=1e-10, atol=1e-12, method="DOP853")
        X = sol.y.T
        return sol.t, X, "ok" if np.all(np.isfinite(X)) and abs(X).max() < 10 else "diverged"

    return integrate


def bautin_flow(mu):
    def rhs(t, u):
        x, y = u
        rho = x * x + y * y
        g = mu + C * rho - rho * rho
        return [g * x - OMEGA * y, g * y + OMEGA * x]

    return _flow(rhs)


def r_unstable(mu):
    return np.sqrt((C - np.sqrt(C * C + 4 * mu)) / 2)


def _bautin(mu, **kw):
    kw = {"duration": 20.0, "tol": 1e-7, "segment_tol": 1e-5, **kw}
    return saddle_cycle_of_flow(bautin_flow(mu), lambda a: np.array([a, 0.0]), 0.05, 1.0,
                                observe=lambda X: np.atleast_2d(X)[:, 0], **kw)


@pytest.mark.parametrize("mu", [-0.5, -0.9])
def test_bautin_unstable_cycle_radius_and_period(mu):
    r = _bautin(mu)
    assert r.status == "ok" and r.bracketed
    # bisection to 1e-7 of the offset: the runs stay on the cycle for ~ln(1e7) / (T g'(r_u))
    # = 31 cycles (mu = -0.5); the measured amplitude is the median per-cycle half rise of x on that window:
    # exact up to the sampling (50 Hz on a 0.63 s period: the maximum's sample misses the peak by
    # at most 1 - cos(pi / 31.4) = 0.5 %); measured error below 0.2 %
    validation.check("nonlinear stability", f"Bautin normal form: unstable cycle radius at mu = {mu} "
                     "by basin-boundary bisection", r.amplitude, r_unstable(mu), rel=0.01,
                     method="saddle_cycle_of_flow (bisection of the start radius, one edge-tracking "
                     "restart)", source="closed form r_u^2 = (c - sqrt(c^2 + 4 mu)) / 2 "
                     "(Kuznetsov 2004, sec. 8.3)", reason="sampling of the maxima (0.5 %), x 2")
    # period from the spacing of the maxima (sampling 0.02 s, median of several): within 1 %
    assert r.period == pytest.approx(2 * np.pi / OMEGA, rel=0.01)
    assert r.bracket[0] < r_unstable(mu) < r.bracket[1]
    assert r.bracket[1] - r.bracket[0] <= 2e-7 * r.bracket[1]


def test_bautin_no_bracket_below_the_fold_and_above_the_hopf_point():
    below = _bautin(-1.5)  # below the fold mu = -c^2/4 = -1: no cycle, everything decays
    assert below.status == "no-bracket" and not below.bracketed
    assert "decay" in below.reason
    above = _bautin(0.3)  # mu > 0: the equilibrium is unstable, every start grows
    assert above.status == "no-bracket" and not above.bracketed
    assert "unstable" in above.reason
    assert np.isnan(below.amplitude) and np.isnan(above.amplitude)


def test_a_diverged_run_counts_as_grown():
    # the Bautin flow with mu > 0 and c large enough that the outer cycle is past the 'divergence'
    # limit: every growing run ends 'diverged'; the function must not raise, and it records them
    def integrate(x0, duration):
        t, X, st = bautin_flow(-0.5)(x0, duration)
        if np.hypot(*X[-1]) > 1.0:  # stands for a derailment once the cycle is reached
            return t, X, "derailed"
        return t, X, st

    r = saddle_cycle_of_flow(integrate, lambda a: np.array([a, 0.0]), 0.05, 1.0,
                             observe=lambda X: np.atleast_2d(X)[:, 0], duration=20.0, tol=1e-7,
                             refinements=0)
    assert r.status == "ok"
    assert r.amplitude == pytest.approx(r_unstable(-0.5), rel=0.01)
    assert r.failed and all(f["status"] == "derailed" for f in r.failed)
    assert all(x.outcome == "grew" for x in r.runs if x.status == "derailed")


def test_runs_together_on_no_oscillation_are_not_a_cycle(monkeypatch):
    # the seed-000 study (2026-12-18, 72 km/h, toward the cycle) once reported status "ok" with
    # amplitude 0 and period NaN: its bracket runs stayed together for the whole run on a slow
    # drift without maxima. A window without a period or amplitude must give "not-measured".
    # The Bautin bracket (a real saddle) with the window's measure replaced by such a drift:
    import railhunt.stability.edge_tracking as et

    real = et.lingering_window

    def drift(*args, **kw):
        w = real(*args, **kw)
        if w is not None and "t0" in w:
            w = dict(w, period=float("nan"), amplitude=0.0, spread=0.0)
        return w

    monkeypatch.setattr(et, "lingering_window", drift)
    r = _bautin(-0.5, refinements=0)
    assert r.status == "not-measured" and r.bracketed
    assert np.isnan(r.amplitude) and np.isnan(r.period)
    assert "no oscillation" in r.reason
    monkeypatch.setattr(et, "lingering_window", real)
    assert _bautin(-0.5, refinements=0).status == "ok"  # the same bracket, measured


# ---------------------------------------------------------------------------------------------
# the start family toward the stable cycle: where the offset line misses the basin boundary
# ---------------------------------------------------------------------------------------------

#: the Bautin flow with a third, strongly damped coordinate z' = -LAMBDA z (a fast stable
#: direction, as a vehicle's damped suspension modes): the basin boundary is the cylinder
#: r = r_u (any z), the stable cycle r = r_s in z = 0
LAMBDA = 2.0


def bautin3_flow(mu):
    def rhs(t, u):
        x, y, z = u
        rho = x * x + y * y
        g = mu + C * rho - rho * rho
        return [g * x - OMEGA * y, g * y + OMEGA * x, -LAMBDA * z]

    return _flow(rhs)


def test_bautin_offset_line_misses_the_boundary_the_cycle_segment_finds_the_saddle():
    mu = -0.5
    flow, observe = bautin3_flow(mu), (lambda X: np.atleast_2d(X)[:, 0])
    # the offset family (0.2 a, 0, a), 0.05 <= a <= 1, stays at r <= 0.2 < r_u = 0.541 (it meets
    # the cylinder only at a = 2.7): every start decays, no bracket
    off = saddle_cycle_of_flow(flow, lambda a: np.array([0.2 * a, 0.0, a]), 0.05, 1.0,
                               observe=observe, duration=20.0, tol=1e-7, segment_tol=1e-5)
    assert off.status == "no-bracket" and "decay" in off.reason
    # the stable cycle: a run from off the cycle settles on r_s (its z decays as e^{-2t})
    t, X, _ = flow(np.array([1.2, 0.0, 0.5]), 10.0)
    r_s = np.sqrt((C + np.sqrt(C * C + 4 * mu)) / 2)
    states = cycle_phase_states(t, X, observe, 3)
    assert all(np.hypot(x[0], x[1]) == pytest.approx(r_s, rel=1e-6) for x in states)
    # three phases a third of a period apart, each taken at the nearest sample (0.02 s, i.e.
    # 0.2 rad at omega = 10 rad/s): within 0.25 rad of 2 pi / 3
    ang = np.unwrap([np.arctan2(x[1], x[0]) for x in states])
    assert np.diff(ang) == pytest.approx([-2 * np.pi / 3] * 2, abs=0.25)
    r = saddle_cycle_toward_cycle(flow, np.zeros(3), states, observe=observe,
                                  cycle_amplitude=0.5 * float(np.ptp(X[t > 5, 0])),
                                  duration=20.0, tol=1e-7, segment_tol=1e-5)
    assert r.status == "ok" and r.family == "cycle" and r.phase == 0 and len(r.attempts) == 1
    # along the segment from the equilibrium to a state at radius r_s the boundary is at
    # s* = r_u / r_s exactly (the cylinder; z_c ~ 1e-9): the bracket to 1e-7 encloses it
    s_star = r_unstable(mu) / r_s
    assert r.bracket[0] < s_star < r.bracket[1] and r.bracket[1] - r.bracket[0] <= 2e-7
    # amplitude and period as for the offset family above (the same measure on the same
    # lingering runs: sampling of the maxima 0.5 %, x 2; measured 0.2 %)
    validation.check("nonlinear stability", f"Bautin normal form with a damped third coordinate: "
                     f"unstable cycle radius at mu = {mu} by bisection toward the stable cycle, "
                     "where the start-offset line misses the basin boundary", r.amplitude,
                     r_unstable(mu), rel=0.01,
                     method="saddle_cycle_toward_cycle (bisection along equilibrium -> stable "
                     "cycle, one edge-tracking restart)", source="closed form r_u^2 = (c - "
                     "sqrt(c^2 + 4 mu)) / 2 (Kuznetsov 2004, sec. 8.3)",
                     reason="sampling of the maxima (0.5 %), x 2")
    assert r.period == pytest.approx(2 * np.pi / OMEGA, rel=0.01)
    assert r.end_amplitudes[0] < r.amplitude < r.end_amplitudes[1]
    js = r.to_json()  # the bracket is a fraction along the segment, not an offset in m
    assert js["family"] == "cycle" and js["bracket_fraction"] == list(r.bracket)
    assert all(np.isnan(js["bracket_m"]))


def test_toward_cycle_below_the_fold_no_stable_cycle():
    # a state of mu = -0.5's stable cycle used below the fold (mu = -1.5: no cycle at all): the
    # segment's far end decays too; one phase is enough to say so
    t, X, _ = bautin3_flow(-0.5)(np.array([1.2, 0.0, 0.0]), 10.0)
    observe = lambda X: np.atleast_2d(X)[:, 0]
    states = cycle_phase_states(t, X, observe, 3)
    r = saddle_cycle_toward_cycle(bautin3_flow(-1.5), np.zeros(3), states, observe=observe,
                                  cycle_amplitude=1.3, duration=20.0, tol=1e-7)
    assert r.status == "no-bracket" and not r.bracketed and "s = 1" in r.reason
    assert len(r.attempts) == 1 and r.n_runs == 2 and np.isnan(r.amplitude)


def test_toward_cycle_bad_input(cooperrider):
    from railhunt.errors import InputError

    with pytest.raises(InputError, match="toward"):
        saddle_cycle(cooperrider, 53.5, toward="orbit")
    with pytest.raises(InputError, match="phases"):
        saddle_cycle(cooperrider, 53.5, toward="cycle", phases=0)
    with pytest.raises(InputError, match="cycle_amplitude"):
        saddle_cycle_toward_cycle(bautin3_flow(-0.5), np.zeros(3), [np.ones(3)],
                                  observe=lambda X: X[:, 0], cycle_amplitude=0.0, duration=1.0)


# ---------------------------------------------------------------------------------------------
# the Cooperrider bogie: the bisection against Newton shooting and the continued branch
# ---------------------------------------------------------------------------------------------

#: V_c = 54.05 m/s (linear_critical_speed) and the continued fold V_n = 52.58 m/s
#: (tests/test_nonlinear_cooperrider.py); at 53.0-53.3 m/s the 8 mm start offset already lies
#: inside the equilibrium's basin (the boundary crosses the pure-offset line further out), so
#: the checks are at 53.5 and 53.7 m/s, where the saddle cycle has 4.8 and 3.2 mm
SPEEDS = (53.5, 53.7)


@pytest.fixture(scope="module")
def cooperrider():
    from railhunt.model.assemble import assemble

    return assemble("cooperrider")


@pytest.fixture(scope="module")
def bisected(cooperrider):
    return {v: saddle_cycle(cooperrider, v, duration=20.0) for v in SPEEDS}


@pytest.mark.parametrize("speed", SPEEDS)
def test_cooperrider_saddle_cycle_against_newton_shooting(cooperrider, bisected, speed):
    from railhunt.stability.continuation import shoot_periodic_orbit
    from railhunt.stability.model_flow import ModelFlow

    r = bisected[speed]
    assert r.status == "ok" and r.bracketed and r.observed.startswith("wheelset")
    # Newton shooting on the RK4 map (the continuation's corrector) from the bisection's state
    # converges to the periodic orbit at this speed: an independent solution of x(T) = x(0)
    orb = shoot_periodic_orbit(ModelFlow(cooperrider, period=r.period, step=2e-4), r.state,
                               r.period, speed)
    ylat = cooperrider.wheelset_lateral_indices()
    amp = max(orb.amplitude[j] for j in ylat)
    # the orbit is the saddle: one multiplier outside the unit circle (measured 1.022 at
    # 53.5 m/s, 1.013 at 53.7 m/s), the trivial one, the rest inside
    mods = np.sort(np.abs(orb.multipliers))[::-1]
    assert not orb.stable and mods[0] > 1.005 and abs(mods[1] - 1) < 1e-3 and mods[2] < 0.5
    # measured +0.16 % (53.5 m/s) and +0.67 % (53.7 m/s): the unstable multiplier is close to 1,
    # so the bracket runs drift slowly on and off the orbit over the window whose median gives
    # the amplitude; 2 % is three times the larger
    validation.check("nonlinear stability", f"cooperrider: saddle cycle amplitude at {speed} m/s, "
                     "bisection against Newton shooting", r.amplitude, amp, rel=0.02, unit="m",
                     method="saddle_cycle (bisection of the start offset, edge tracking)",
                     source="second method: Newton shooting (shoot_periodic_orbit, RK4 map) from the "
                     "bisection's state", reason="slow drift near a multiplier of 1.01-1.02 "
                     "(measured 0.16-0.67 %), x 3")
    # period: mean spacing of ~90 maxima sampled at 200 Hz; measured 0.01-0.02 %
    assert r.period == pytest.approx(orb.period, rel=2e-3)
    assert r.frequency == pytest.approx(1 / orb.period, rel=2e-3)


def test_cooperrider_no_bracket_above_vc_and_below_the_fold(cooperrider):
    above = saddle_cycle(cooperrider, 54.3, duration=20.0)  # V_c = 54.05 m/s
    assert above.status == "no-bracket" and "unstable" in above.reason
    below = saddle_cycle(cooperrider, 52.3, duration=20.0)  # fold V_n = 52.58 m/s
    assert below.status == "no-bracket" and "decay" in below.reason
    assert below.n_runs == 2 and not below.failed


@pytest.fixture(scope="module")
def continued_branch(cooperrider):
    """V_n (the fold) [m/s] and the branch of the periodic-orbit continuation with Floquet
    multipliers from 1.15 V_c down."""
    from railhunt.stability.linear import linear_critical_speed
    from railhunt.stability.nonlinear import continuation_critical_speed

    vc = linear_critical_speed(cooperrider).speed
    return continuation_critical_speed(cooperrider, 1.15 * vc, v_min=0.3 * vc, step=0.5,
                                       max_steps=120, rk4_step=2e-4)


@pytest.fixture(scope="module")
def continued(cooperrider, continued_branch):
    """The continued unstable branch: speeds [m/s], amplitudes [m] of the wheelset that moves
    most, periods [s], sorted by speed."""
    vn, br = continued_branch
    unstable = ~np.asarray(br.stable) & (np.asarray(br.parameter) > vn)
    v = np.asarray(br.parameter)[unstable]
    ylat = cooperrider.wheelset_lateral_indices()
    a = np.max([br.amplitude(j) for j in ylat], axis=0)[unstable]
    T = np.asarray(br.period)[unstable]
    order = np.argsort(v)
    return v[order], a[order], T[order]


def test_cooperrider_saddle_cycles_on_the_continued_unstable_branch(bisected, continued):
    """The bisection's amplitudes and periods lie on the unstable branch of the periodic-orbit
    continuation with Floquet multipliers (reliable here: monodromy errors 1e-6 to 6e-6 on the
    unstable part); about 10 s on this machine once numba's cache is warm (the continuation of
    test_nonlinear_cooperrider.py's Hopf-point test)."""
    v, a, T = continued
    order = np.arange(v.size)
    for speed, r in bisected.items():
        a_c = float(np.interp(speed, v[order], a[order]))
        T_c = float(np.interp(speed, v[order], T[order]))
        # the branch is steep (dA/dV = -7 to -8 mm per m/s): 2 % of the amplitude is a speed
        # shift of 0.01 m/s; linear interpolation between orbits 0.05 m/s apart adds < 0.01 %
        validation.check("nonlinear stability", f"cooperrider: saddle cycle at {speed} m/s, "
                         "bisection against the continued unstable branch", r.amplitude, a_c,
                         rel=0.02, unit="m", method="saddle_cycle (bisection, edge tracking)",
                         source="second method: pseudo-arclength continuation with Floquet "
                         "multipliers (continuation_critical_speed), interpolated",
                         reason="slow drift near a multiplier of 1.01-1.02 (measured 0.2-0.8 %), "
                         "x 2.5")
        assert r.period == pytest.approx(T_c, rel=2e-3)


def test_cooperrider_toward_the_cycle_where_the_offset_line_misses(cooperrider, continued):
    """At 53.2 m/s (0.6 m/s above the fold) every start offset up to 8 mm decays; the segment
    toward the stable cycle (carried down from 54.26 m/s, above V_c, in 0.25 % steps) finds the
    saddle on the continued branch. About 1 s with a warm cache (16 runs)."""
    speed = 53.2
    off = saddle_cycle(cooperrider, speed, duration=20.0)
    assert off.status == "no-bracket" and "decay" in off.reason
    r = saddle_cycle(cooperrider, speed, duration=20.0, toward="cycle")
    assert r.status == "ok" and r.family == "cycle" and r.stable_cycle["found_at_m_s"] > speed
    v, a, T = continued
    # measured +0.01 % (6.754 against 6.753 mm), period +0.005 %; the tolerance of the offset
    # bisection's check above (2 %: slow drift near a multiplier close to 1), which holds here
    # with a wide margin
    validation.check("nonlinear stability", f"cooperrider: saddle cycle at {speed} m/s by "
                     "bisection toward the stable cycle (the offset line misses it), against the "
                     "continued unstable branch", r.amplitude, float(np.interp(speed, v, a)),
                     rel=0.02, unit="m", method="saddle_cycle(toward='cycle')",
                     source="second method: pseudo-arclength continuation with Floquet "
                     "multipliers (continuation_critical_speed), interpolated",
                     reason="slow drift near a multiplier close to 1 (measured 0.01 %), as the "
                     "offset family's 2 %")
    assert r.period == pytest.approx(float(np.interp(speed, v, T)), rel=2e-3)
    assert r.end_amplitudes[0] < r.amplitude < r.end_amplitudes[1]


# ---------------------------------------------------------------------------------------------
# the command line: railhunt bifurcation --method bisection / --unstable-branch
# ---------------------------------------------------------------------------------------------


def test_cli_bisection_json_and_plot(capsys, tmp_path):
    import json

    from railhunt.cli import main

    png = tmp_path / "b.png"
    assert main(["bifurcation", "cooperrider", "--speeds", "53.5m/s:54.3m/s:0.8m/s", "--method",
                 "bisection", "--duration", "20s", "--plot", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    br = out["branches"][0]
    assert out["method"] == "bisection" and br["label"] == "unstable cycle (bisection)"
    # 53.5 m/s lies in the subcritical range (a saddle cycle of 4.8 mm, as above); 54.3 m/s is
    # above V_c = 54.05 m/s: no bracket, reported per speed and as a warning, no branch point
    assert br["speed_m_s"] == [53.5] and br["stable"] == [False]
    assert br["amplitude_m"][0] == pytest.approx(4.8e-3, rel=0.03)
    sc = {round(d["speed_m_s"], 3): d for d in out["saddle_cycles"]}
    assert sc[54.3]["status"] == "no-bracket" and not sc[54.3]["bracketed"]
    assert any("54.3 m/s" in w for w in out["warnings"])
    assert png.stat().st_size > 0


@pytest.mark.parametrize("argv, field", [
    (["--method", "ramp", "--unstable-branch"], "--unstable-branch"),
    (["--method", "edge"], "--method"),
    (["--method", "bisection", "--toward", "orbit"], "--toward"),
    (["--method", "ramp", "--toward", "cycle"], "--toward"),
    # the sweep's start toward the stable cycle
    (["--disturbances", "8mm,toward-cycle:2"], "--disturbances"),
    (["--disturbances", "toward-cycle:0.5", "--irregularity", "half-sine:6mm:20m@50m"],
     "--disturbances"),
    # --method follow
    (["--follow-from", "53m/s"], "--follow-from"),
    (["--method", "follow", "--follow-from", "60m/s"], "--follow-from"),
    (["--method", "follow", "--disturbances", "2mm,8mm"], "--disturbances"),
    (["--method", "follow", "--disturbances", "transition"], "--disturbances"),
    (["--method", "follow", "--irregularity", "half-sine:6mm:20m@50m"], "--irregularity"),
])
def test_cli_bifurcation_bad_input(capsys, argv, field):
    from railhunt.cli import main

    assert main(["bifurcation", "cooperrider", "--speeds", "53m/s:54m/s:0.5m/s"] + argv) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and len(cap.err.strip().splitlines()) == 1 and field in cap.err


def test_sweep_diagram_with_the_unstable_branch(cooperrider):
    from railhunt.stability.bifurcation import bifurcation_diagram

    d = bifurcation_diagram(cooperrider, [53.5, 60.0], method="sweep", disturbances=[0.008],
                            duration=20.0, discard=15.0, unstable_branch=True,
                            bisection={"duration": 20.0})
    labels = [b["label"] for b in d.branches]
    assert labels[-1] == "unstable cycle (bisection)"
    ub = d.branches[-1]
    # only the speeds below V_c are bisected (60 m/s is above it)
    assert ub["speed_m_s"] == [53.5] and ub["stable"] == [False]
    assert [c["speed_m_s"] for c in d.to_json()["saddle_cycles"]] == [53.5]
    # the saddle lies below the stable cycle the sweep found at the same speed
    stable = [a for b in d.branches[:-1] for v, a in zip(b["speed_m_s"], b["amplitude_m"]) if v == 53.5]
    assert stable and ub["amplitude_m"][0] < min(stable)


# --- a third, stable cycle between the rest state and the outer stable cycle ------------------
RINGS = (0.3, 0.5, 0.7, 0.9)  # radii: unstable, stable, unstable, stable (the rest state stable)


def rings_flow(k=100.0):
    """r' = r g(r), g = -k (r - 0.3)(r - 0.5)(r - 0.7)(r - 0.9), rotating at OMEGA: stable cycles
    at r = 0.5 and 0.9, saddles at 0.3 and 0.7."""
    def rhs(t, u):
        x, y = u
        r = np.hypot(x, y)
        g = -k * np.prod([r - c for c in RINGS])
        return [g * x - OMEGA * y, g * y + OMEGA * x]

    return _flow(rhs)


def test_a_run_that_settles_between_the_ends_is_a_third_cycle_not_the_saddle():
    # offsets 0.05 (decays) and 1.0 (to the cycle at 0.9): the first midpoint 0.525 lies in the
    # basin of the cycle at 0.5 (0.3 < r < 0.7) and settles there, far from both ends; before,
    # this run was reported as the saddle cycle with amplitude 0.5
    r = saddle_cycle_of_flow(rings_flow(), lambda a: np.array([a, 0.0]), 0.05, 1.0,
                             observe=lambda X: np.atleast_2d(X)[:, 0], duration=20.0, tol=1e-7,
                             segment_tol=1e-5)
    assert r.status == "attractor" and "stable cycle" in r.reason
    # it settles at r = 0.5 at the rate 0.5 g'(0.5) = -0.8 /s: 1e-7 after 20 s; half
    # peak-to-peak of x is r up to the sampling (0.5 %, see the Bautin test)
    assert r.amplitude == pytest.approx(0.5, rel=0.01)
    p = r.persistence
    assert p["persists"] and p["amplitude_end_m"] == pytest.approx(p["amplitude_start_m"], rel=1e-3)
    assert r.to_json()["persistence"]["persists"] is True
    # a bracket inside the inner basin measures the saddle at 0.3 as before (the pair parts)
    s = saddle_cycle_of_flow(rings_flow(), lambda a: np.array([a, 0.0]), 0.05, 0.45,
                             observe=lambda X: np.atleast_2d(X)[:, 0], duration=20.0, tol=1e-7,
                             segment_tol=1e-5)
    assert s.status == "ok" and s.amplitude == pytest.approx(0.3, rel=0.01)
    assert s.persistence == {}


def test_diagram_branches_keep_saddles_and_third_cycles_apart():
    from railhunt.stability.edge_tracking import SaddleCycle, saddle_branch_dict

    res = [SaddleCycle(19.0, "ok", True, amplitude=0.002, period=0.4, observed="wheelset1.y"),
           SaddleCycle(19.5, "attractor", True, amplitude=0.0044, period=0.4,
                       observed="wheelset1.y"),
           SaddleCycle(20.0, "not-measured", True)]
    un = saddle_branch_dict(res)
    assert un["speed_m_s"] == [19.0] and un["stable"] == [False]
    third = saddle_branch_dict(res, "stable cycle between (bisection)", status="attractor")
    assert third["speed_m_s"] == [19.5] and third["amplitude_m"] == [0.0044]
    assert third["stable"] == [True] and third["carried_by"] == [["wheelset1"]]


# --- the sweep's start on the segment toward the stable cycle (toward-cycle:S) ----------------


def test_sweep_toward_the_cycle_reaches_it_where_every_offset_decays(cooperrider, continued):
    """At 53.2 m/s (above the fold, below V_c) the 8 mm offset decays, while the start 0.9 of
    the way from rest to the stable cycle ends on that cycle and the start 0.05 of the way decays;
    at 52.3 m/s, below the fold, there is no stable cycle to start toward: status "no-cycle", no
    run, a warning, and no failure. So the sweep's V_n bracket (52.3, 53.2) holds the fold of the
    continued branch, which the offsets alone miss (no cycle at either speed). About 2 s warm."""
    from railhunt.stability.bifurcation import bifurcation_diagram
    from railhunt.stability.edge_tracking import segment_start

    dists = [0.008, "toward-cycle:0.9", "toward-cycle:0.05"]
    d = bifurcation_diagram(cooperrider, [52.3, 53.2], method="sweep", disturbances=dists,
                            duration=20.0, discard=15.0)
    ds = d.data
    reg = {(round(float(v), 2), str(k)): str(ds["regime"].sel(speed=v, disturbance=k).values)
           for v in ds["speed"].values for k in ds["disturbance"].values}
    assert reg[(53.2, "8mm")] == "stationary" and reg[(53.2, "toward-cycle:0.05")] == "stationary"
    assert reg[(53.2, "toward-cycle:0.9")] == "periodic"
    assert reg[(52.3, "toward-cycle:0.9")] == reg[(52.3, "toward-cycle:0.05")] == "no-cycle"
    out = d.to_json()
    assert out["derailed_cases"] == [] and len(out["not_run_cases"]) == 2
    assert all("fold" in c["message"] for c in out["not_run_cases"])
    assert any("not run" in w for w in out["warnings"])
    assert d.status == "ok" and out["nonlinear_critical_speed_bracket_m_s"] == [52.3, 53.2]
    v, a, _ = continued
    # the lowest continued unstable orbit lies just above the fold (52.59 m/s)
    assert 52.3 < float(v.min()) < 53.2
    # the run ends on the cycle it started toward: the same amplitude as segment_start's
    # stable-cycle run (measured 9.674 against 9.674 mm; 1 %: two 20 s windows of one cycle)
    x0, info = segment_start(cooperrider.copy().set_speed(53.2), 0.9, settle=20.0)
    assert info["found_at_m_s"] > 53.2 and x0.shape == (cooperrider.layout.size,)
    amp = d.branches[0]["amplitude_m"][d.branches[0]["speed_m_s"].index(53.2)]
    assert amp == pytest.approx(info["cycle_amplitude_m"], rel=0.01)
    # and lies above the saddle at that speed (the continued unstable branch, interpolated)
    assert amp > float(np.interp(53.2, v, a))


def test_segment_start_bad_fraction(cooperrider):
    from railhunt.errors import InputError
    from railhunt.stability.edge_tracking import segment_start

    with pytest.raises(InputError) as exc:
        segment_start(cooperrider, 1.0)
    assert exc.value.field == "fraction"


def test_cli_sweep_toward_cycle_json(capsys):
    import json

    from railhunt.cli import main

    assert main(["bifurcation", "cooperrider", "--speeds", "53.2m/s:53.2m/s:1m/s",
                 "--disturbances", "8mm,toward-cycle:0.9", "--duration", "20s", "--discard",
                 "15s", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    # the offset decays, the start toward the cycle ends on it (as the test above)
    assert out["nonlinear_critical_speed_upper_bound_m_s"] == pytest.approx(53.2)
    assert [b["speed_m_s"] for b in out["branches"]] == [[53.2]]
    assert out["branches"][0]["amplitude_m"][0] == pytest.approx(9.67e-3, rel=0.01)


def test_follow_cycle_down_to_the_fold_of_the_continued_branch(cooperrider, continued_branch):
    """The stable cycle found at 54.2 m/s (above V_c = 54.05) followed down in 0.1 m/s steps
    by constant-speed runs from each speed's end state: its amplitudes lie on the stable part
    of the periodic-orbit continuation, and it is lost within one step below the continuation's
    fold (V_n = 52.59 m/s). About 10 s warm."""
    from railhunt.stability.edge_tracking import follow_cycle, stable_cycle_run

    vn, br = continued_branch
    run, _ = stable_cycle_run(cooperrider, 54.2, settle=20.0)
    speeds = np.round(np.arange(54.2, 51.95, -0.1), 2)
    fc = follow_cycle(cooperrider, run.X[-1], speeds, settle=20.0)
    assert fc.status == "lost" and fc.speeds == list(speeds[:len(fc.speeds)])
    # the last speed on the cycle lies above the fold, the first without it at most one step
    # below (margin 0.02 m/s: the continuation's fold is located to about 0.01 m/s); measured
    # 52.6 m/s against the fold at 52.583 m/s
    validation.check("nonlinear stability", "cooperrider: lowest speed of the stable cycle "
                     "followed down in 0.1 m/s steps, against the continuation's fold",
                     fc.speeds[-1], vn, abs=0.12, unit="m/s", method="follow_cycle (runs of "
                     "20 s from each speed's end state)", source="second method: pseudo-"
                     "arclength continuation with Floquet multipliers (continuation_critical_"
                     "speed), its fold", reason="one speed step (0.1 m/s) plus the fold's "
                     "location (0.02 m/s)")
    assert fc.speeds[-1] > vn - 0.02 and fc.lost_at < vn + 0.02
    assert fc.lost_at == pytest.approx(fc.speeds[-1] - 0.1)
    assert "rest" in fc.reason or "decaying" in fc.reason
    ylat = cooperrider.wheelset_lateral_indices()
    stable = np.asarray(br.stable) & (np.asarray(br.parameter) > vn)
    v = np.asarray(br.parameter)[stable]
    a = np.max([br.amplitude(j) for j in ylat], axis=0)[stable]
    order = np.argsort(v)
    for speed, amp in zip(fc.speeds, fc.amplitudes):
        if speed > vn + 0.1 and speed <= v.max():
            a_c = float(np.interp(speed, v[order], a[order]))
            # the stable branch is flat away from the fold (9.6-10 mm); 2 %: a half peak-to-peak
            # over 5 s of a 20 s run against the orbit's, measured within 0.12 %
            assert amp == pytest.approx(a_c, rel=0.02), speed
            if abs(speed - 53.5) < 1e-9:
                validation.check("nonlinear stability", "cooperrider: stable cycle at 53.5 m/s "
                                 "followed down from 54.2 m/s, against the continued stable "
                                 "branch", amp, a_c, rel=0.02, unit="m",
                                 method="follow_cycle (runs of 20 s from each speed's end state)",
                                 source="second method: pseudo-arclength continuation with "
                                 "Floquet multipliers (continuation_critical_speed), "
                                 "interpolated", reason="half peak-to-peak over a run's last "
                                 "5 s against the orbit's (measured within 0.12 % at every "
                                 "speed), x 15")
    assert all(o.startswith("wheelset") for o in fc.observed)
    assert fc.to_json()["lost_at_m_s"] == fc.lost_at
    assert len(fc.states) == len(fc.speeds) and fc.end_state is fc.states[-1]


def test_follow_cycle_bad_input(cooperrider):
    from railhunt.errors import InputError
    from railhunt.stability.edge_tracking import follow_cycle

    x0 = np.zeros(cooperrider.layout.size)
    for kw, field in (({"max_change": 1.5}, "max_change"), ({"threshold": 0.0}, "threshold"),
                      ({"settle": -1.0}, "settle")):
        with pytest.raises(InputError) as exc:
            follow_cycle(cooperrider, x0, [53.0], **kw)
        assert exc.value.field == field
    # the diagram checks its start before anything is computed (API field names)
    from railhunt.stability.bifurcation import bifurcation_diagram

    for kw, field in (({"disturbances": ["2mm", "8mm"]}, "disturbances"),
                      ({"follow_from": 60.0}, "follow_from")):
        with pytest.raises(InputError) as exc:
            bifurcation_diagram(cooperrider, [53.0, 54.0], method="follow", **kw)
        assert exc.value.field == field
    fc = follow_cycle(cooperrider, x0, [53.0, 52.9], settle=5.0)
    assert fc.status == "no-cycle" and fc.speeds == [] and fc.lost_at == 53.0
    assert fc.end_state is None


def test_follow_diagram_from_a_start_toward_the_cycle(cooperrider, continued_branch):
    """--method follow: the cycle reached at 53.2 m/s by the start 0.9 of the way to the stable
    cycle (the 8 mm offset decays there), followed down to the fold and up to 54.2 m/s: one
    stable branch over both, V_n its lowest speed, bracketed by the speed where it was lost."""
    from railhunt.stability.bifurcation import bifurcation_diagram

    vn_c, _ = continued_branch
    speeds = np.round(np.arange(52.4, 54.21, 0.2), 2)
    d = bifurcation_diagram(cooperrider, speeds, method="follow", follow_from=53.2,
                            disturbances=["toward-cycle:0.9"], duration=20.0)
    (br,) = d.branches
    assert d.method == "follow" and br["stable"] == [True] * len(br["speed_m_s"])
    # from 52.6 (the fold 52.58 lies between 52.4 and 52.6) up to 54.2 m/s, every grid speed
    assert br["speed_m_s"] == pytest.approx(list(speeds[1:]))
    assert d.status == "ok" and d.nonlinear_critical_speed == pytest.approx(52.6)
    lo, hi = d.extra["nonlinear_critical_speed_bracket_m_s"]
    assert lo == pytest.approx(52.4) and lo < vn_c < hi
    assert d.extra["followed"]["up"]["status"] == "ok"
    # the amplitude grows with speed on the stable branch (9.56 to 9.82 mm, as the test above)
    assert np.all(np.diff(br["amplitude_m"]) > 0) and 9.4e-3 < br["amplitude_m"][0] < 9.7e-3


def test_cli_follow_json(capsys):
    import json

    from railhunt.cli import main

    # from the default offset (8 mm) at the highest speed, 54.4 m/s (above V_c = 54.05: the
    # offset grows onto the cycle), down to the fold (52.58 m/s)
    assert main(["bifurcation", "cooperrider", "--speeds", "52.4m/s:54.4m/s:0.4m/s", "--method",
                 "follow", "--duration", "20s", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "follow" and out["status"] == "ok"
    (br,) = out["branches"]
    assert br["label"] == "stable cycle followed from 54.4 m/s (8 mm)"
    assert br["speed_m_s"] == pytest.approx([52.8, 53.2, 53.6, 54.0, 54.4])
    assert out["nonlinear_critical_speed_m_s"] == pytest.approx(52.8)
    assert out["nonlinear_critical_speed_bracket_m_s"] == pytest.approx([52.4, 52.8])
    assert "lost at 52.4 m/s" in " ".join(out["warnings"])
    # from 53.2 m/s the 8 mm offset lingers near the saddle and decays (to below 0.5 mm within
    # 60 s): not on a cycle
    assert main(["bifurcation", "cooperrider", "--speeds", "52.4m/s:53.2m/s:0.4m/s", "--method",
                 "follow", "--duration", "20s", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "no-cycle" and out["branches"][0]["speed_m_s"] == []
    assert "did not end on a cycle" in " ".join(out["warnings"])
    # the text output names what the follow's speed is: the followed cycle's lowest, not V_n
    assert main(["bifurcation", "cooperrider", "--speeds", "52.4m/s:54.4m/s:0.4m/s", "--method",
                 "follow", "--duration", "20s"]) == 0
    text = capsys.readouterr().out
    assert "lowest speed of the followed cycle (other cycles may live lower) 52.80 m/s" in text
