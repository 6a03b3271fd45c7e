"""``hybridctl verify``: exit codes, reports, JSON, and located errors for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import z3
from _verify_support import SPEC, TRAJECTORIES, spec_text

from hybridctl.cli import main


def _run(capsys, *argv):
    code = main(["verify", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_safe_exits_0_with_the_report(capsys):
    code, out, _ = _run(capsys, str(TRAJECTORIES / "straight.yaml"), "--explain")
    assert code == 0 and "verdict: SAFE" in out
    assert "P eigenvalues" in out and "T_stable" in out and "timed trace" in out


def test_unsafe_exits_1_with_counterexample_and_fix(capsys):
    code, out, _ = _run(capsys, "early_stop")
    assert code == 1 and "verdict: UNSAFE" in out
    assert "counterexample: stop at t" in out and "synthesized fix: waypoints[1].speed" in out


def test_a_plan_beyond_the_limits_names_the_actuator_in_json(tmp_path, capsys):
    from _verify_support import BEYOND_LIMITS

    path = tmp_path / "fast.yaml"
    path.write_text(BEYOND_LIMITS)
    code, out, _ = _run(capsys, str(path), "--json", "--no-fix")
    data = json.loads(out)
    assert code == 1 and data["verdict"] == "UNSAFE"
    cex = data["counterexample"]
    assert cex["kind"] == "actuator" and cex["actuator"] == "wheel_speed" and cex["demanded"] > cex["allowed"]


def test_the_plant_option_verifies_on_the_torque_plant(capsys):
    code, out, _ = _run(capsys, "straight", "--plant", "dynamic", "--explain")
    assert code == 0 and "nominal dynamic plant" in out
    code, _, err = _run(capsys, "straight", "--plant", "wheels")
    assert code == 2 and "invalid choice" in err


def test_json_has_verdict_trace_invariant_timings_versions(capsys):
    code, out, _ = _run(capsys, "straight", "--json", "--symbolic")
    data = json.loads(out)
    assert code == 0 and data["verdict"] == "SAFE" and data["method"] == "symbolic"
    assert data["trace"] and data["invariant"]["safety"] is True
    assert "total" in data["timings"] and set(data["versions"]) >= {"z3-solver", "control"}


def test_unknown_exits_3(capsys, monkeypatch):
    monkeypatch.setattr(z3.Fixedpoint, "query", lambda self, *q: z3.unknown)
    code, out, _ = _run(capsys, "straight", "--symbolic")
    assert code == 3 and "verdict: UNKNOWN" in out
    assert "why: solver gave up: " in out


def test_genuine_interval_plan_without_violation_is_unknown_and_says_why(capsys):
    code, out, _ = _run(capsys, str(TRAJECTORIES / "field_survey_intervals.yaml"), "--timeout", "300")
    assert code == 3 and "verdict: UNKNOWN" in out
    assert "why: interval plan" in out and "not bounded soundly" in out


BAD_TRAJECTORIES = {
    "stop: [3, 1]": "found the interval [3, 1]; expected min <= max",
    "stop: -1": "negative rest time",
    "stop: .inf": "non-finite",
    "stop: .nan": "non-finite",
}


@pytest.mark.parametrize("text, message", BAD_TRAJECTORIES.items())
def test_bad_durations_are_located_errors(tmp_path, capsys, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(f"hybridctl_trajectory: 1\nwaypoints:\n  - {{x: 0, y: 0}}\n"
                    f"  - {{x: 3, y: 0, speed: 0.5, {text}}}\n")
    code, _, err = _run(capsys, str(path))
    assert code == 2 and f"{path}:4: waypoints[1].stop" in err and message in err


BAD_SPECS = {
    "non_hurwitz": ({"poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}\n    min_dwell: 0.2\n  q2":
                     "poles: [1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}\n    min_dwell: 0.2\n  q2"},
                    "modes.q1.design.poles", "no Lyapunov function"),
    "unknown_planner_state": ({"    startup: {description: reference leaves the waypoint; the supervisor starts}\n": "",
                               "    - {source: stop, target: startup, event: start}\n"
                               "    - {source: startup, target: constant_speed, event: cruise}\n":
                               "    - {source: stop, target: constant_speed, event: start}\n"},
                              "planner.modes", "planner state 'startup' is not a mode"),
    "event_not_in_supervisor": ({"{source: q4, target: q0, event: start,": "{source: q4, target: q0, event: begin,"},
                                "transitions", "found planner events ['start'] that are not events of the supervisor"),
    "zero_control_rate": ({"control_rate: 50.0": "control_rate: 0"},     # was a ZeroDivisionError traceback
                          "simulation.control_rate", "control_rate: found 0, expected a positive number (Hz)"),
    "negative_control_rate": ({"control_rate: 50.0": "control_rate: -5"},     # the predictor never ended
                              "simulation.control_rate", "control_rate: found -5, expected a positive number (Hz)"),
    "text_control_rate": ({"control_rate: 50.0": "control_rate: fast"},
                          "simulation.control_rate", "control_rate: found 'fast', expected a positive number (Hz)"),
}


@pytest.mark.parametrize("name", BAD_SPECS)
def test_bad_specs_are_located_errors(tmp_path, capsys, name):
    replace, where, message = BAD_SPECS[name]
    path = tmp_path / f"{name}.yaml"
    path.write_text(spec_text(replace))
    code, _, err = _run(capsys, "straight", "--spec", str(path))
    assert code == 2 and where in err and message in err and str(path) in err


def test_missing_trajectory_is_a_located_error(capsys):
    code, _, err = _run(capsys, "no_such_trajectory")
    assert code == 2 and "no embedded trajectory 'no_such_trajectory'; expected one of" in err
    assert err.startswith("hybridctl verify: error: TRAJECTORY: found no embedded trajectory")
    code, _, err = _run(capsys, "missing.yaml")
    assert code == 2 and "missing.yaml" in err


def test_composition_export(tmp_path, capsys):
    out = tmp_path / "product.json"
    code, _, _ = _run(capsys, "early_stop", "--no-fix", "--composition", str(out))
    data = json.loads(out.read_text())
    assert code == 1 and data["error_reachable"] and data["initial"] == "q4.stabilized|stop"
    dot = tmp_path / "product.dot"
    assert _run(capsys, "straight", "--composition", str(dot))[0] == 0
    assert dot.read_text().startswith("digraph")
    code, _, err = _run(capsys, "straight", "--composition", str(tmp_path / "product.png"))
    assert code == 2 and "expected a name ending in .json or .dot" in err


def test_spec_without_planner(tmp_path, capsys):
    from _verify_support import SPEC

    text = SPEC.read_text()
    start, end = text.index("# The trajectory planner"), text.index("# The robot (seed 002")
    path = tmp_path / "no_planner.yaml"
    path.write_text(text[:start] + text[end:])
    code, _, err = _run(capsys, "straight", "--spec", str(path))
    assert code == 2 and "planner: found no planner automaton in the spec" in err


def test_mode_without_design_has_no_certificate():
    from dataclasses import replace
    from types import MappingProxyType

    from _verify_support import spec

    from verify.cache import spec_certificates
    from verify.errors import VerificationError

    base = spec()
    modes = dict(base.automaton.modes)
    modes["q0"] = replace(modes["q0"], design=None)
    broken = replace(base, automaton=replace(base.automaton, modes=MappingProxyType(modes)))
    with pytest.raises(VerificationError, match="mode q0: found no linear design"):
        spec_certificates(broken)


def test_fill_cache_lets_a_cold_verify_skip_the_design(tmp_path, monkeypatch):
    from automata import load_spec
    from automata.linear import Design
    from verify.cache import fill_cache, spec_certificates

    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", str(tmp_path))
    spec = load_spec(SPEC)
    assert fill_cache(spec) == len(spec.automaton.modes)
    fresh = load_spec(SPEC)

    def designed_again(self):
        raise AssertionError("K or P computed again despite the filled cache")

    monkeypatch.setattr(Design, "gain", property(designed_again))
    monkeypatch.setattr(Design, "lyapunov", property(designed_again))
    certs = spec_certificates(fresh)
    assert set(certs) == set(fresh.automaton.modes)
    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", "off")
    assert fill_cache(fresh) == 0


def test_a_warm_cache_spares_verify_python_control(tmp_path):
    """After `hybridctl check` filled the certificate cache, a verification imports no python-control."""
    import os
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, HYBRIDCTL_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(root))
    subprocess.run([sys.executable, "-m", "hybridctl", "check"], env=env, check=True, capture_output=True)
    probe = ("import sys; from verify import check_trajectory; "
             f"r = check_trajectory({str(root / 'specs' / 'field_robot.yaml')!r}, "
             f"{str(root / 'specs' / 'trajectories' / 'default.yaml')!r}); "
             "print(r.verdict, 'control' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], env=env, check=True, capture_output=True, text=True)
    assert out.stdout.split() == ["SAFE", "False"]


@pytest.mark.parametrize("value, found", [("-1", "-1.0"), ("x", "'x'"), ("61", "61.0")])
def test_a_bad_horizon_is_a_usage_error_with_the_synthesis_rule(capsys, value, found):
    assert main(["verify", "straight", "--horizon", value]) == 2
    assert (f"argument --horizon: found {found}; expected a span from 0 to 60 s above each synthesized minimum"
            in capsys.readouterr().err)
