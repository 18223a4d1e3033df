"""``railhunt bifurcation``: amplitude of the hunting motion against speed.

Examples::

    railhunt bifurcation cooperrider --speeds 40m/s:62m/s:2m/s --method sweep --plot bif.png
    railhunt bifurcation cooperrider --speeds 45m/s:60m/s:1m/s --method continuation --json
    railhunt bifurcation cooperrider --speeds 52.8m/s:53.8m/s:0.5m/s --method bisection --json
"""

from __future__ import annotations

import typer

from .. import quantities as Q
from ..errors import InputError
from .common import (NETCDF_SUFFIXES, WHEELSET_HELP, as_option, emit_json, output_path,
                     partial_result, progress_enabled, store_path, vehicle_with_wheelsets, wrote)
from .progress import Interrupted, speed_progress
from .critical_speed import steady_curve_warnings
from .track_options import TrackOptions, track_options

__all__ = ["register", "run_bifurcation"]


def run_bifurcation(vehicle, speeds, method="sweep", disturbances="auto", duration=None,
                    discard="10s", out=None, plot=None, resume=None, track_opts: TrackOptions | None = None,
                    progress=True, workers=None, floquet="shooting", scheduler=None,
                    unstable_branch=False, toward="offset", follow_from=None):
    """Compute a bifurcation diagram and return the command's JSON dict.

    The sweep's runs are on the track case's steady curve, or on its route from ``s = 0`` when
    the case has an irregularity (every run meets it); a ``transition`` disturbance runs through
    the route's transition. The ramp and continuation are of the steady curve. What a method
    does not see of the route is named in ``warnings``. ``duration`` is the run length of the
    sweep (default 15 s) and of the bisection's runs (``--method bisection`` or
    ``unstable_branch``; default 30 s, :func:`railhunt.stability.edge_tracking.saddle_cycle`),
    whose start family is ``toward`` (``"offset"`` or ``"cycle"``: the segment from the
    equilibrium to the stable cycle, carried down in speed). ``--method follow`` follows the
    stable cycle one disturbance reaches at ``follow_from`` (default: the highest speed) down
    and up the speed grid, runs of ``duration`` (default 15 s).
    """
    from ..model.assemble import assemble
    from ..stability.bifurcation import (BIFURCATION_METHODS, bifurcation_diagram,
                                         check_disturbances, disturbance_keys, follow_start)
    from ..stability.model_flow import FLOQUET_METHODS
    from ..stability.settings import ContinuationSettings

    if method not in BIFURCATION_METHODS:
        raise InputError("--method", method, "one of " + ", ".join(BIFURCATION_METHODS))
    if floquet not in FLOQUET_METHODS:
        raise InputError("--floquet", floquet, "one of " + ", ".join(FLOQUET_METHODS))
    if scheduler is not None and method != "sweep":
        raise InputError("--scheduler", scheduler, "only with --method sweep (its cases run on "
                         "the cluster; ramps and continuation are sequential)")
    if resume is not None and method != "sweep":
        raise InputError("--resume", resume, "only with --method sweep (the case store keeps "
                         "the sweep's runs; a ramp or continuation is one sequential run)")
    if floquet != "shooting" and method != "continuation":
        raise InputError("--floquet", floquet, "shooting unless --method continuation "
                         "(only continued orbits have Floquet multipliers)")
    if unstable_branch and method != "sweep":
        raise InputError("--unstable-branch", method, "only with --method sweep (--method "
                         "bisection computes the unstable branch alone)")
    from ..stability.edge_tracking import FAMILIES

    if toward not in FAMILIES:
        raise InputError("--toward", toward, "one of " + ", ".join(FAMILIES))
    if toward != "offset" and not (method == "bisection" or unstable_branch):
        raise InputError("--toward", toward, "offset unless --method bisection or "
                         "--unstable-branch (the start family of the bisection)")
    if follow_from is not None and method != "follow":
        raise InputError("--follow-from", follow_from, "only with --method follow (the speed "
                         "where the followed cycle starts)")
    v = Q.speed_range(speeds, "--speeds")
    v_from = None if follow_from is None else Q.speed(follow_from, "--follow-from")
    auto = str(disturbances).strip().lower() == "auto"
    items = [d.strip() for d in str(disturbances).split(",") if d.strip()]
    if not items:
        raise InputError("--disturbances", disturbances, "a comma-separated list such as "
                         "2mm,8mm,half-sine:6mm:20m@50m,transition")
    with as_option("--disturbances", "disturbances", "disturbance"):
        dist = None if auto else disturbance_keys(items)
    bis_dur = None if duration is None else Q.duration(duration, "--duration")
    dur = Q.duration("15s" if duration is None else duration, "--duration")
    dis = Q.transient(discard, dur, "--discard")
    out = output_path(out, "--out", NETCDF_SUFFIXES)
    plot = output_path(plot, "--plot")
    resume = store_path(resume, "--resume")
    track = (track_opts or TrackOptions()).case()
    partial_result(method=method, track=track.summary(), speed_m_s=[], branches=[],
                   nonlinear_critical_speed_m_s=None, linear_critical_speed_m_s=None)
    model = assemble(vehicle, track, on_route=False)
    if auto:
        from ..stability.bifurcation import default_disturbances

        dist = disturbance_keys(default_disturbances(model))
    if method == "follow":
        if track.irregularity.components:
            raise InputError("--irregularity", track_opts.irregularity, "none with --method "
                             "follow (the cycle is followed on the steady curve)")
        if auto:
            dist = disturbance_keys([model.default_disturbance()])
        with as_option("--disturbances", "disturbances", "disturbance"), \
                as_option("--follow-from", "follow_from"):
            follow_start(model, v, dist, v_from)
    if method == "sweep":
        with as_option("--disturbances", "disturbances", "disturbance"):
            check_disturbances(model, dist)
    partial_result(vehicle=model.vehicle.name)
    warnings = steady_curve_warnings(track)
    if method == "sweep":
        # a sweep meets the route's irregularity in every run, and its transition in the
        # transition disturbance's runs
        warnings = [w for w in warnings if "irregularity" not in w
                    and not ("transition" in w and "transition" in dist)]
    on_point = done = None
    store = None
    if resume is not None and method == "sweep":
        from ..study.store import CaseStore

        # the one case store (railhunt.study.store): every input that changes a case's result
        # in its header; only this request's cases are taken from it
        vdata = model.vehicle.model_dump(mode="json")
        store = CaseStore(resume, {"method": "constant-speed sweep", "vehicle": model.vehicle.name,
                                   "vehicle_data": vdata, "parameter_hash": model.parameter_hash(),
                                   "track": model.track.summary(route=True), "duration_s": dur,
                                   "discard_s": dis, "stationary_tol_m": 1e-4},
                          ("speed_m_s", "disturbance_m"), resume=True, kind="sweep",
                          grid={"speeds_m_s": v.tolist(), "disturbances": list(dist)})
        warnings = warnings + list(store.repairs)
        asked = [{"speed_m_s": float(s), "disturbance_m": d} for s in v for d in dist]
        done = [(r["speed_m_s"], r["disturbance_m"]) for r in store.select(asked)]

        def on_point(p):
            store.append(p.to_record())

    extra_kw = ({"settings": ContinuationSettings(floquet=floquet)}
                if method == "continuation" else {})
    total = v.size * len(dist) if method == "sweep" else float(v[0])
    start = None if method == "sweep" else float(v[-1])
    if method == "bisection" and toward == "offset":  # one point per speed, from the lowest up
        total, start = float(v[-1]), float(v[0])
    if method == "follow":  # one step per speed, down from follow_from, then up
        total, start = v.size + int(v_from is not None and not any(abs(v - v_from) < 1e-9)), None
        extra_kw["follow_from"] = v_from
    if scheduler is not None:
        extra_kw["scheduler"] = scheduler
    if method == "bisection" or unstable_branch:
        extra_kw["bisection"] = {} if bis_dur is None else {"duration": bis_dur}
        if toward != "offset":
            extra_kw["bisection"]["toward"] = toward
        extra_kw["unstable_branch"] = bool(unstable_branch)
    try:
        with speed_progress(f"bifurcation ({method})", total, start=start,
                            enabled=None if progress else False) as upd:
            # a sweep interrupted by Ctrl-C returns its finished cases (status "interrupted");
            # a Ctrl-C before anything was found ends the command with the partial result
            diag = bifurcation_diagram(model, v, method=method, disturbances=dist, duration=dur,
                                       discard=dis, on_point=on_point, done=done, progress=upd,
                                       workers=workers, **extra_kw)
    except Interrupted:
        raise KeyboardInterrupt from None
    interrupted = _interrupted(diag)
    if store is not None:
        # merge stored earlier cases into the result (the sweep skipped them)
        diag = _merge_store(diag, store.select(asked), dis)
        store.close()
    res = diag.to_json()
    res.update({"vehicle": model.vehicle.name, "track": model.track.summary(),
                "warnings": warnings + list(diag.warnings)})
    # a ramp or continuation stopped by Ctrl-C returns what it found (status "interrupted"):
    # it is written like a finished one, and the command exits with 130
    if interrupted:
        res["status"] = "interrupted"
        if store is not None:
            res["warnings"] = res["warnings"] + [f"interrupted: the finished cases are kept in "
                                                 f"{resume}; rerun with --resume {resume} to "
                                                 "continue"]
    if out:
        ds = diag.to_dataset()
        try:
            import h5py  # noqa: F401

            engine = "h5netcdf"
        except ImportError:  # pragma: no cover - depends on the installation
            engine = "scipy"
        ds.to_netcdf(out, engine=engine)
        res["out"] = out
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        from ..plot.bifurcation import plot_bifurcation
        from ..plot.labels import case_text

        title = f"bifurcation diagram ({method}): {case_text(model)}"
        ax = plot_bifurcation(diag.branches, linear_critical_speed=diag.linear_critical_speed,
                              nonlinear_critical_speed=diag.nonlinear_critical_speed,
                              speed_range=(float(v[0]), float(v[-1])),
                              amplitude_label=f"amplitude of {diag.observed} [mm]",
                              title=title, bound=diag.bound)
        ax.figure.savefig(plot, dpi=120, bbox_inches="tight")
        res["plot"] = plot
        if method == "continuation":
            from pathlib import Path

            from ..plot.bifurcation import plot_floquet

            br = diag.data
            fl = str(Path(plot).with_name(Path(plot).stem + "_floquet.png"))
            axf = plot_floquet(br.parameter, [o.multipliers for o in br.orbits],
                               title=f"Floquet multipliers: {case_text(model)}")
            axf.figure.savefig(fl, dpi=120, bbox_inches="tight")
            res["plot_floquet"] = fl
    return res


def _interrupted(diag) -> bool:
    """Whether the diagram's analysis was stopped by Ctrl-C (sweep: its Dataset's ``status``
    attribute; ramp and continuation: their result's ``status``)."""
    data = diag.data
    if diag.status == "interrupted":
        return True
    if hasattr(data, "attrs") and hasattr(data, "data_vars"):
        return data.attrs.get("status") == "interrupted"
    return getattr(data, "status", None) == "interrupted"


def _merge_store(diag, recs, discard):
    """The sweep diagram rebuilt from the requested cases of the store (earlier runs included)."""
    from ..stability.bifurcation import sweep_diagram
    from ..stability.sweep import SweepPoint, sweep_dataset

    ds = sweep_dataset(sorted({r["speed_m_s"] for r in recs}), sorted({r["disturbance_m"] for r in recs}),
                       [SweepPoint.from_record(r) for r in recs], discard)
    return sweep_diagram(ds, diag.linear_critical_speed, diag.observed)


def register(app: typer.Typer) -> None:
    """Add the ``bifurcation`` command."""

    @app.command("bifurcation")
    @track_options
    def bifurcation(
        vehicle: str = typer.Argument(..., help="Preset name or vehicle .toml file."),
        speeds: str = typer.Option(..., "--speeds", help="LO:HI:STEP, e.g. 40m/s:62m/s:2m/s."),
        method: str = typer.Option("sweep", "--method", help="sweep | ramp | continuation | "
                                   "bisection (the unstable cycle between the equilibrium and "
                                   "the stable cycle, by bisection of the start offset) | follow "
                                   "(the stable cycle one disturbance reaches, followed down and "
                                   "up in speed by runs: where it is lost)."),
        disturbances: str = typer.Option("auto", "--disturbances",
                                         help="Sweep disturbances, comma-separated: initial "
                                         "lateral offsets of the leading wheelset (8mm), "
                                         "auto (2mm,8mm,12mm, each kept off the flange of a "
                                         "wheelset with a vertical coordinate), "
                                         "irregularities (half-sine:6mm:20m@50m), transition "
                                         "(run in through the route's transition), "
                                         "toward-cycle:S (start the fraction S of the way from "
                                         "the equilibrium to the stable cycle: finds cycles "
                                         "between the two)."),
        duration: str = typer.Option(None, "--duration", help="Run length per speed (sweep, "
                                     "follow: 15s) or per bisection run (bisection: 30s)."),
        discard: str = typer.Option("10s", "--discard", help="Transient discarded (sweep)."),
        out: str = typer.Option(None, "--out", help="Write the branches (netCDF)."),
        plot: str = typer.Option(None, "--plot", help="Write the diagram (PNG)."),
        resume: str = typer.Option(None, "--resume", help="Case store (a railhunt case log, JSON "
                                   "lines; created when missing): keep finished "
                                   "cases, continue an interrupted sweep."),
        workers: int = typer.Option(0, "--workers", help="Local processes for the sweep, or "
                                    "for the adaptive Floquet multipliers of continuation "
                                    "(0: every core, 1: this process only)."),
        scheduler: str = typer.Option(None, "--scheduler", help="Run the sweep's cases on a "
                                      "Dask cluster, tcp://HOST:PORT (pip install "
                                      "'railhunt[dask]')."),
        floquet: str = typer.Option("shooting", "--floquet", help="Floquet multipliers of "
                                    "continued orbits: shooting (free) | adaptive (tight adaptive "
                                    "flows, reliable on rough contact tables, 2n flows per orbit) "
                                    "| auto (adaptive where the shooting monodromy error > 1e-2)."),
        unstable_branch: bool = typer.Option(False, "--unstable-branch", help="Sweep: also the "
                                             "unstable cycle below V_c by bisection (dashed)."),
        toward: str = typer.Option("offset", "--toward", help="Bisection's start family: "
                                   "offset (the leading wheelset's start offset) | cycle (the "
                                   "segment from the equilibrium to the stable cycle, carried "
                                   "down in speed from the highest: near the fold, where the "
                                   "offset misses the basin boundary)."),
        follow_from: str = typer.Option(None, "--follow-from", help="Follow: the speed where "
                                        "the cycle starts (default: the highest of --speeds)."),
        json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
        wheelset: str = typer.Option(None, "--wheelset", help=WHEELSET_HELP),
        track_opts: TrackOptions = None,
    ):
        """Bifurcation diagram: hunting amplitude vs speed (stable solid, unstable dashed)."""
        if workers < 0:
            raise InputError("--workers", workers, "0 (every core) or a number of processes >= 1")
        vehicle = vehicle_with_wheelsets(vehicle, wheelset)
        res = run_bifurcation(vehicle, speeds, method, disturbances, duration, discard, out, plot,
                              resume, track_opts, progress=not json_out, workers=workers,
                              floquet=floquet, scheduler=scheduler,
                              unstable_branch=unstable_branch, toward=toward,
                              follow_from=follow_from)
        if json_out:
            for k in ("out", "plot", "plot_floquet"):
                if k in res:
                    wrote(res[k], json_out)
            emit_json(res)
            if res.get("status") == "interrupted":
                raise typer.Exit(130)
            return
        vn, vc = res["nonlinear_critical_speed_m_s"], res["linear_critical_speed_m_s"]
        fmt = (lambda x: f"{x:.2f} m/s ({x * 3.6:.1f} km/h)" if x is not None and x == x else "not found")
        bound = res.get("nonlinear_critical_speed_upper_bound_m_s")
        vn_text = (fmt(vn) if vn is not None and vn == vn else
                   f"at or below {fmt(bound)} (a bound)" if bound is not None else "not found")
        what = ("lowest speed of the followed cycle (other cycles may live lower)"
                if method == "follow" else "nonlinear critical speed")
        typer.echo(f"{res['vehicle']} ({method}): {what} {vn_text}, "
                   f"linear critical speed {fmt(vc)}")
        for b in res["branches"]:
            if not b["speed_m_s"]:
                typer.echo(f"  {b['label']}: no points")
                continue
            n_st = sum(b["stable"])
            typer.echo(f"  {b['label']}: {len(b['speed_m_s'])} points ({n_st} stable), speeds "
                       f"{min(b['speed_m_s']):.2f}-{max(b['speed_m_s']):.2f} m/s, amplitude up to "
                       f"{max(b['amplitude_m']) * 1e3:.2f} mm")
            carried = sorted({name for c in b.get("carried_by", []) for name in c})
            if carried:
                typer.echo(f"    carried by: {', '.join(carried)}")
        for w in res["warnings"]:
            typer.echo(f"  warning: {w}")
        for c in res.get("derailed_cases", []):
            d = c["disturbance"]
            d = f"{d * 1e3:g} mm" if isinstance(d, float) else d
            typer.echo(f"  {c['status']}: {c['speed_m_s']:g} m/s, disturbance {d}: "
                       f"{c['message'] or c['status']}")
        for k in ("out", "plot", "plot_floquet"):
            if k in res:
                wrote(res[k], json_out)
        if res.get("status") == "interrupted":
            raise typer.Exit(130)  # (main says "interrupted")
