"""Seed 000 (Wang & Liu 2012): a heavy-haul wagon on three-piece bogies hunting in a 600 m curve.

The paper runs a wagon on three-piece bogies (47 DOF, its Table 1) with LM wheels on an elastic
five-parameter track (Zhai) and finds:

1. Fig. 7: LM on the heavy-haul rail has a conicity above 0.1 for lateral shifts beyond 4 mm,
   higher on the curve than on tangent track;
2. Figs. 8-9: the empty wagon at 85 km/h on R = 600 m, 55 mm cant, parabolic transitions hunts
   at the spiral-to-curve point, in the whole curve and at the curve-to-spiral point, dominant
   frequency about 6.5 Hz, wavelength about 3.6 m;
3. Figs. 12-14: on the curve the wheelset has "two stable limit cycles", a "large ring" of about
   10 mm and a "small ring" of about 7 mm of lateral shift, from 140 km/h down to the nonlinear
   critical speed 76.4 km/h, found by the speed-reducing method from 140 to 42 km/h with an
   initial disturbance above 8 mm;
4. section 5: the maximum operating speed V_n / 1.2 = 61 km/h (the design code allows 65 km/h);
   on tangent track V_n = 134 km/h (its ref. [17]), above the curve's.

railhunt's wagon is the composite ``heavy-haul-3piece`` / ``heavy-haul-3piece-empty`` (every
parameter and its status in ``studies/heavy_haul_presets.py`` and ``docs/heavy-haul.md``) on the
``heavy-haul`` five-parameter lumped track under every wheel. The study computes each finding and
writes, through ``studies/studylib.py``, ``table.md`` / ``table.json`` (railhunt beside the
paper, every tolerance with its reason; known differences with their evidence), ``timing.json``
and the figures into ``--out`` (default ``studies/results/seed000_heavy_haul``). Every case is
cached in ``cache/cases.jsonl`` as soon as it finishes, so an interrupted run resumes;
``--force`` recomputes. ``make studies`` runs it (``studies/run.py`` finds ``studies/seed*.py``).

Run: ``python studies/seed000_heavy_haul.py [--quick] [--out DIR] [--force]``. ``--quick`` runs
a reduced set (three speeds and two offsets in the sweep, no smoothing or track comparison).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

KMH = 1 / 3.6
LOADED, EMPTY = "heavy-haul-3piece", "heavy-haul-3piece-empty"
RADIUS, CANT = 600.0, 0.055
TRACK = "heavy-haul"             # five-parameter lumped track (75 kg/m rail, type III sleepers)
PAPER = {"V_n_curve_kmh": 76.4, "V_n_tangent_kmh": 134.0, "f_85_hz": 6.5, "wavelength_85_m": 3.6,
         "large_ring_mm": 10.0, "small_ring_mm": 7.0, "v_max_kmh": 61.0, "v_code_kmh": 65.0}
SRC = "Wang & Liu, J. Transp. Technol. 2 (2012) 150-157 (seed 000)"

# ---------------------------------------------------------------------------------------------
# cases (module-level functions of plain parameters returning JSON-serialisable dicts)
# ---------------------------------------------------------------------------------------------


#: the wedge dampers' forms the study computes: ``"wedge"``, the engine's wedge element (the
#: presets' default and the study's main model: Barber statics with the direction-dependent column
#: load and the friction circle, the issue's load-dependent wedge friction), and
#: ``"slip_friction"``, the earlier substitution (two slip-only elements per side, each with the
#: full mu N of the mu -> 0 statics), rendered by ``studies/heavy_haul_presets.py``
WEDGE_FORMS = ("wedge", "slip_friction")


def _variant(name, wedge_form):
    """The preset ``name`` with its wedges in another form (``studies/heavy_haul_presets.py``'s
    ``render(..., wedge_form=...)``), validated (a temporary TOML file read by ``load_vehicle``)."""
    import tempfile

    from railhunt.vehicles import load_vehicle

    here = str(Path(__file__).resolve().parent)
    if here not in sys.path:
        sys.path.insert(0, here)
    from heavy_haul_presets import render

    text = render("loaded" if name == LOADED else "empty", wedge_form=wedge_form)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}-{wedge_form}.toml"
        path.write_text(text, encoding="utf-8")
        return load_vehicle(path)


def _vehicle(name, friction_scale=1.0, wedge_form=None):
    """The preset, with its wedges in the form ``wedge_form`` (None: the preset's own) and every
    friction element's smoothing velocity scaled by ``friction_scale``."""
    from railhunt.vehicles import load_vehicle
    from railhunt.vehicles.schema import Vehicle

    v = load_vehicle(name) if wedge_form is None else _variant(name, wedge_form)
    if friction_scale == 1.0:
        return v
    d = v.model_dump()
    for e in d["elements"]:
        if e["type"] in ("friction", "slip_friction", "stick_slip", "wedge"):
            e["velocity_scale"] = e["velocity_scale"] * friction_scale
    return Vehicle.model_validate(d)


def _without_friction(name):
    from railhunt.vehicles import load_vehicle
    from railhunt.vehicles.schema import Vehicle

    d = load_vehicle(name).model_dump()
    d["elements"] = [e for e in d["elements"]
                     if e["type"] not in ("friction", "slip_friction", "stick_slip", "wedge")]
    return Vehicle.model_validate(d)


def _case(radius=RADIUS, cant=CANT, track=TRACK):
    from railhunt.track import track_from_options

    if radius is None:
        return track_from_options(track=track)
    return track_from_options(radius=radius, cant=cant, track=track)


def suspension_modes(vehicle, speed=1.0) -> list:
    """Natural frequencies of the suspended bodies on their springs: the Jacobian at the static
    equilibrium (rigid tangent track) with the wheelsets held (their rows and columns removed),
    friction elements as given. Each mode: undamped frequency |lambda| / 2 pi [Hz], damping
    ratio, and its kinetic-energy shares per coordinate (mass-weighted eigenvector)."""
    from railhunt.model import assemble
    from railhunt.stability import find_equilibrium

    m = assemble(vehicle, speed=speed)
    eq = find_equilibrium(m)
    J = m.jacobian(eq.x)
    names = m.layout.names
    body = {b.name: b for b in m.vehicle.bodies}
    keep = [i for i, nm in enumerate(names)
            if body.get(nm.split(".")[0]) is not None and body[nm.split(".")[0]].kind != "wheelset"]
    Jr = J[np.ix_(keep, keep)]
    kept = [names[i] for i in keep]
    pos = [k for k, nm in enumerate(kept) if not nm.endswith("_dot")]
    # the diagonal of the assembled mass matrix (a slaved bolster's mass counts on the car
    # body's coordinates it follows; without joints: the body masses and inertias)
    m_diag = np.diag(m.mass_matrix())
    w = np.array([m_diag[keep[k]] for k in pos])
    ev, vec = np.linalg.eig(Jr)
    modes = []
    for j in range(ev.size):
        if ev[j].imag <= 1e-6:
            continue
        e = w * np.abs(vec[pos, j]) ** 2
        e = e / e.sum()
        top = np.argsort(e)[::-1][:3]
        modes.append({"f_hz": float(abs(ev[j]) / (2 * math.pi)), "zeta": float(-ev[j].real / abs(ev[j])),
                      "shares": {kept[pos[k]]: float(e[k]) for k in top}})
    return sorted(modes, key=lambda d: d["f_hz"])


#: main modes: label -> coordinates whose energy share identifies the mode
MAIN_MODES = {"car body lower sway (lateral + roll)": ("carbody.y",),
              "car body upper sway (roll + lateral)": ("carbody.phi",),
              "car body bounce": ("carbody.z",), "car body pitch": ("carbody.chi",),
              "car body yaw": ("carbody.psi",), "bolster yaw (on the nest shear)": ("bolster1.psi", "bolster2.psi"),
              "side frame lateral": ("sideframe1R.y", "sideframe1L.y"),
              "side frame yaw": ("sideframe1R.psi", "sideframe1L.psi")}
# (the side frames' bounce and pitch on the pads are overdamped: pad damping 0.004 k gives
# zeta = 0.002 omega, above 1 beyond 80 Hz)


def properties(name: str) -> dict:
    """Masses, static loads and the natural frequencies of the main modes, with the friction
    elements removed (wedges and centre plate sliding freely) and the wheelsets held."""
    v = _without_friction(name)
    modes = suspension_modes(v)
    main = {}
    for label, coords in MAIN_MODES.items():
        best = max(modes, key=lambda d: sum(s for c, s in d["shares"].items() if c in coords))
        share = sum(s for c, s in best["shares"].items() if c in coords)
        main[label] = dict(best, share=share)
    veh = v
    # every mass once: a slaved bolster is a body of its own; the combined form's bolster yaw
    # bodies (no joint) carry no mass of their own (it is in carbody)
    total = sum(b.mass for b in veh.bodies if b.joint is not None or not b.name.startswith("bolster"))
    return {"name": name, "total_mass_kg": total, "wheel_load_n": veh.contact.normal_load,
            "axle_load_t": total / 4 / 1000, "modes": main, "all_modes": modes[:30],
            "dofs": sum(len(b.dofs) for b in veh.bodies)}


def conicity() -> dict:
    """Seed 000 Fig. 7: equivalent conicity against lateral shift, tangent and curve."""
    from railhunt.contact.conicity import equivalent_conicity
    from railhunt.vehicles import load_vehicle
    from railhunt.vehicles.contact_setup import profile_contact_table

    tab = profile_contact_table(load_vehicle(EMPTY).contact)
    y, dr = tab.y, tab.column("DELTA_R")
    shifts = np.round(np.arange(0.5, 9.01, 0.5), 3) * 1e-3
    tangent = equivalent_conicity(y, dr, shifts, e0=tab.e0, r0=tab.r0, outside="nan")
    curve = [float(equivalent_conicity(y, dr, 1e-3, e0=tab.e0, r0=tab.r0, offset=a,
                                       outside="nan")[0]) for a in shifts]
    secant = [float(-np.interp(a, y, dr) / (2 * a)) for a in shifts]
    return {"shift_m": shifts.tolist(), "tangent": [float(c) for c in tangent],
            "curve_1mm_about_offset": curve, "secant": secant,
            "flange_contact_m": float(tab.flange_contact_y()) if callable(tab.flange_contact_y) else None}


def srm(name: str, radius=RADIUS, cant=CANT, track=TRACK, v_start=140.0, v_end=42.0,
        friction_scale=1.0, vehicle_ramp=True, rate=0.5, wedge_form=None) -> dict:
    """Speed-reducing method (ramp down, refined by constant-speed runs) from ``v_start`` to
    ``v_end`` [km/h]; ``vehicle_ramp``: from both ends and each bogie alone (railhunt's
    :func:`vehicle_ramp_critical_speed`), else the leading wheelset only; ``wedge_form``: see
    :data:`WEDGE_FORMS` (None: the preset's)."""
    from railhunt.model import assemble
    from railhunt.stability.ramp import ramp_critical_speed
    from railhunt.stability.vehicle_ramp import vehicle_ramp_critical_speed

    m = assemble(_vehicle(name, friction_scale, wedge_form), _case(radius, cant, track),
                 speed=v_start * KMH)
    t0 = time.perf_counter()
    fn = vehicle_ramp_critical_speed if vehicle_ramp else ramp_critical_speed
    r = fn(m, v_start * KMH, v_end * KMH, rate=rate)
    wall = time.perf_counter() - t0
    y, v, t = r.lateral, r.speed, r.time
    # envelope of the observed wheelset against speed (for Fig. 14): max and min per 2 km/h
    bins = np.arange(v_end, v_start + 2.0, 2.0) * KMH
    env = []
    for lo, hi in zip(bins[:-1], bins[1:]):
        sel = (v >= lo) & (v < hi)
        if sel.any():
            env.append([float(0.5 * (lo + hi)), float(y[sel].min()), float(y[sel].max())])
    step = max(1, y.size // 6000)
    return {"name": name, "radius": radius, "track": track, "friction_scale": friction_scale,
            "status": r.status, "V_n_m_s": float(r.nonlinear_critical_speed), "v_end_kmh": v_end,
            "ramp_collapse_m_s": float(r.ramp_collapse_speed), "frequency_hz": float(r.hunting_frequency),
            "observed": r.observed, "disturbed": r.disturbed,
            "alternatives": {k: float(x) for k, x in r.alternatives.items()},
            "refinements": [[float(a), bool(b)] for a, b in r.refinements], "wall_s": wall,
            "envelope": env, "history": {"t": t[::step].tolist(), "v": v[::step].tolist(),
                                          "y": y[::step].tolist()}}


def sweep(name: str, speeds_kmh: list, disturbances: list, radius=RADIUS, cant=CANT,
          track=TRACK, duration=15.0, discard=10.0, friction_scale=1.0, wedge_form=None) -> dict:
    """Constant-speed sweep with several initial offsets; coexisting attractors as branches
    (``friction_scale``, ``wedge_form``: as :func:`srm`)."""
    from railhunt.model import assemble
    from railhunt.stability.bifurcation import bifurcation_diagram
    from railhunt.stability.sweep import attractor_branches

    m = assemble(_vehicle(name, friction_scale, wedge_form), _case(radius, cant, track),
                 speed=speeds_kmh[-1] * KMH)
    t0 = time.perf_counter()
    d = bifurcation_diagram(m, np.array(speeds_kmh) * KMH, method="sweep",
                            disturbances=tuple(disturbances), duration=duration, discard=discard)
    ds = d.data
    pts = []
    for i, v in enumerate(ds["speed"].values):
        for j, dist in enumerate(ds["disturbance"].values):
            pts.append({"speed_m_s": float(v),
                        "disturbance": dist if isinstance(dist, str) else float(dist),
                        "regime": str(ds["regime"].values[i, j]),
                        "status": str(ds["status"].values[i, j]),
                        "peak_to_peak_m": float(ds["peak_to_peak_lateral"].values[i, j]),
                        "mean_m": float(ds["mean_lateral"].values[i, j]),
                        "frequency_hz": float(ds["frequency"].values[i, j])})
    br = attractor_branches(ds)
    return {"name": name, "points": pts, "branches": br,
            "V_n_sweep_m_s": float(d.nonlinear_critical_speed),
            "V_c_m_s": float(d.linear_critical_speed), "wall_s": time.perf_counter() - t0}


def follow(name: str, speeds_kmh: list, start_kmh: float, disturbance, radius=RADIUS, cant=CANT,
           track=TRACK, duration=15.0) -> dict:
    """One stable cycle followed down and up the speed grid by constant-speed runs from each
    speed's end state (``bifurcation_diagram(method="follow")``,
    :func:`railhunt.stability.edge_tracking.follow_cycle`), from ``disturbance`` at
    ``start_kmh``: where the cycle lives, and where it is lost (decays, jumps)."""
    from railhunt.model import assemble
    from railhunt.stability.bifurcation import bifurcation_diagram

    m = assemble(_vehicle(name, 1.0, None), _case(radius, cant, track), speed=start_kmh * KMH)
    t0 = time.perf_counter()
    d = bifurcation_diagram(m, np.array(speeds_kmh, dtype=float) * KMH, method="follow",
                            follow_from=start_kmh * KMH, disturbances=[disturbance],
                            duration=duration, linear=False)
    out = d.to_json()
    out.pop("observed", None)
    out.update({"name": name, "start_kmh": start_kmh,
                "disturbance": disturbance if isinstance(disturbance, str) else
                f"{disturbance * 1e3:g} mm",
                "wall_s": time.perf_counter() - t0})
    return out


def saddle(name: str, speeds_kmh: list, radius=RADIUS, cant=CANT, track=TRACK, duration=8.0,
           refinements=1, tol=1e-7, wedge_form=None, toward="offset", phases=3) -> dict:
    """The unstable (saddle) cycle between the curving equilibrium and the stable cycle at each
    speed, by bisection of the start offset of the leading wheelset about the curving
    equilibrium and edge tracking (:func:`railhunt.stability.edge_tracking.saddle_branch`; no
    monodromy matrix, so dry friction does not spoil it). The amplitude is that of the wheelset
    that moves most (half peak-to-peak), the quantity of the sweep's branches. ``toward =
    "cycle"``: bisection along the segment from the curving equilibrium to a state on the stable
    cycle (``phases`` states over its period tried in turn), the cycle carried down from the
    highest speed (:func:`railhunt.stability.edge_tracking.stable_cycle_run`)."""
    from railhunt.model import assemble
    from railhunt.stability.edge_tracking import saddle_branch

    m = assemble(_vehicle(name, 1.0, wedge_form), _case(radius, cant, track),
                 speed=speeds_kmh[-1] * KMH)
    t0 = time.perf_counter()
    fam = {} if toward == "offset" else {"toward": toward, "phases": phases}
    res = saddle_branch(m, np.array(speeds_kmh, dtype=float) * KMH, duration=duration,
                        refinements=refinements, tol=tol, segment_tol=tol, **fam)
    out = []
    for r in res:
        d = r.to_json()
        d["outcomes"] = [[x.stage, x.outcome, x.status] for x in r.runs]
        out.append(d)
    return {"name": name, "speeds_kmh": list(speeds_kmh), "duration_s": duration,
            "refinements": refinements, "tol": tol, "toward": toward, "saddles": out,
            "wall_s": time.perf_counter() - t0}


def seed000_route(transition=100.0, curve=300.0, lead_in=50.0, lead_out=100.0):
    """Tangent, parabolic (cubic-parabola) transition, R 600 m / 55 mm curve, transition out,
    tangent (seed 000 gives no lengths: 100 m transitions as railhunt's seed000-r600, a 300 m curve
    so that a cycle started at the entry has about 10 s to settle at 110 km/h)."""
    from railhunt.track import TrackLayout
    from railhunt.track.layout import Curve, Tangent, Transition

    return TrackLayout([Tangent(lead_in), Transition(transition, "cubic-parabola"),
                        Curve(curve, RADIUS, CANT), Transition(transition, "cubic-parabola"),
                        Tangent(lead_out)], name="seed000-r600-through")


def route_run(name: str, speed_kmh=85.0, track=TRACK, disturbance=0.0, duration=None,
              curve_m=300.0) -> dict:
    """Seed 000 Fig. 8: the wagon through entry transition, full curve and exit transition."""
    from railhunt.assess.signals import dominant_frequency
    from railhunt.model import assemble
    from railhunt.simulate import simulate
    from railhunt.stability import find_equilibrium
    from railhunt.track import elastic_track_preset
    from railhunt.track.route import TrackCase

    lay = seed000_route(curve=curve_m)
    seg_s = np.cumsum([0.0] + [s.length for s in lay.segments])
    case = TrackCase(layout=lay, elastic=elastic_track_preset(track), name=lay.name)
    V = speed_kmh * KMH
    m = assemble(name, case, speed=V, on_route=True)
    eq = find_equilibrium(assemble(name, _case(None, 0.0, track), speed=V))
    T = duration if duration is not None else (seg_s[-1] - 20.0) / V
    t0 = time.perf_counter()
    r = simulate(m, T, x0=eq.x, disturbance=disturbance)
    wall = time.perf_counter() - t0
    t = r.time
    out = {"name": name, "speed_m_s": V, "segments_s": seg_s.tolist(), "status": r.status.label,
           "wall_s": wall, "wheelsets": {}}
    ds = r.dataset
    for w in m.wheelset_names:
        y = ds[f"{w}.y"].values
        s_w = ds["track_s"].sel(wheelset=w).values if "wheelset" in ds["track_s"].dims else None
        x_w = next(b.x for b in m.vehicle.bodies if b.name == w)
        s = V * t + x_w if s_w is None else s_w
        rows = {}
        for label, a, b in (("entry transition", seg_s[1], seg_s[2]), ("full curve", seg_s[2], seg_s[3]),
                            ("exit transition", seg_s[3], seg_s[4]), ("tangent after", seg_s[4], seg_s[5])):
            sel = (s >= a) & (s < b)
            if sel.sum() < 20:
                continue
            yy = y[sel] - np.polyval(np.polyfit(t[sel], y[sel], 2), t[sel])
            f = dominant_frequency(t[sel], yy) if np.ptp(yy) > 2e-4 else float("nan")
            rows[label] = {"half_p2p_m": float(np.ptp(yy) / 2), "mean_m": float(np.mean(y[sel])),
                           "f_hz": float(f), "wavelength_m": float(V / f) if f == f and f > 0 else float("nan")}
        step = max(1, t.size // 4000)
        out["wheelsets"][w] = {"sections": rows, "s": s[::step].tolist(), "y": y[::step].tolist()}
    return out


# ---------------------------------------------------------------------------------------------
# the study
# ---------------------------------------------------------------------------------------------
NAME = "seed000_heavy_haul"
TITLE = "Seed 000: a heavy-haul wagon on three-piece bogies hunting in a 600 m curve"
PAPER_REF = ("K. Wang & P. Liu, Lateral stability analysis of heavy-haul vehicle on curved track "
             "based on wheel/rail coupled dynamics, J. Transp. Technol. 2 (2012) 150-157 (seed 000)")
#: the paper's parameters are not public; railhunt's wagon is a documented composite
#: (docs/heavy-haul.md): agreement within these tolerances is what a reproduction with another
#: parameter set can claim; outside them the row is a known difference with its evidence
TOL_SPEED = 0.10          # [-] critical speeds
TOL_RING = 0.25           # [-] cycle extremes (read off the paper's figures: +-2 mm of 7-10 mm)
TOL_FREQ = 0.15           # [-] hunting frequency and wavelength
COMPOSITE = ("railhunt's wagon is a composite parameter set (Baruffaldi's Barber truck, a car "
             "body derived from C70 geometry, UIC60 for the 75 kg/m rail; docs/heavy-haul.md), "
             "the paper's parameters are not public, and its wedges are the slip-only wedge element "
             "(no stick; the centre plate slip-only too)")


def load_restraint_evidence(props: dict) -> str:
    """Why the loaded wagon is the less stable one here (docs/heavy-haul.md, "Loaded against
    empty"): the presets' primary pads, load springs and warp restraint do not change with the
    load, while the creep coefficients grow like the wheel load to the power 2/3 (Kalker: the
    contact ellipse's area ~ N^(2/3)). ``props``: the study's ``properties`` cases by preset."""
    ratio = props[LOADED]["wheel_load_n"] / props[EMPTY]["wheel_load_n"]
    return (f"no restraint of the composite grows with the load (pads, load springs, the derived "
            f"warp restraint are the same loaded and empty) while the creep coefficients grow "
            f"(Q_loaded / Q_empty = {ratio:.2f})^(2/3) = x {ratio ** (2.0 / 3.0):.2f}; with the pads "
            "scaled by that factor the 43-DOF loaded wagon's V_n rose from 71.1 to 96.0 km/h "
            "(a one-off diagnostic); no K6/ZK6 pad or warp value is public, see docs/heavy-haul.md")


def _vn_order(r) -> float:
    """A speed-reducing result as a number to order by [km/h]: its V_n; the ramp's end speed
    (an upper bound, V_n below it) when it still hunted there (``no_collapse``); +inf when it
    never hunted (``no_hunting``); NaN otherwise."""
    v = _kmh(r["V_n_m_s"])
    if math.isfinite(v):
        return v
    if r.get("status") == "no_collapse":
        return float(r.get("v_end_kmh", 42.0)) - 1e-9
    return float("inf") if r.get("status") == "no_hunting" else float("nan")


def _nan(x) -> float:
    """A cached number (JSON writes NaN as null) as a float, NaN for None."""
    return float("nan") if x is None else float(x)


def _kmh(v):
    return v / KMH if v is not None and math.isfinite(v) else float("nan")


def _rings(r, v_lo, v_hi):
    """Extremes of the observed wheelset's lateral shift [m] between two speeds [m/s] of an SRM
    history: the paper's 'large ring' (towards the outer rail, y < 0) and 'small ring' (inner)."""
    h = r["history"]
    v, y = np.asarray(h["v"]), np.asarray(h["y"])
    sel = (v >= v_lo) & (v <= v_hi)
    if not sel.any():
        return float("nan"), float("nan")
    return float(-y[sel].min()), float(y[sel].max())


def _pre(name: str) -> dict:
    """The content of the preset a case loads, part of its cache key (a preset whose physics
    changed is computed again; ``studylib.preset_digest``)."""
    from studylib import preset_digest

    return {f"vehicle {name}": preset_digest(name)}


def _pre_form(name: str, wedge_form: str) -> dict:
    """As :func:`_pre` for the preset with its wedges in another form (:func:`_variant`)."""
    from studylib import preset_digest

    return {f"vehicle {name} {wedge_form}": preset_digest(_variant(name, wedge_form))}


#: the wedge element's smoothing check below the fold: speeds [km/h] and offsets [m] of the
#: short sweeps with the smoothing velocity x 1/3, x 1 and x 3 (is there a cycle below the
#: speed-reducing V_n from any offset, and is the lowest cycle's speed smoothing-independent?).
#: Chosen for the 47-DOF presets (V_n 68.7 km/h, V_c 76.0 km/h when chosen): four speeds below
#: V_n, one above it
FOLD_SPEEDS, FOLD_OFFSETS = [52, 58, 62, 66, 70], [-0.008, 0.004, 0.008, 0.012]
FOLD_SCALES = (1.0 / 3.0, 1.0, 3.0)
#: speeds of the unstable (saddle) cycle between the speed-reducing V_n (68.7 km/h) and the
#: linear V_c of the curving equilibrium (76.0 km/h), bisection of the start offset [km/h]
SADDLE_SPEEDS = [70.0, 72.0, 74.0]
#: further speeds, a second case (the first one's cache stays valid) [km/h]
SADDLE_SPEEDS_MORE = [75.0]
#: speeds near the fold, bisection toward the stable cycle carried down from the highest, two
#: phases of it [km/h]; 70 and 72 km/h are also the offset family's, a check of one family
#: against the other (each speed costs 3-10 minutes of one core)
SADDLE_SPEEDS_CYCLE = [69.0, 70.0, 72.0]
SADDLE_PHASES_CYCLE = 2
#: the sweep with a start on the segment from the curving equilibrium to the stable cycle
#: (``toward-cycle:0.5``, railhunt.stability.bifurcation.parse_disturbance) beside the 12 mm
#: offset (about the centred state; at 70 km/h it ends on the large cycle, the fold sweeps'
#: 8 mm decays), at speeds about the fold [km/h]: a one-off scan at 70 km/h found the smaller cycle
#: from 0.4 to 0.6 of the way (docs/heavy-haul.md); each start costs 1-4 minutes of one core
#: (the stable cycle carried down from up to 17 % faster)
TOWARD_SPEEDS, TOWARD_DISTURBANCES = [68.0, 70.0, 72.0], [0.012, "toward-cycle:0.5"]
#: the stable cycles followed in speed by runs from each speed's end state (speed grid [km/h],
#: start speed [km/h], start): the small one from half-way to the large cycle at 70 km/h
#: (one-off runs: on it from 69.5 to 70 km/h in 0.5 / 1 km/h steps, so 0.25 km/h here), the
#: large one from the 8 mm offset at 78 km/h, above V_c (76.0 km/h), where it grows
FOLLOW_SMALL = ([float(v) for v in np.arange(66.0, 74.01, 0.25)], 70.0, "toward-cycle:0.5")
FOLLOW_LARGE = ([float(v) for v in np.arange(66.0, 90.01, 0.5)], 78.0, 0.008)


class _Unknown(dict):
    """A placeholder result while :func:`prefetch` collects the cases (every value NaN)."""

    def __getitem__(self, key):
        return float("nan")

    def get(self, key, default=None):
        return float("nan")


class _Collect:
    """Stands in for the study in a first pass of :func:`run_study`: records each case."""

    def __init__(self, quick: bool):
        self.quick = quick
        self.specs: list = []

    def case(self, label, fn, inputs=(), **params):
        self.specs.append((label, fn, inputs, params))
        return _Unknown()


def prefetch(st, quick: bool) -> None:
    """Compute the study's independent cases in parallel (``Study.batch``), the long
    speed-reducing runs first; :func:`run_study` then reads them from the cache (and computes
    the one case that depends on another's result, the route at 1.11 V_n)."""
    c = _Collect(quick)
    run_study(c, quick)
    order = {"srm": 0, "sweep": 1, "saddle": 1, "route": 2}
    specs = sorted(c.specs, key=lambda sp: order.get(sp[0].split()[0], 3))
    st.batch(specs)


def run_study(st, quick: bool) -> dict:
    """Every case of the study through ``st.case`` (cached, resumable, keyed by the presets'
    content), then the rows."""
    res: dict = {}
    res["properties"] = {n: st.case(f"properties {n}", properties, inputs=_pre(n), name=n) for n in (LOADED, EMPTY)}
    res["conicity"] = st.case("conicity", conicity)
    srm_curve = lambda n, **kw: st.case(f"srm curve {n}", srm, inputs=_pre(n), name=n, radius=RADIUS, cant=CANT,
                                        track=kw.pop("track", TRACK), v_start=140.0, v_end=42.0,
                                        friction_scale=kw.pop("friction_scale", 1.0),
                                        vehicle_ramp=False)
    res["srm"] = {n: srm_curve(n) for n in (EMPTY, LOADED)}
    res["tangent"] = {n: st.case(f"srm tangent {n}", srm, inputs=_pre(n), name=n, radius=None, cant=0.0,
                                 track=TRACK, v_start=200.0, v_end=42.0, friction_scale=1.0,
                                 vehicle_ramp=False) for n in (EMPTY, LOADED)}
    speeds = [60, 65, 70, 75, 80, 90, 100, 120, 140] if not quick else [65, 90, 130]
    dists = [-0.004, 0.0, 0.004, 0.008] if not quick else [0.0, 0.008]
    res["sweep"] = st.case("sweep curve empty", sweep, inputs=_pre(EMPTY), name=EMPTY, speeds_kmh=speeds,
                           disturbances=dists)
    saddle_v = SADDLE_SPEEDS if not quick else SADDLE_SPEEDS[1:2]
    res["saddle"] = st.case("saddle curve empty", saddle, inputs=_pre(EMPTY), name=EMPTY,
                            speeds_kmh=saddle_v)
    if not quick:
        more = st.case("saddle curve empty", saddle, inputs=_pre(EMPTY), name=EMPTY,
                       speeds_kmh=SADDLE_SPEEDS_MORE)
        res["saddle"] = _saddle_merge(res["saddle"], more)
        res["saddle_cycle"] = st.case("saddle curve empty toward cycle", saddle, inputs=_pre(EMPTY),
                                      name=EMPTY, speeds_kmh=SADDLE_SPEEDS_CYCLE, toward="cycle",
                                      phases=SADDLE_PHASES_CYCLE)
    if not quick:
        res["sweep_toward"] = st.case("sweep curve empty toward cycle", sweep, inputs=_pre(EMPTY),
                                      name=EMPTY, speeds_kmh=TOWARD_SPEEDS,
                                      disturbances=TOWARD_DISTURBANCES)
        res["follow_small"] = st.case("follow curve empty small cycle", follow, inputs=_pre(EMPTY),
                                      name=EMPTY, speeds_kmh=FOLLOW_SMALL[0],
                                      start_kmh=FOLLOW_SMALL[1], disturbance=FOLLOW_SMALL[2])
        res["follow_large"] = st.case("follow curve empty large cycle", follow, inputs=_pre(EMPTY),
                                      name=EMPTY, speeds_kmh=FOLLOW_LARGE[0],
                                      start_kmh=FOLLOW_LARGE[1], disturbance=FOLLOW_LARGE[2])
    res["route"] = st.case("route empty", route_run, inputs=_pre(EMPTY), name=EMPTY, speed_kmh=85.0, curve_m=300.0)
    vn = _kmh(res["srm"][EMPTY]["V_n_m_s"])
    if math.isfinite(vn):
        # the paper's 85 km/h is 1.11 V_n of its wagon: the same ratio for railhunt's
        v_same = round(vn * 85.0 / PAPER["V_n_curve_kmh"], 1)
        res["route_ratio"] = st.case("route empty", route_run, inputs=_pre(EMPTY), name=EMPTY, speed_kmh=v_same,
                                     curve_m=300.0)
    fold_v, fold_d = (FOLD_SPEEDS, FOLD_OFFSETS) if not quick else ([86, 100], [0.008])
    res["fold_sweeps"] = {fs: st.case("sweep curve empty below the fold", sweep, inputs=_pre(EMPTY),
                                      name=EMPTY, speeds_kmh=fold_v, disturbances=fold_d,
                                      friction_scale=fs) for fs in FOLD_SCALES}
    if not quick:
        # the earlier wedge substitution (slip_friction), in a section of its own
        sf = "slip_friction"
        res["slip_friction"] = {
            "curve": st.case(f"srm curve {EMPTY} {sf}", srm, inputs=_pre_form(EMPTY, sf), name=EMPTY,
                             radius=RADIUS, cant=CANT, track=TRACK, v_start=140.0, v_end=42.0,
                             friction_scale=1.0, vehicle_ramp=False, wedge_form=sf),
            "tangent": st.case(f"srm tangent {EMPTY} {sf}", srm, inputs=_pre_form(EMPTY, sf),
                               name=EMPTY, radius=None, cant=0.0, track=TRACK, v_start=200.0,
                               v_end=42.0, friction_scale=1.0, vehicle_ramp=False, wedge_form=sf)}
        res["smoothing"] = {fs: srm_curve(EMPTY, friction_scale=fs) for fs in (3.0, 1.0 / 3.0)}
        res["smoothing"][1.0] = res["srm"][EMPTY]
        res["tracks"] = {trk: srm_curve(EMPTY, track=trk) for trk in ("rigid", "ballasted-passenger")}
        res["tracks"][TRACK] = res["srm"][EMPTY]
    return res


def rows(st, res) -> None:
    """railhunt beside the paper: ``st.compare`` where the paper gives a number or a statement,
    ``st.value`` where it does not."""
    src = "Wang & Liu 2012"
    for n, pr in res["properties"].items():
        st.value(f"{n}: total mass", pr["total_mass_kg"] / 1000, unit="t",
                 note="4 x 25 t axle load / C70 tare (tests/test_heavy_haul.py)")
        st.value(f"{n}: static wheel load", pr["wheel_load_n"] / 1000, unit="kN")
        st.value(f"{n}: second-order DOF", pr["dofs"], note="seed 000 Table 1: 47 (side frames with x, "
                 "the derived wedge warp restraint k_warp)")
    c = res["conicity"]
    sh = np.array(c["shift_m"])
    band = (sh >= 4e-3 - 1e-9) & (sh <= 8e-3 + 1e-9)
    tmin = float(np.nanmin(np.array(c["tangent"])[band]))
    cmin = float(np.nanmin(np.array(c["curve_1mm_about_offset"])[band]))
    st.compare("equivalent conicity above 0.1 for shifts 4-8 mm, tangent (1 = yes)",
               float(tmin > 0.1), 1.0, abs=0.0, source=f"{src}, Fig. 7",
               reason="a statement of the paper", method=f"EN 15302 conicity, min {tmin:.3f}")
    st.compare("equivalent conicity above 0.1 for shifts 4-8 mm, curve (1 = yes)",
               float(cmin > 0.1), 1.0, abs=0.0, source=f"{src}, Fig. 7",
               reason="a statement of the paper", method=f"1 mm about the offset, min {cmin:.3f}")
    low = band & (sh <= 6e-3 + 1e-9)
    higher = bool(np.all(np.array(c["curve_1mm_about_offset"])[low] > np.array(c["tangent"])[low]))
    st.compare("conicity higher on the curve than on tangent, 4-6 mm (1 = yes)", float(higher),
               1.0, abs=0.0, source=f"{src}, Fig. 7", reason="a statement of the paper")

    e = res["srm"][EMPTY]
    vn_e = _kmh(e["V_n_m_s"])
    st.compare("empty: nonlinear critical speed V_n, R 600 m / 55 mm", vn_e, PAPER["V_n_curve_kmh"],
               rel=TOL_SPEED, unit="km/h", source=f"{src}, section 5, Fig. 14",
               method="speed-reducing method 140 -> 42 km/h, 8 mm, refined by constant-speed runs",
               reason="10 %: another parameter set",
               expect_difference=COMPOSITE + f"; railhunt's cycle just above V_n is at "
               f"{_nan(e['frequency_hz']):.2f} Hz on {e['observed']} (wavelength "
               f"{e['V_n_m_s'] / e['frequency_hz']:.1f} m), not the paper's 6.5 Hz")
    st.compare("empty: maximum operating speed V_n / 1.2", vn_e / 1.2, PAPER["v_max_kmh"],
               rel=TOL_SPEED, unit="km/h", source=f"{src}, section 5 (Wang's ratio 1.2)",
               reason="follows V_n", expect_difference="follows V_n (row above)")
    large, small = _rings(e, e["V_n_m_s"], 140.0 * KMH)
    st.compare("empty: 'large ring', largest shift towards the outer rail above V_n", large * 1e3,
               PAPER["large_ring_mm"], rel=TOL_RING, unit="mm", source=f"{src}, Fig. 14",
               method="extremes of the SRM history between V_n and 140 km/h",
               reason="25 %: read off the paper's figure, another parameter set",
               expect_difference=COMPOSITE)
    st.compare("empty: 'small ring', largest shift towards the inner rail above V_n", small * 1e3,
               PAPER["small_ring_mm"], rel=TOL_RING, unit="mm", source=f"{src}, Fig. 14",
               method="extremes of the SRM history between V_n and 140 km/h",
               reason="25 %: read off the paper's figure, another parameter set",
               expect_difference=COMPOSITE)
    ld = res["srm"][LOADED]
    vn_l = _kmh(ld["V_n_m_s"])
    st.value("loaded: nonlinear critical speed V_n, R 600 m / 55 mm", vn_l, unit="km/h",
             method="speed-reducing method 140 -> 42 km/h", note=f"status {ld['status']}, "
             f"{_nan(ld['frequency_hz']):.2f} Hz on {ld['observed']}")
    o_e, o_l = _vn_order(res["srm"][EMPTY]), _vn_order(ld)
    st.compare("empty is the harder case: V_n(empty) < V_n(loaded) on the curve (1 = yes)",
               float(o_e < o_l) if math.isfinite(o_e) and not math.isnan(o_l) else float("nan"),
               1.0, abs=0.0, source="issue 15 (freight practice; the paper studies one load case)",
               reason="a statement", method=f"{vn_e:.1f} vs {vn_l:.1f} km/h (loaded status "
               f"{ld['status']}" + (", V_n below the ramp's 42 km/h" if ld["status"] == "no_collapse"
                                    else "") + ")",
               expect_difference=load_restraint_evidence(res["properties"]))
    for n, t in res["tangent"].items():
        vt = _kmh(t["V_n_m_s"])
        tag = "empty" if n == EMPTY else "loaded"
        if n == EMPTY:
            st.compare("empty: nonlinear critical speed V_n, tangent", vt, PAPER["V_n_tangent_kmh"],
                       rel=TOL_SPEED, unit="km/h", source=f"{src}, section 5 (its ref. [17])",
                       method="speed-reducing method 200 -> 42 km/h, 8 mm",
                       reason="10 %: another parameter set", expect_difference=COMPOSITE)
        else:
            st.value("loaded: nonlinear critical speed V_n, tangent", vt, unit="km/h",
                     note=f"status {t['status']}")
        vc = _kmh(res["srm"][n]["V_n_m_s"])
        o_t, o_c = _vn_order(t), _vn_order(res["srm"][n])
        fc, ft = _nan(res["srm"][n].get("frequency_hz")), _nan(t.get("frequency_hz"))
        st.compare(f"{tag}: V_n tangent above V_n curve (1 = yes)",
                   float(o_t > o_c) if not (math.isnan(o_t) or math.isnan(o_c)) else float("nan"),
                   1.0, abs=0.0, source=f"{src}, section 5 (134 > 76.4 km/h)", reason="a statement",
                   method=f"{vt:.1f} vs {vc:.1f} km/h (curve status {res['srm'][n]['status']})",
                   expect_difference=(
                       "the paper states it for one wagon" if n != EMPTY else
                       f"on the 47-DOF composite both folds are of one flange-to-flange cycle "
                       f"({ft:.2f} Hz on tangent, {fc:.2f} Hz in the curve at V_n): the curve "
                       "lowers the Hopf point (the linear V_c) far more than the fold; the "
                       "paper's 134 km/h tangent speed is another paper's wagon (its ref. [17])"))

    sw = res["sweep"]
    st.value("sweep: V_n (lowest speed with a settled cycle from some offset)",
             _kmh(sw["V_n_sweep_m_s"]), unit="km/h", method="15 s runs, offsets " + ", ".join(
                 sorted({f"{p['disturbance'] * 1e3:g}" for p in sw["points"]})) + " mm")
    st.value("sweep: linear critical speed V_c on the curve", _kmh(sw["V_c_m_s"]), unit="km/h",
             note="the paper's V_B")
    per_speed = {}
    for b in sw["branches"]:
        for v in b["speed_m_s"]:
            per_speed[v] = per_speed.get(v, 0) + 1
    most = max(per_speed.values()) if per_speed else 0
    st.compare("sweep: most coexisting settled cycles at one speed", most, 2, abs=0.0,
               source=f"{src}, Figs. 12-13 (read as two coexisting attractors)",
               reason="a count", method="runs clustered by amplitude and offset "
               "(railhunt.stability.sweep.attractor_branches)",
               expect_difference="at each speed these offsets about the centred state reach "
               "one attractor: at 70 km/h 0 and 4 mm the small cycle (the sweep's second branch), "
               "none the large one, which lives there too (the 12 mm offset of the fold sweeps "
               "and of the sweep toward the cycle below reaches it: both rows find two; "
               "docs/heavy-haul.md)")
    regimes = sorted({p["regime"] for p in sw["points"]})
    st.value("sweep: regimes seen", ", ".join(regimes), note="stick-slip of the wedges does not "
             "appear as a regime of its own (slip-only friction)")

    if "saddle" in res:
        saddle_rows(st, res)
    if "saddle_cycle" in res:
        saddle_cycle_rows(st, res)
    if "saddle" in res or "saddle_cycle" in res:
        coexisting_cycle_rows(st, res)
    if "sweep_toward" in res:
        toward_sweep_rows(st, res)
    if "follow_small" in res:
        follow_rows(st, res)

    for key, label in (("route", "85 km/h (the paper's speed)"), ("route_ratio", "1.11 V_n")):
        if key not in res:
            continue
        r = res[key]
        secs = r["wheelsets"]["wheelset1"]["sections"]
        for sec in secs:
            # the wheelset that moves most in this section (the cycle may live on one bogie)
            ws, d = max(((wn, wd["sections"][sec]) for wn, wd in r["wheelsets"].items()
                         if sec in wd["sections"]), key=lambda t: t[1]["half_p2p_m"])
            st.value(f"{label}, {sec}: largest half peak-to-peak", d["half_p2p_m"] * 1e3,
                     unit="mm", note=f"{ws}; status {r['status']}, "
                     f"{r['speed_m_s'] / KMH:.1f} km/h")
        ws, fc = max(((wn, wd["sections"].get("full curve", {})) for wn, wd in
                      r["wheelsets"].items()), key=lambda t: t[1].get("half_p2p_m", 0.0))
        f, lam = _nan(fc.get("f_hz")), _nan(fc.get("wavelength_m"))
        hunts = math.isfinite(f) and fc.get("half_p2p_m", 0.0) > 1e-3
        why = COMPOSITE + (f"; at {r['speed_m_s'] / KMH:.1f} km/h railhunt's wagon "
                           + (f"hunts ({fc.get('half_p2p_m', 0.0) * 1e3:.1f} mm half peak-to-peak on "
                              f"{ws} in the curve)" if hunts else
                              "does not hunt") if key == "route" else "") + (
            "; Klingel's wavelength 2 pi sqrt(r0 a / lambda) with Fig. 7's conicity 0.1-0.3 is "
            "6.4-11 m: 3.6 m needs lambda = 0.95 (flange impacts, not tread hunting)")
        if math.isfinite(f):
            st.compare(f"{label}, full curve: dominant frequency of {ws}'s shift", f,
                       PAPER["f_85_hz"], rel=TOL_FREQ, unit="Hz", source=f"{src}, Fig. 8(b)",
                       reason="15 %: read off a spectrum, another parameter set",
                       expect_difference=why)
            st.compare(f"{label}, full curve: hunting wavelength V / f", lam,
                       PAPER["wavelength_85_m"], rel=TOL_FREQ, unit="m",
                       source=f"{src}, eq. (5)", reason="follows f", expect_difference=why)
        else:
            st.value(f"{label}, full curve: dominant frequency", "none (no oscillation)",
                     note=why)

    if "smoothing" in res:
        ref = _kmh(res["smoothing"][1.0]["V_n_m_s"])
        for fs in (3.0, 1.0 / 3.0):
            st.compare(f"V_n with the friction smoothing velocity x {fs:.3g}",
                       _kmh(res["smoothing"][fs]["V_n_m_s"]), ref, rel=0.05, unit="km/h",
                       source="railhunt at the default smoothing (a second computation)",
                       reason="5 %: dry friction results must not depend on the regularisation "
                       "(the refinement bracket is 0.2 %)")
    if "fold_sweeps" in res:
        fold_rows(st, res)
    if "slip_friction" in res:
        slip_friction_rows(st, res)
    if "tracks" in res:
        for trk, r in res["tracks"].items():
            st.value(f"empty: V_n on the curve, track '{trk}'", _kmh(r["V_n_m_s"]), unit="km/h",
                     note=f"{_nan(r['frequency_hz']):.2f} Hz on {r['observed']}")


def _saddle_merge(a, b):
    """The two saddle cases as one, by speed (a placeholder of the first pass passes through)."""
    if not isinstance(a, dict) or "saddles" not in a or not isinstance(b, dict) or "saddles" not in b:
        return a
    return dict(a, saddles=sorted(a["saddles"] + b["saddles"], key=lambda d: d["speed_m_s"]),
                wall_s=a["wall_s"] + b["wall_s"])


def _nan_tree(d):
    """JSON nulls (NaN in the cache) back to NaN, recursively."""
    if isinstance(d, dict):
        return {k: _nan_tree(v) for k, v in d.items()}
    if isinstance(d, list):
        return [_nan_tree(v) for v in d]
    return float("nan") if d is None else d


def _third_cycle_value(st, d, v, how, family, common) -> None:
    """The value row of a bisection that landed on a third, stable cycle (status
    ``"attractor"``: its run settled between the bracket ends and persisted for a further
    budget, :func:`railhunt.stability.edge_tracking._persistence`)."""
    p = d.get("persistence") or {}
    st.value(f"empty, R 600 m: a second stable cycle at {v:g} km/h (the bisection along the "
             f"{family} settled on it), half peak-to-peak", d["amplitude_m"] * 1e3, unit="mm",
             method=how, note=f"{d['observed']}; period {d['period_s']:.4f} s "
             f"({d['frequency_hz']:.2f} Hz); {p.get('amplitude_start_m', float('nan')) * 1e3:.3f} "
             f"-> {p.get('amplitude_end_m', float('nan')) * 1e3:.3f} mm over a further "
             f"{p.get('duration_s', float('nan')):g} s; " + common)


def coexisting_cycle_rows(st, res) -> None:
    """Two stable cycles at one speed on the curve: the stable (large) cycle and a smaller one
    that a bisection landed on (status ``"attractor"``), against the paper's large and small
    rings."""
    src = f"{SRC}, Figs. 12-14 ('two stable limit cycles')"
    third = []
    for key in ("saddle", "saddle_cycle"):
        for d in _nan_tree(res[key])["saddles"] if key in res else []:
            if d["status"] == "attractor":
                large = (d.get("stable_cycle") or {}).get("amplitude_m",
                                                          d["end_amplitudes_m"][1])
                third.append((d["speed_m_s"] / KMH, d["amplitude_m"], large, d["observed"]))
    third.sort()
    st.compare("two stable cycles coexist on the curve at one speed (1 = yes)",
               float(bool(third)), 1.0, abs=0.0, source=src, reason="a statement",
               method="; ".join(f"{v:g} km/h: {a * 1e3:.2f} mm ({o}) beside {b * 1e3:.2f} mm"
                                for v, a, b, o in third) or "no bisection settled on a cycle",
               expect_difference=None if third else
               "the sweep from several offsets finds one attractor per speed, and no bisection "
               "between the rest state and the stable cycle settled on a third")
    if third:
        v, a, b, _ = max(third, key=lambda x: x[1])
        st.compare(f"small ring: the smaller stable cycle at {v:g} km/h", a * 1e3,
                   PAPER["small_ring_mm"], rel=TOL_RING, unit="mm", source=src,
                   method="half peak-to-peak of the wheelset that moves most",
                   reason=f"the rings' tolerance (TOL_RING {TOL_RING:g})",
                   expect_difference="railhunt's smaller cycle lies below the paper's small ring: "
                   "the composite's parameters are substitutes (docs/heavy-haul.md)")
        st.compare(f"large ring: the stable cycle beside it at {v:g} km/h", b * 1e3,
                   PAPER["large_ring_mm"], rel=TOL_RING, unit="mm", source=src,
                   method="half peak-to-peak of the wheelset that moves most",
                   reason=f"the rings' tolerance (TOL_RING {TOL_RING:g})",
                   expect_difference="below the paper's large ring (docs/heavy-haul.md)")


def toward_sweep_rows(st, res) -> None:
    """The sweep with a start half-way from the curving equilibrium to the stable cycle beside
    the 8 mm offset: both rings as separate branches of one sweep (issue 15: "found as separate
    branches by the sweep with several disturbances")."""
    sw = _nan_tree(res["sweep_toward"])
    src = f"{SRC}, Figs. 12-14 ('two stable limit cycles')"
    how = ("15 s runs continued until settled (up to 60 s) from " + " and ".join(
        f"{d * 1e3:g} mm" if isinstance(d, float) else d for d in TOWARD_DISTURBANCES)
        + " (railhunt.stability.sweep.attractor_branches)")
    per_speed: dict = {}
    for b in sw["branches"]:
        for v, a in zip(b["speed_m_s"], b["peak_to_peak_m"]):
            per_speed.setdefault(round(v / KMH, 3), []).append(0.5 * a)
    for p in sw["points"]:
        v = p["speed_m_s"] / KMH
        d = p["disturbance"]
        label = f"{d * 1e3:g} mm" if isinstance(d, float) else d
        amp = 0.5 * p["peak_to_peak_m"] * 1e3
        st.value(f"sweep toward the cycle, {v:g} km/h from {label}",
                 amp if p["status"] == "ok" else p["status"], unit="mm" if p["status"] == "ok" else "",
                 method="half peak-to-peak of the wheelset that moves most, last piece",
                 note=f"{p['regime']}" + (f", {p['frequency_hz']:.2f} Hz"
                                          if math.isfinite(_nan(p["frequency_hz"])) else ""))
    most = max((len(a) for a in per_speed.values()), default=0)
    st.compare("sweep with a start toward the stable cycle: most coexisting settled cycles at one "
               "speed", most, 2, abs=0.0, source=src, reason="a count", method=how + "; " + "; ".join(
                   f"{v:g} km/h: " + ", ".join(f"{a * 1e3:.2f}" for a in sorted(amps, reverse=True))
                   + " mm" for v, amps in sorted(per_speed.items())),
               expect_difference=None if most >= 2 else
               "the start half-way to the stable cycle ended on the rest state or on that cycle")
    two = {v: sorted(a) for v, a in per_speed.items() if len(a) >= 2}
    if two:
        v = min(two)
        st.compare(f"small ring from the sweep at {v:g} km/h", two[v][0] * 1e3,
                   PAPER["small_ring_mm"], rel=TOL_RING, unit="mm", source=src, method=how,
                   reason=f"the rings' tolerance (TOL_RING {TOL_RING:g})",
                   expect_difference="the bisection's smaller cycle, found again by the sweep: "
                   "below the paper's small ring with the composite's substitute parameters "
                   "(docs/heavy-haul.md)")
        st.compare(f"large ring from the sweep at {v:g} km/h", two[v][-1] * 1e3,
                   PAPER["large_ring_mm"], rel=TOL_RING, unit="mm", source=src, method=how,
                   reason=f"the rings' tolerance (TOL_RING {TOL_RING:g})",
                   expect_difference="below the paper's large ring (docs/heavy-haul.md)")


def follow_rows(st, res) -> None:
    """The large and the small stable cycle followed in speed by runs (issue 15: "followed by
    continuation"): where each lives and how it is lost, the large one's fold against the
    speed-reducing V_n."""
    src = f"{SRC}, Figs. 12-14 ('two stable limit cycles')"
    vn = _kmh(res["srm"][EMPTY]["V_n_m_s"])
    spans = {}
    for key, what in (("follow_large", "large"), ("follow_small", "small")):
        f = _nan_tree(res[key])
        b = f["branches"][0]
        sp = [v / KMH for v in b["speed_m_s"]]
        dn, up = f["followed"]["down"] or {}, f["followed"]["up"] or {}
        how = (f"from {f['disturbance']} at {f['start_kmh']:g} km/h, runs of 15 s (extended up "
               f"to 45 s) from each speed's end state (follow_cycle); {f['wall_s']:.0f} s wall")
        if not sp:
            st.value(f"{what} cycle followed in speed", "not found", method=how,
                     note="; ".join(f["warnings"]))
            continue
        spans[what] = (min(sp), max(sp))
        amps = b["amplitude_m"]
        lost = lambda r: (f"lost at {_kmh(r['lost_at_m_s']):.2f} km/h: {r['reason']}"
                          if r.get("status") == "lost" else f"{r.get('status', 'not run')}")
        st.value(f"{what} cycle followed in speed: lowest speed on it", min(sp), unit="km/h",
                 method=how, note=f"down: {lost(dn)}")
        st.value(f"{what} cycle followed in speed: highest speed on it", max(sp), unit="km/h",
                 method=how, note=f"up: {lost(up)}" + ("; the grid's end" if up.get("status") == "ok"
                                                       else ""))
        st.value(f"{what} cycle followed in speed: half peak-to-peak from its lowest to its highest "
                 "speed", f"{amps[0] * 1e3:.2f} to {amps[-1] * 1e3:.2f} mm", method=how,
                 note="wheelsets: " + ", ".join(sorted(set(b.get("observed", [])))))
    if "large" in spans:
        step = FOLLOW_LARGE[0][1] - FOLLOW_LARGE[0][0]
        st.compare("large cycle followed down: its lowest speed against the speed-reducing V_n",
                   spans["large"][0], vn, abs=step + 0.002 * vn, unit="km/h",
                   source="railhunt's speed-reducing method (a second method)",
                   reason=f"one grid step ({step:g} km/h) plus the speed-reducing refinement's "
                   "bracket (0.2 %)", method=f"follow_cycle down in {step:g} km/h steps")
    if "large" in spans and "small" in spans:
        lo, hi = max(spans["large"][0], spans["small"][0]), min(spans["large"][1], spans["small"][1])
        st.value("speeds where the small and the large cycle coexist (both followed)",
                 f"{lo:.2f}-{hi:.2f} km/h" if hi >= lo else "none",
                 method="the overlap of the two followed branches' speeds",
                 note=f"{src} draws the two rings at one speed and gives no range")


def saddle_rows(st, res) -> None:
    """The unstable cycle between the equilibrium and the stable cycle (the paper's branch BD of
    Fig. 13, drawn there without numbers), by bisection of the start offset."""
    sd = _nan_tree(res["saddle"])
    src = f"{SRC}, Fig. 13 and section 4"
    vn = _kmh(res["srm"][EMPTY]["V_n_m_s"])
    vc = _kmh(res["sweep"]["V_c_m_s"])
    how = (f"bisection of the start offset about the curving equilibrium to {sd['tol']:g}, "
           f"{sd['refinements']} edge-tracking restart(s), runs of {sd['duration_s']:g} s "
           "(extended up to 3x)")
    for d in sd["saddles"]:
        v = d["speed_m_s"] / KMH
        common = (f"start-offset bracket {d['bracket_m'][0] * 1e3:.4f}-{d['bracket_m'][1] * 1e3:.4f} mm; "
                  f"stable cycle {d['end_amplitudes_m'][1] * 1e3:.2f} mm; {d['n_runs']} runs, "
                  f"{d['wall_time_s']:.0f} s wall"
                  + (f"; {len(d['failed_runs'])} runs derailed/diverged (counted as grown)"
                     if d["failed_runs"] else ""))
        if d["status"] == "ok":
            st.value(f"empty, R 600 m: unstable cycle at {v:g} km/h (bisection), half peak-to-peak",
                     d["amplitude_m"] * 1e3, unit="mm", method=how,
                     note=f"{d['observed']}; period {d['period_s']:.4f} s ({d['frequency_hz']:.2f} "
                     f"Hz); lingered {d['lingering_s']:.0f} s; " + common)
        elif d["status"] == "not-measured":
            parted = ", ".join(f"{g['parted_s']:.2f}" for g in d["stages"])
            st.value(f"empty, R 600 m: basin edge at {v:g} km/h (bisection; no cycle to "
                     "linger on), half peak-to-peak where the bracket runs part",
                     d["edge_amplitude_m"] * 1e3, unit="mm", method=how,
                     note=f"the bracket runs part {parted} s after each start (within three "
                     "cycles at every stage): the boundary along the start offsets is a switch of "
                     "the dry-friction elements, not the stable manifold of a saddle cycle; "
                     + common)
        elif d["status"] == "attractor":
            _third_cycle_value(st, d, v, how, "start offsets", common)
        else:
            st.value(f"empty, R 600 m: unstable cycle at {v:g} km/h (bisection)",
                     d["status"], note=d["reason"])
    found = [d for d in sd["saddles"] if d["status"] in ("ok", "not-measured")]
    ok = [d for d in found if d["status"] == "ok"]
    amp = lambda d: d["amplitude_m"] if d["status"] == "ok" else d["edge_amplitude_m"]
    dry = ("dry friction: the wedges' and centre plates' slip switches decide within the first "
           "cycles which way a start goes, so the runs from the basin boundary do not linger on "
           "a periodic orbit (the smooth Cooperrider bogie's do: tests/test_edge_tracking.py); "
           "the edge amplitude is where they cross the boundary")
    st.compare("unstable cycle measured (runs linger on it) at every speed asked (share)",
               len(ok) / max(1, len(sd["saddles"])), 1.0, abs=0.0,
               source=f"{src}: dashed branch BD between V_D and V_B", reason="a statement",
               method=f"{len(ok)} of {len(sd['saddles'])} speeds",
               expect_difference=dry if len(ok) < len(sd["saddles"]) else None)
    inside = all(vn < d["speed_m_s"] / KMH < vc for d in found) if math.isfinite(vn) else False
    st.compare("basin boundary found between V_n (fold) and V_c (Hopf) at every speed asked "
               "(1 = yes)", float(len(found) == len(sd["saddles"]) and inside), 1.0, abs=0.0,
               source=f"{src}: V_D < V < V_B, the interval where the motion depends on the "
               "disturbance", reason="a statement", method=f"V_n {vn:.1f} km/h "
               f"(speed-reducing), V_c {vc:.1f} km/h; bracketed at {len(found)} of "
               f"{len(sd['saddles'])} speeds",
               expect_difference=None if len(found) == len(sd["saddles"]) else
               "where a speed has no bracket, both start offsets (0.1 mm and the 8 mm nominal, "
               "about the curving equilibrium) decayed: near the fold the basin boundary crosses "
               "the start-offset line beyond 8 mm (as on the Cooperrider at 53.0-53.3 m/s; the "
               "sweep's cycles near V_n came from offsets about the centred state)")
    if found:
        between = all(d["end_amplitudes_m"][0] < amp(d) < d["end_amplitudes_m"][1] for d in found)
        st.compare("unstable cycle / edge between the rest state and the stable cycle at each "
                   "speed (1 = yes)", float(between), 1.0, abs=0.0,
                   source=f"{src}: BD lies between AB and CD", reason="a statement",
                   method=", ".join(f"{amp(d) * 1e3:.2f} < {d['end_amplitudes_m'][1] * 1e3:.2f}"
                                    for d in found) + " mm")
    if len(found) >= 2:
        a = [amp(d) for d in sorted(found, key=lambda d: d["speed_m_s"])]
        st.compare("unstable cycle / edge shrinks towards V_c (amplitude falls with speed; 1 = yes)",
                   float(all(x > y for x, y in zip(a, a[1:]))), 1.0, abs=0.0,
                   source=f"{src}: BD falls from D (the fold) to B (zero amplitude at V_B)",
                   reason="a statement", method=", ".join(f"{x * 1e3:.2f}" for x in a) + " mm")


def saddle_cycle_rows(st, res) -> None:
    """The unstable cycle near the fold by bisection along the segment from the curving
    equilibrium to the stable cycle (where the start-offset line may find none)."""
    sd = _nan_tree(res["saddle_cycle"])
    src = f"{SRC}, Fig. 13 and section 4"
    how = (f"bisection of s in x_e + s (x_c - x_e) (x_c on the stable cycle, carried down from "
           f"{max(sd['speeds_kmh']):g} km/h or above) to {sd['tol']:g}, {sd['refinements']} edge-tracking "
           f"restart(s), runs of {sd['duration_s']:g} s (extended up to 3x)")
    for d in sd["saddles"]:
        v = d["speed_m_s"] / KMH
        sc = d.get("stable_cycle") or {}
        tried = "; ".join(f"phase {a['phase']}: {a['status']}, s {a['bracket'][0]:.6f}, parted "
                          + ", ".join(f"{p:.2f}" for p in a["parted_s"] if p is not None) + " s"
                          for a in d.get("attempts", []))
        common = (f"stable cycle {sc.get('amplitude_m', float('nan')) * 1e3:.2f} mm; {tried}; "
                  f"{d['n_runs']} runs, {d['wall_time_s']:.0f} s wall"
                  + (f"; {len(d['failed_runs'])} runs derailed/diverged (counted as grown)"
                     if d["failed_runs"] else ""))
        if d["status"] == "ok":
            st.value(f"empty, R 600 m: unstable cycle at {v:g} km/h (bisection toward the stable "
                     "cycle), half peak-to-peak", d["amplitude_m"] * 1e3, unit="mm", method=how,
                     note=f"{d['observed']}; period {d['period_s']:.4f} s ({d['frequency_hz']:.2f} "
                     f"Hz); lingered {d['lingering_s']:.1f} s; " + common)
        elif d["status"] == "not-measured":
            st.value(f"empty, R 600 m: basin edge at {v:g} km/h (bisection toward the stable "
                     "cycle; no cycle to linger on), half peak-to-peak where the runs part",
                     d["edge_amplitude_m"] * 1e3, unit="mm", method=how,
                     note=f"{d.get('reason') or 'no saddle cycle the runs follow'}; " + common)
        elif d["status"] == "attractor":
            _third_cycle_value(st, d, v, how, "segment toward the stable cycle", common)
        else:
            st.value(f"empty, R 600 m: unstable cycle at {v:g} km/h (bisection toward the stable "
                     "cycle)", d["status"], note=d["reason"])
    ok = [d for d in sd["saddles"] if d["status"] == "ok"]
    at_ok = ", ".join(f"{d['speed_m_s'] / KMH:g}" for d in ok) or "none"
    st.compare("unstable cycle measured toward the stable cycle at every speed asked between the "
               f"fold and {max(sd['speeds_kmh']):g} km/h (share)", len(ok) / max(1, len(sd["saddles"])), 1.0, abs=0.0,
               source=f"{src}: dashed branch BD reaches the fold D", reason="a statement",
               method=f"{len(ok)} of {len(sd['saddles'])} speeds ({at_ok} km/h)",
               expect_difference=None if len(ok) == len(sd["saddles"]) else
               "where the segment from the rest state to the stable cycle crosses the basin of "
               "a third, stable cycle, the bisection lands on that cycle (status 'attractor', "
               "rows above), not on the saddle; where the bracket runs part within three cycles "
               "at every phase of the stable cycle, the basin boundary there is a switch of a "
               "non-smooth element (the state difference of the bracket pair jumps by two "
               "orders in one sample once per cycle, at the largest lateral excursion), not the "
               "stable manifold of a periodic orbit the runs can follow; see docs/heavy-haul.md")
    if ok:
        between = all(d["end_amplitudes_m"][0] < d["amplitude_m"] < d["end_amplitudes_m"][1]
                      for d in ok)
        st.compare("unstable cycle toward the stable cycle between the rest state and the stable "
                   "cycle (1 = yes)", float(between), 1.0, abs=0.0,
                   source=f"{src}: BD lies between AB and CD", reason="a statement",
                   method=", ".join(f"{d['amplitude_m'] * 1e3:.2f} < "
                                    f"{d['end_amplitudes_m'][1] * 1e3:.2f}" for d in ok) + " mm")
    if len(ok) >= 2:
        a = [d["amplitude_m"] for d in sorted(ok, key=lambda d: d["speed_m_s"])]
        st.compare("unstable cycle toward the stable cycle grows towards the fold (amplitude falls "
                   "with speed; 1 = yes)", float(all(x > y for x, y in zip(a, a[1:]))), 1.0,
                   abs=0.0, source=f"{src}: BD rises from B to the fold D", reason="a statement",
                   method=", ".join(f"{x * 1e3:.2f}" for x in a) + " mm, speed rising")


def _cycles(sw, v_below: float) -> list:
    """The settled oscillations (regime periodic, quasi-periodic or chaotic, peak-to-peak above
    2 mm: a 1 mm cycle, the ramp's threshold) of a sweep below ``v_below`` [km/h]."""
    from railhunt.assess.regime import OSCILLATING

    return [p for p in sw["points"] if p["speed_m_s"] < v_below * KMH
            and p["regime"] in OSCILLATING and p["peak_to_peak_m"] > 2e-3]


def fold_rows(st, res) -> None:
    """The wedge element below the speed-reducing V_n: short sweeps from several offsets with the
    smoothing velocity x 1/3, x 1, x 3 (does a cycle coexist below the fold at any smoothing?)."""
    fold = res["fold_sweeps"]
    ref = fold[1.0]
    speeds = sorted({round(p["speed_m_s"] / KMH) for p in ref["points"]})
    offs = ", ".join(sorted({f"{p['disturbance'] * 1e3:g}" for p in ref["points"]}, key=float))
    step = min(np.diff(speeds)) if len(speeds) > 1 else float("nan")
    top = speeds[-1]
    for fs, sw in fold.items():
        q = {1.0: "x 1 (the presets')", 3.0: "x 3"}.get(fs, "x 1/3")
        cyc = _cycles(sw, top - 0.5)
        st.value(f"empty, wedge element: settled cycles at {speeds[0]}-{speeds[-2]} km/h from "
                 f"offsets {offs} mm, smoothing {q}", len(cyc),
                 method="sweep, 15 s runs continued until settled (up to 60 s)",
                 note=f"lowest speed with a settled cycle in {speeds[0]}-{top} km/h: "
                 f"{_kmh(sw['V_n_sweep_m_s']):.0f} km/h; {len(sw['points'])} runs, {sw['wall_s']:.0f} s")
        at_top = sorted((0.5 * a for b in sw["branches"] for v, a in zip(b["speed_m_s"], b["peak_to_peak_m"])
                         if round(v / KMH) == top), reverse=True)
        st.value(f"empty, wedge element: coexisting settled cycles at {top} km/h from offsets "
                 f"{offs} mm, smoothing {q}", len(at_top),
                 method="runs clustered by amplitude and offset (attractor_branches)",
                 note="half peak-to-peak " + (", ".join(f"{a * 1e3:.2f}" for a in at_top) + " mm"
                                              if at_top else "none"))
        if fs != 1.0:
            st.compare(f"empty, wedge element: lowest speed with a settled cycle (sweep), smoothing {q}",
                       _kmh(sw["V_n_sweep_m_s"]), _kmh(ref["V_n_sweep_m_s"]), abs=float(step),
                       unit="km/h", source="railhunt at the presets' smoothing (a second computation)",
                       reason=f"one step of the speed grid ({step:g} km/h): dry friction results "
                       "must not depend on the regularisation")
    vn = _kmh(res["srm"][EMPTY]["V_n_m_s"])
    st.compare("empty, wedge element: lowest speed with a settled cycle (sweep) against the "
               "speed-reducing V_n", _kmh(ref["V_n_sweep_m_s"]), vn, abs=float(step), unit="km/h",
               source="railhunt's speed-reducing method (a second method)",
               reason=f"the sweep's speed grid: its lowest cycle lies less than one step "
               f"({step:g} km/h) above the fold")


def slip_friction_rows(st, res) -> None:
    """The earlier wedge substitution (two slip_friction elements per side) beside the wedge
    element and the paper; rows and a section of their own."""
    sf = res["slip_friction"]
    main = {"curve": res["srm"][EMPTY], "tangent": res["tangent"][EMPTY]}
    lines = ["| empty wagon, heavy-haul track | wedge element (the presets', the main model) | "
             "slip_friction (earlier substitution) | paper |", "|---|---|---|---|"]
    for w, pk, where in (("curve", "V_n_curve_kmh", "R 600 m / 55 mm"),
                         ("tangent", "V_n_tangent_kmh", "tangent")):
        r, o = main[w], sf[w]
        vo = _kmh(o["V_n_m_s"])
        st.compare(f"slip_friction substitution: empty V_n, {where}", vo, PAPER[pk], rel=TOL_SPEED,
                   unit="km/h", source=f"{src_short()}, section 5",
                   method="the wedges as 2 x slip_friction per side (studies/heavy_haul_presets.py "
                   "wedge_form = 'slip_friction'), speed-reducing method as above",
                   reason="10 %: another parameter set",
                   note=f"status {o['status']}, {_nan(o['frequency_hz']):.2f} Hz on {o['observed']}; "
                   f"ramp collapse {_kmh(o['ramp_collapse_m_s']):.1f} km/h",
                   expect_difference=COMPOSITE.replace("its wedges are the slip-only wedge element",
                                                       "its wedges here the slip_friction pair"))
        st.value(f"V_n change wedge element - slip_friction, empty, {where}",
                 _kmh(r["V_n_m_s"]) - vo, unit="km/h")
        lines.append(f"| V_n, {where} | {_kmh(r['V_n_m_s']):.2f} km/h ({_nan(r['frequency_hz']):.2f} Hz, "
                     f"collapse {_kmh(r['ramp_collapse_m_s']):.1f}) | {vo:.2f} km/h "
                     f"({_nan(o['frequency_hz']):.2f} Hz, collapse {_kmh(o['ramp_collapse_m_s']):.1f}) | "
                     f"{PAPER[pk]:g} km/h |")
    st.section("The earlier wedge substitution (slip_friction) beside the wedge element",
               "The presets' wedges are the engine's `wedge` element (direction-dependent column "
               "load F_s / (tan a -+ mu), friction circle over the vertical and lateral sliding); "
               "before it each side's wedges were two slip-only `slip_friction` elements with the "
               "full mu N each (the mu -> 0 statics). Every other row of this study is the wedge "
               "element's.\n\n" + "\n".join(lines))


def src_short() -> str:
    return "Wang & Liu 2012"


def modes_section(res) -> str:
    lines = ["| mode | loaded [Hz] | empty [Hz] | damping ratio loaded / empty |",
             "|---|---|---|---|"]
    lo, em = res["properties"][LOADED]["modes"], res["properties"][EMPTY]["modes"]
    for k in lo:
        lines.append(f"| {k} | {lo[k]['f_hz']:.2f} | {em[k]['f_hz']:.2f} | "
                     f"{lo[k]['zeta']:.3f} / {em[k]['zeta']:.3f} |")
    return ("Friction removed (wedges and centre plate sliding freely), wheelsets held, rigid "
            "track: the Jacobian's eigenvalues at the static equilibrium, each mode named by its "
            "largest kinetic-energy shares.\n\n" + "\n".join(lines))


def main(argv=None) -> int:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from studylib import Study

    with Study.from_args(NAME, argv, title=TITLE, paper=PAPER_REF, script=__file__) as st:
        prefetch(st, st.quick)
        res = run_study(st, st.quick)
        rows(st, res)
        st.section("Main modes (suspension natural frequencies)", modes_section(res))
        st.note("Wheelset and vehicle: the composite presets heavy-haul-3piece and "
                "heavy-haul-3piece-empty (studies/heavy_haul_presets.py, docs/heavy-haul.md) on "
                "the 'heavy-haul' five-parameter track under every wheel.")
        st.note("Speed-reducing method: the plain ramp (railhunt.stability.ramp, 0.5 m/s^2, "
                "8 mm on the leading wheelset about the curving equilibrium), V_n = the lowest "
                "speed at which any wheelset keeps a cycle above 1 mm, refined by constant-speed "
                "runs; the per-bogie ramps of vehicle_ramp_critical_speed are left out for the "
                "CPU budget of this machine.")
        st.note("Wedge dampers: the presets' engine `wedge` element (Barber statics, column load "
                "F_s / (tan a -+ mu) while the bolster moves down / up, friction circle over the "
                "vertical and lateral sliding, slip only) is the study's main model: every row is "
                "its result except the slip_friction rows and section (the earlier substitution, "
                "two slip-only elements per side with the full mu N each).")
        st.note("The wedge element's V_n on the curve was once recorded as 77.8 km/h at the "
                "presets' smoothing (98.1-98.4 km/h at three others), a cached case of the freight "
                "session (2026-12-18) that no committed code reproduces: the same speed-reducing "
                "run with the code of that session's commit (d5bd166) and with main (b53ff58) both "
                "give 98.39 km/h, with the same ramp collapse (92.1 km/h) and the same ten "
                "refinement runs. The sweeps below the fold rows test the other reading (a second "
                "cycle between 78 and 98 km/h): no cycle settles there from any offset at any of "
                "the three smoothings.")
        st.note("Continuation of the curve's cycle (periodic orbits with Floquet multipliers, "
                "railhunt.stability.cycle_continuation) is not run here: too slow on this wagon "
                "for the study's budget, and its multipliers are unreliable. One-off runs "
                "(docs/heavy-haul.md, section 'Continuation'): with the wedge element on the "
                "heavy-haul track, continuation_critical_speed from 101 km/h followed the cycle "
                "(period 0.436 s, 5.6 mm) down to 100.4 km/h in 14 orbits and 435 s, steps of "
                "0.03-0.05 km/h, monodromy errors 0.07-0.42 (reliable below 0.01); earlier, on "
                "rigid track with the slip_friction wedges, from 115 to 114.3 km/h in 300 s. "
                "The unstable cycle between the equilibrium and the stable cycle is computed "
                "instead by bisection of the start offset and edge tracking "
                "(railhunt.stability.edge_tracking, no monodromy matrix): the 'unstable cycle' "
                "rows and fig13_unstable_branch.png.")
        figures(st, res)
    return 0


def figures(st, res):
    """Fig. 7 (conicity), Fig. 8 (the wagon through the curve), Fig. 14 (SRM), the sweep."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = res["conicity"]
    fig, ax = plt.subplots(figsize=(6, 4))
    sh = np.array(c["shift_m"]) * 1e3
    ax.plot(sh, c["tangent"], "o-", label="tangent: EN 15302, amplitude = shift")
    ax.plot(sh, c["curve_1mm_about_offset"], "s-", label="curve: 1 mm about the offset")
    ax.plot(sh, c["secant"], ":", label="secant $-\\Delta r / 2y$")
    ax.axhline(0.1, color="0.5", lw=0.8)
    ax.set_xlabel("lateral shift [mm]")
    ax.set_ylabel("equivalent conicity [-]")
    ax.set_title("LM / UIC60 1:40, flange back 1353 mm (seed 000 Fig. 7)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    st.figure(fig, "fig7_conicity.png", "Equivalent conicity of LM on UIC60 1:40 against the "
              "lateral shift (seed 000 Fig. 7)")
    for key in ("route", "route_ratio"):
        if key not in res:
            continue
        r = res[key]
        fig, ax = plt.subplots(figsize=(8, 4))
        for w, d in r["wheelsets"].items():
            ax.plot(d["s"], np.array(d["y"]) * 1e3, lw=0.8, label=w)
        for s in r["segments_s"][1:-1]:
            ax.axvline(s, color="0.6", lw=0.8, ls="--")
        ax.set_xlabel("position s [m]")
        ax.set_ylabel("lateral shift y [mm] (+ towards the inner rail)")
        v = r["speed_m_s"] / KMH
        ax.set_title(f"empty wagon at {v:.0f} km/h, R 600 m / 55 mm (seed 000 Fig. 8)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        st.figure(fig, f"fig8_route_{v:.0f}kmh.png", f"The empty wagon at {v:.0f} km/h through "
                  "tangent, entry transition, curve, exit transition (dashed: segment ends)")
    for key in ("srm", "tangent"):
        fig, ax = plt.subplots(figsize=(8, 4))
        for n, r in res[key].items():
            h = r["history"]
            ax.plot(np.array(h["v"]) / KMH, np.array(h["y"]) * 1e3, lw=0.5,
                    label=f"{n} ({r['observed']})")
            if math.isfinite(_nan(r["V_n_m_s"])):
                ax.axvline(r["V_n_m_s"] / KMH, ls=":", color=ax.lines[-1].get_color())
        ax.axvline(PAPER["V_n_curve_kmh" if key == "srm" else "V_n_tangent_kmh"], color="k",
                   lw=1, label="paper V_n")
        ax.invert_xaxis()
        ax.set_xlabel("speed [km/h] (decreasing)")
        ax.set_ylabel("lateral shift [mm]")
        ax.set_title("speed-reducing method " + ("on R 600 m / 55 mm (seed 000 Fig. 14)"
                                                 if key == "srm" else "on tangent track"))
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        st.figure(fig, f"fig14_srm_{key}.png", "Speed-reducing method: the observed wheelset's "
                  "lateral shift against the decreasing speed (dotted: railhunt's V_n)")
    from railhunt.plot.bifurcation import plot_bifurcation

    sw = res["sweep"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    br = [dict(b, label=f"attractor {k + 1}",
               amplitude_m=(np.array(b["peak_to_peak_m"]) / 2).tolist())
          for k, b in enumerate(sw["branches"])]
    plot_bifurcation(br, linear_critical_speed=sw["V_c_m_s"],
                     nonlinear_critical_speed=sw["V_n_sweep_m_s"],
                     amplitude_label="half peak-to-peak of the most moving wheelset [mm]", ax=ax,
                     title="empty wagon, R 600 m / 55 mm, sweep with several offsets")
    fig.tight_layout()
    st.figure(fig, "fig13_sweep.png", "Constant-speed sweep with several initial offsets: the "
              "settled cycles grouped into attractors")
    if "saddle" in res:
        from railhunt.stability.edge_tracking import SaddleCycle, saddle_branch_dict

        sd = _nan_tree(res["saddle"])
        ok = [d for d in sd["saddles"] if d["status"] == "ok"]
        if "saddle_cycle" in res:  # the speeds toward the stable cycle, on the same branch
            ok = sorted(ok + [d for d in _nan_tree(res["saddle_cycle"])["saddles"]
                              if d["status"] == "ok"], key=lambda d: d["speed_m_s"])
        cyc = [SaddleCycle(d["speed_m_s"], "ok", True, amplitude=d["amplitude_m"],
                           period=d["period_s"], observed=d["observed"]) for d in ok]
        extra = [saddle_branch_dict(cyc)] if cyc else []
        edge = [d for d in sd["saddles"] if d["status"] == "not-measured"]
        if edge:
            extra.append({"label": "basin edge (bisection; runs part within 3 cycles)",
                          "speed_m_s": [d["speed_m_s"] for d in edge],
                          "amplitude_m": [d["edge_amplitude_m"] for d in edge],
                          "stable": [False] * len(edge)})
        for key, what in (("follow_large", "large cycle"), ("follow_small", "small cycle")):
            if key in res:
                b = dict(_nan_tree(res[key])["branches"][0])
                b["label"] = f"{what} followed (simulation)"
                extra.append(b)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        plot_bifurcation(br + extra, linear_critical_speed=sw["V_c_m_s"],
                         nonlinear_critical_speed=res["srm"][EMPTY]["V_n_m_s"],
                         amplitude_label="half peak-to-peak of the most moving wheelset [mm]",
                         ax=ax, title="empty wagon, R 600 m / 55 mm: sweep, followed cycles and "
                         "bisection")
        # the fold region: the saddle speeds (69-75 km/h), V_n 68.7 and V_c 76.0 km/h
        ax.set_xlim(62.0, 92.0)
        fig.tight_layout()
        st.figure(fig, "fig13_unstable_branch.png", "The sweep's settled cycles, the large and "
                  "the small stable cycle followed in speed by runs, and the unstable cycle "
                  "between them and the curving equilibrium, by bisection (dashed; V_n from the "
                  "speed-reducing method, V_c linear)")


if __name__ == "__main__":
    sys.exit(main())
