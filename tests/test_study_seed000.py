"""The seed-000 study (studies/seed000_heavy_haul.py) through its own functions.

The full study (``make studies``) writes studies/results/seed000_heavy_haul/ with every number
beside the paper's (docs/heavy-haul.md). Fast here: the route and the reading of the "rings";
slow (``make validate``): the paper's findings that railhunt's composite wagon reproduces, by the
study's own case functions (each a speed-reducing run of 1-3 minutes on this machine).
"""

from __future__ import annotations

import pytest

from scripts import load_script


@pytest.fixture(scope="module")
def study():
    return load_script("studies/seed000_heavy_haul.py")


def test_route_is_tangent_transition_curve_transition_tangent(study):
    # seed 000: R 600 m, 55 mm cant, parabolic transitions (its lengths are not given: 100 m, as
    # railhunt's seed000-r600, and a 300 m curve)
    lay = study.seed000_route()
    kinds = [type(s).__name__ for s in lay.segments]
    assert kinds == ["Tangent", "Transition", "Curve", "Transition", "Tangent"]
    curve = lay.segments[2]
    assert (curve.radius, curve.cant, curve.length) == (600.0, 0.055, 300.0)
    assert sum(s.length for s in lay.segments) == pytest.approx(650.0)


def test_rings_are_the_extremes_between_two_speeds(study):
    # the 'large ring' is the largest shift towards the outer rail (y < 0), the 'small ring'
    # towards the inner rail, read only between the two speeds (exact: min and max of samples)
    h = {"v": [20.0, 25.0, 30.0, 35.0, 40.0], "y": [-0.012, -0.009, 0.004, -0.008, 0.006]}
    large, small = study._rings({"history": h}, 24.0, 36.0)
    assert (large, small) == (0.009, 0.004)


@pytest.mark.slow
def test_loaded_wagon_hunts_lower_in_the_curve_than_on_tangent(study):
    # seed 000, section 5: the nonlinear critical speed on the curve (R 600 m, 55 mm) is below
    # the tangent's (76.4 < 134 km/h for the paper's wagon). railhunt's loaded wagon with the
    # 47-DOF presets (2026-12-18, docs/heavy-haul.md): on the curve it still hunts at the ramp's
    # end, 42 km/h (status "no_collapse": V_n below 42 km/h; its linear V_c there is 36.3 km/h),
    # on tangent V_n = 65.25 km/h (43-DOF presets: 68.9 and 92.1 km/h). The margin asked, 10 %,
    # is 3 x the refinement bracket of each speed-reducing run plus the spread of the friction
    # smoothing study (0.3 %), far inside the 36 % between 42 and 65 km/h
    curve = study.srm(study.LOADED, radius=600.0, cant=0.055, track=study.TRACK, v_start=140.0,
                      v_end=42.0, friction_scale=1.0, vehicle_ramp=False)
    tangent = study.srm(study.LOADED, radius=None, cant=0.0, track=study.TRACK, v_start=200.0,
                        v_end=42.0, friction_scale=1.0, vehicle_ramp=False)
    assert curve["status"] in ("ok", "no_collapse") and tangent["status"] == "ok"
    v_curve = curve["V_n_m_s"] if curve["status"] == "ok" else 42.0 * study.KMH   # an upper bound
    assert v_curve < 0.9 * tangent["V_n_m_s"]


@pytest.mark.slow
def test_critical_speed_does_not_depend_on_the_friction_smoothing(study):
    # dry friction (wedges, centre plates) regularised by tanh(v / v0): the empty wagon's V_n on
    # the curve with v0 x3 and x1/3 within 3 % of each other (measured 98.14 and 98.45 km/h,
    # 0.3 %, with the earlier slip_friction wedges; 98.14 and 98.39 km/h with the wedge element,
    # whose default v0 gives 98.39 km/h too: docs/heavy-haul.md). 3 %: V_n is the end of a
    # bisection by constant-speed runs whose last four steps
    # span 2.8 % (0.41, 0.21, 0.10, 0.05 m/s at 27 m/s), so a late run flipped by another
    # processor's round-off moves it by at most that
    a = study.srm(study.EMPTY, radius=600.0, cant=0.055, track=study.TRACK, v_start=140.0,
                  v_end=42.0, friction_scale=3.0, vehicle_ramp=False)
    b = study.srm(study.EMPTY, radius=600.0, cant=0.055, track=study.TRACK, v_start=140.0,
                  v_end=42.0, friction_scale=1.0 / 3.0, vehicle_ramp=False)
    assert a["status"] == "ok" and b["status"] == "ok"
    assert a["V_n_m_s"] == pytest.approx(b["V_n_m_s"], rel=0.03)


def _half_p2p(study, kmh, duration, friction_scale):
    """Half peak-to-peak [m] of the most moving wheelset over the last 5 s of a run at ``kmh``
    from an 8 mm offset on R 600 m / 55 mm (heavy-haul track), the wedges' and centre plates'
    smoothing velocity x ``friction_scale``."""
    import numpy as np

    from railhunt.model import assemble
    from railhunt.simulate import simulate

    m = assemble(study._vehicle(study.EMPTY, friction_scale), study._case(), speed=kmh * study.KMH)
    r = simulate(m, duration, disturbance=0.008, outputs=False)
    assert r.status.label == "ok"
    t = r.time
    return max(np.ptp(r.state(f"{w}.y")[t > duration - 5.0]) / 2 for w in m.wheelset_names)


def test_wedge_cycle_and_rest_do_not_depend_on_the_friction_smoothing(study):
    # the presets' wedge element (slip-only dry friction, tanh(v / v0) regularised), empty wagon
    # (47 DOF, the derived warp restraint) in the 600 m curve. Below the speed-reducing V_n
    # (67.8 km/h, docs/heavy-haul.md) it comes to rest from 8 mm with v0 x 1/3, x 1 and x 3 alike
    # (60 km/h: measured below 0.5 um; bound 0.05 mm, the ramp's hunting threshold is 1 mm).
    # Between V_n and the linear V_c (75.8 km/h) it settles on a cycle: 72 km/h, 30 s, half
    # peak-to-peak measured 8.948 / 8.947 / 8.928 mm at x 1/3 / x 1 / x 3 (0.2 %; with the
    # earlier 43-DOF presets 100 km/h gave 4.97 / 5.21 / 5.65 mm). Asked: a cycle above 3 mm at
    # x 1/3 and x 1 within 10 % of each other (the margin kept from the 43-DOF form, whose cycle
    # near its fold spread by 4.7 %, for another processor's round-off)
    rest = [_half_p2p(study, 60.0, 15.0, fs) for fs in (1.0 / 3.0, 1.0, 3.0)]
    assert all(a < 5e-5 for a in rest), rest
    cyc = [_half_p2p(study, 72.0, 30.0, fs) for fs in (1.0 / 3.0, 1.0)]
    assert min(cyc) > 3e-3, cyc
    assert max(cyc) <= 1.10 * min(cyc), cyc


@pytest.mark.slow
def test_sweep_finds_two_coexisting_stable_cycles_on_the_curve(study):
    # seed 000, Figs. 12-14: two stable limit cycles coexist on the curve. railhunt's empty
    # wagon at 70 km/h on R 600 m / 55 mm (2026-12-18, docs/heavy-haul.md): the 12 mm offset
    # about the centred state ends on the large cycle (8.29 mm half peak-to-peak on the wheelset
    # that moves most, the fold sweep at the presets' smoothing; 8 mm decays there), the start
    # half-way from the curving equilibrium to that cycle on a smaller one (4.4 mm, every
    # wheelset moving); a one-off scan found the smaller cycle from 0.4 to 0.6 of the way, so
    # 0.5 lies in its basin with a margin of 0.1 either side. About 5 minutes on this machine.
    r = study.sweep(study.EMPTY, [70.0], [0.012, "toward-cycle:0.5"])
    amps = sorted(0.5 * b["peak_to_peak_m"][0] for b in r["branches"])
    assert len(amps) == 2, r["points"]
    # the two are distinct attractors (attractor_branches keeps them apart: their amplitudes
    # differ by far more than its 10 % tolerance); bounds of +-20-40 % about the measured
    # 4.4 and 8.29 mm: another processor's round-off moves a dry-friction cycle little, but the
    # check is that there are two, not their sizes
    assert amps[1] > 1.4 * amps[0]
    assert 3e-3 < amps[0] < 6e-3 and 7e-3 < amps[1] < 10e-3
