"""The three disturbances of seed 002's constant-speed runs on the Cooperrider bogie: an initial
offset, the 6 mm / 20 m lateral half-sine irregularity, and the transition into a curve.

Above the linear critical speed (54.05 m/s) the centred state is an equilibrium that the
integrator never leaves without a disturbance, and the bogie has one hunting cycle (the
flange-contact cycle of about 20 mm peak-to-peak). Each disturbance must therefore bring the run
onto that same cycle; without one the run must stay at rest.
"""

import numpy as np
import pytest

from railhunt.cli import main
from railhunt.track import track_from_options
from railhunt.errors import InputError
from railhunt.model import assemble
from railhunt.stability.bifurcation import bifurcation_diagram, disturbance_keys, parse_disturbance


def test_parse_disturbance_kinds():
    assert parse_disturbance(0.008) == ("offset", 0.008)
    assert parse_disturbance("8mm") == ("offset", pytest.approx(0.008))
    assert parse_disturbance("half-sine:6mm:20m@50m") == ("irregularity", "half-sine:6mm:20m@50m")
    assert parse_disturbance(" Transition ") == ("transition", None)
    # offsets alone keep a numeric coordinate [m]; any other kind makes every key a label
    assert disturbance_keys(["2mm", "8mm"]) == [pytest.approx(0.002), pytest.approx(0.008)]
    assert disturbance_keys(["8mm", "transition"]) == ["8mm", "transition"]
    with pytest.raises(InputError, match="half-sine:6mm:20m@50m"):
        parse_disturbance("wobble")
    with pytest.raises(InputError):
        parse_disturbance("half-sine:6mm")  # the irregularity parser names what is missing


def test_parse_toward_cycle_disturbance():
    assert parse_disturbance("toward-cycle") == ("toward-cycle", 0.5)
    assert parse_disturbance(" Toward-Cycle:0.25 ") == ("toward-cycle", 0.25)
    assert disturbance_keys([0.008, "toward-cycle:0.9"]) == ["8mm", "toward-cycle:0.9"]
    for bad in ("toward-cycle:0", "toward-cycle:1", "toward-cycle:1.5", "toward-cycle:x",
                "toward-cycle0.5", "toward-cycle:"):
        with pytest.raises(InputError) as exc:
            parse_disturbance(bad)
        assert exc.value.field == "disturbances" and "0 < S < 1" in exc.value.allowed


def test_half_sine_irregularity_excites_the_hunting_cycle():
    m = assemble("cooperrider")
    d = bifurcation_diagram(m, [56.0], disturbances=["0mm", "8mm", "half-sine:6mm:20m@30m"],
                            linear=False, duration=15.0, discard=10.0)
    ds = d.data
    assert list(ds["disturbance"].values) == ["0mm", "8mm", "half-sine:6mm:20m@30m"]
    reg = list(ds["regime"].values[0])
    ptp = ds["peak_to_peak_lateral"].values[0]
    assert reg[0] == "stationary" and ptp[0] < 1e-9      # no disturbance: the run stays at rest
    assert reg[1] == reg[2] == "periodic"
    # same attractor from both disturbances: equal amplitude within the sampling (200 Hz output
    # of a 3 Hz cycle: peaks are missed by at most 1 - cos(pi * 3 / 200) = 0.1 %)
    assert ptp[2] == pytest.approx(ptp[1], rel=2e-3)
    assert ptp[2] > 2 * 0.0091                           # past the flange dead band


def test_transition_runs_onto_the_curve_cycle():
    tc = track_from_options(radius="1600m", cant="110mm", transition="100m")
    m = assemble("cooperrider", tc, on_route=False)  # offset runs on the steady curve
    d = bifurcation_diagram(m, [56.0], disturbances=["transition", "8mm"], linear=False,
                            duration=20.0, discard=12.0)
    ds = d.data
    assert list(ds["regime"].values[0]) == ["periodic", "periodic"]
    ptp = ds["peak_to_peak_lateral"].values[0]
    mean = ds["mean_lateral"].values[0]
    # the run in from the tangent through the 100 m transition ends on the cycle about the
    # curving equilibrium that the offset start reaches (same amplitude and mean offset). The
    # mean over the 8 s window of a cycle of frequency f is the cycle's mean up to the part of a
    # cycle the window cuts off: at most ptp / (2 pi f T) for a sinusoid, for each run (the two
    # runs end at different phases; measured 0.085 mm apart on 20 mm peak-to-peak)
    assert ptp[0] == pytest.approx(ptp[1], rel=2e-3)
    f = float(ds["frequency"].values[0][1])
    assert mean[0] == pytest.approx(mean[1], abs=2 * ptp[1] / (2 * np.pi * f * 8.0))
    assert abs(mean[0]) > 1e-3                           # the cycle sits off centre on the curve


def test_transition_needs_a_route_with_a_transition(capsys):
    with pytest.raises(InputError, match="transition"):
        bifurcation_diagram(assemble("cooperrider"), [56.0], disturbances=["transition"], linear=False)
    # the CLI: one line, exit 2
    assert main(["bifurcation", "cooperrider", "--speeds", "50m/s:52m/s:2m/s",
                 "--disturbances", "transition", "--workers", "1"]) == 2
    assert "transition" in capsys.readouterr().err
    assert main(["bifurcation", "cooperrider", "--speeds", "50m/s:52m/s:2m/s",
                 "--disturbances", "8mm,wobble", "--workers", "1"]) == 2


def test_cli_sweep_with_an_irregularity(capsys, tmp_path):
    import json

    assert main(["bifurcation", "cooperrider", "--speeds", "50m/s:56m/s:6m/s", "--disturbances",
                 "half-sine:6mm:20m@30m", "--workers", "1", "--out", str(tmp_path / "b.nc"),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    # the half-sine at 50 m/s (below the fold, 52.6 m/s) dies out, at 56 m/s it starts hunting:
    # above the linear critical speed, so the sweep gives V_n <= V_c only (a bound, with a warning)
    assert np.isfinite(out["linear_critical_speed_m_s"])
    assert out["nonlinear_critical_speed_m_s"] is None and out["status"] == "bound"
    assert out["nonlinear_critical_speed_upper_bound_m_s"] == out["linear_critical_speed_m_s"]
    assert out["branches"][0]["speed_m_s"] == [56.0]
    assert any("above the linear critical speed" in w for w in out["warnings"])
