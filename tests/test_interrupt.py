"""Ctrl-C during long runs keeps what was computed (issue 6, user experience).

A ``KeyboardInterrupt`` is raised from the progress callback at a chosen point (as the signal
handler would between two integrator calls); the analyses must return their results so far
with status ``"interrupted"``, and the commands must print them and exit with 130.
"""

import contextlib
import json

import numpy as np
import pytest

from railhunt.cli import main
from railhunt.model import assemble
from railhunt.stability.nonlinear import continuation_critical_speed, ramp_critical_speed


@pytest.fixture(scope="module")
def cooperrider():
    return assemble("cooperrider")


def test_ramp_interrupted_during_the_speed_reduction(cooperrider):
    def progress(v):
        if v < 56.0:
            raise KeyboardInterrupt

    r = ramp_critical_speed(cooperrider, 62.0, 30.0, progress=progress)
    assert r.status == "interrupted" and np.isnan(r.nonlinear_critical_speed)
    # the ramp history down to the interruption is kept
    assert r.speed.size > 0 and 55.5 < r.speed.min() < 56.0
    assert r.lateral.size == r.speed.size


def test_ramp_interrupted_during_the_refinement_keeps_its_bracket(cooperrider):
    seen = []

    def progress(v):
        # the ramp reports falling speeds; the first bisection midpoint lies above the collapse
        if seen and v > seen[-1] + 1e-9:
            raise KeyboardInterrupt
        seen.append(v)

    r = ramp_critical_speed(cooperrider, 62.0, 30.0, progress=progress)
    assert r.status == "interrupted"
    # the middle of the bracket so far: between the raw collapse and the start (the finished
    # analysis gives 52.59 m/s)
    assert r.ramp_collapse_speed <= r.nonlinear_critical_speed <= 62.0
    assert r.refinements and r.refined_state is not None


def test_continuation_interrupted_keeps_the_orbits_found(cooperrider):
    found = []

    def progress(orbit):
        found.append(orbit.parameter)
        if len(found) == 3:
            raise KeyboardInterrupt

    vn, br = continuation_critical_speed(cooperrider, 60.0, progress=progress)
    assert br.status == "interrupted"
    assert len(br.orbits) == 1 + 3 and np.isnan(vn)     # the start orbit and three steps
    assert br.parameter[-1] == pytest.approx(found[-1])


def _interrupting_progress(after):
    @contextlib.contextmanager
    def fake(description, total=None, *, start=None, enabled=None):
        calls = [0]

        def update(speed):
            calls[0] += 1
            if calls[0] > after:
                raise KeyboardInterrupt

        yield update
    return fake


def test_cli_critical_speed_prints_what_it_has_and_exits_130(monkeypatch, capsys):
    import railhunt.cli.progress as prog

    monkeypatch.setattr(prog, "speed_progress", _interrupting_progress(after=40))
    assert main(["critical-speed", "cooperrider", "--method", "ramp", "--json"]) == 130
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "interrupted"
    # the linear part finished before the interruption: the library's own value
    from railhunt.stability import linear_critical_speed
    assert out["linear_critical_speed_m_s"] == pytest.approx(
        linear_critical_speed(assemble("cooperrider")).speed, rel=1e-9)
    assert out["nonlinear"]["ramp"]["status"] == "interrupted"


def test_cli_continuation_diagram_interrupted_is_written(monkeypatch, capsys, tmp_path):
    import railhunt.cli.bifurcation as bif

    monkeypatch.setattr(bif, "speed_progress", _interrupting_progress(after=4))
    rc = main(["bifurcation", "cooperrider", "--speeds", "50m/s:60m/s:1m/s", "--method",
               "continuation", "--out", str(tmp_path / "c.nc"), "--json"])
    assert rc == 130
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "interrupted"
    assert len(out["branches"][0]["speed_m_s"]) == 1 + 5   # start orbit + 5 steps (the 5th reported)
    assert (tmp_path / "c.nc").stat().st_size > 0


def test_cli_follow_interrupted_keeps_the_speeds_followed(monkeypatch, capsys):
    import railhunt.cli.bifurcation as bif

    # the cycle from 8 mm at 54.4 m/s followed down; Ctrl-C after the third speed's run
    monkeypatch.setattr(bif, "speed_progress", _interrupting_progress(after=2))
    rc = main(["bifurcation", "cooperrider", "--speeds", "52.4m/s:54.4m/s:0.4m/s", "--method",
               "follow", "--duration", "20s", "--json"])
    assert rc == 130
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "interrupted"
    # the third run finished before its progress call raised: all three are kept
    assert out["branches"][0]["speed_m_s"] == pytest.approx([53.6, 54.0, 54.4])
    assert out["followed"]["up"] is None


# --- a Ctrl-C that Python reports as another error ------------------------------------------
# CI (Python 3.11) once saw `railhunt map --resume` exit 1 with a traceback: the SIGINT came
# while MapStore imported zarr lazily, inside a dataclass field's __set_name__, and Python 3.11
# re-raises that as RuntimeError("Error calling __set_name__ ...") from the KeyboardInterrupt.


class _InterruptOnSetName:
    def __set_name__(self, owner, name):
        raise KeyboardInterrupt


def _class_created_during_ctrl_c():
    """Create a class while a Ctrl-C arrives, as a lazy import of a dataclass-heavy module
    would: raises what this Python raises (RuntimeError from KeyboardInterrupt on 3.11, the
    bare KeyboardInterrupt from 3.12)."""
    type("Codec", (), {"field": _InterruptOnSetName()})


def test_a_ctrl_c_during_class_creation_is_an_interrupt():
    from railhunt.errors import is_interrupt

    with pytest.raises(BaseException) as info:
        _class_created_during_ctrl_c()
    assert is_interrupt(info.value)
    assert is_interrupt(KeyboardInterrupt())
    assert not is_interrupt(RuntimeError("a real failure"))
    try:  # an error raised from another error raised from the interrupt
        try:
            _class_created_during_ctrl_c()
        except BaseException as inner:
            raise ValueError("outer") from inner
    except ValueError as outer:
        assert is_interrupt(outer)


def test_ramp_interrupted_during_a_lazy_import(cooperrider):
    def progress(v):
        if v < 56.0:
            _class_created_during_ctrl_c()

    r = ramp_critical_speed(cooperrider, 62.0, 30.0, progress=progress)
    assert r.status == "interrupted" and 55.5 < r.speed.min() < 56.0


def test_a_real_runtime_error_is_not_taken_for_an_interrupt(cooperrider):
    def progress(v):
        if v < 56.0:
            raise RuntimeError("a real failure")

    with pytest.raises(RuntimeError, match="a real failure"):
        ramp_critical_speed(cooperrider, 62.0, 30.0, progress=progress)


def _map_spec():
    from railhunt.study import map_spec

    return map_spec("cooperrider", speeds="46m/s:58m/s:4m/s", radii="inf", resolution="0m/s",
                    disturbances="8mm", duration="8s", discard="4s")


def test_map_interrupted_while_its_store_is_created(monkeypatch, tmp_path):
    """The CI case: the interrupt arrives while the store imports zarr (before any case)."""
    from railhunt.study import mapstore
    from railhunt.study.map import stability_map

    monkeypatch.setattr(mapstore.MapStore, "_write_grid",
                        lambda self, records, critical: _class_created_during_ctrl_c())
    res = stability_map(_map_spec(), out=tmp_path / "m.zarr", workers=1)
    assert res.status == "interrupted" and res.records == []


def test_map_interrupted_after_some_cases_keeps_them(tmp_path):
    from railhunt.study.map import stability_map

    def stop_after(done, total):
        if done >= 2:
            _class_created_during_ctrl_c()

    part = stability_map(_map_spec(), out=tmp_path / "m.zarr", workers=1, progress=stop_after)
    assert part.status == "interrupted" and len(part.records) == 2
    full = stability_map(_map_spec(), out=tmp_path / "m.zarr", resume=True, workers=1)
    assert full.status == "ok" and full.n_computed == 2 and len(full.records) == 4


def test_cli_map_interrupted_during_a_lazy_import_exits_130(monkeypatch, capsys, tmp_path):
    from railhunt.study import mapstore

    monkeypatch.setattr(mapstore.MapStore, "_write_grid",
                        lambda self, records, critical: _class_created_during_ctrl_c())
    rc = main(["map", "cooperrider", "--radii", "inf", "--speeds", "46m/s:58m/s:4m/s",
               "--disturbances", "8mm", "--duration", "8s", "--discard", "4s",
               "--resolution", "0m/s", "--workers", "1", "--out", str(tmp_path / "m.zarr"),
               "--json"])
    assert rc == 130
    captured = capsys.readouterr()
    assert json.loads(captured.out)["status"] == "interrupted"
    assert "Traceback" not in captured.err


def test_cli_reports_an_interrupt_wrapped_outside_any_analysis(monkeypatch, capsys):
    """Anywhere else in a command (here the vehicle's loading), main still exits 130."""
    import sys

    import railhunt.model.assemble  # noqa: F401  (the module, which the package's name shadows)

    def load(*args, **kwargs):
        _class_created_during_ctrl_c()

    monkeypatch.setattr(sys.modules["railhunt.model.assemble"], "assemble", load)
    rc = main(["simulate", "cooperrider", "--speed", "50m/s", "--duration", "1s", "--json"])
    assert rc == 130
    assert json.loads(capsys.readouterr().out)["status"] == "interrupted"
