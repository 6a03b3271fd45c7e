"""hybrid.campaign: the campaign file, the runs' streams, the rows, the executors, the statistics."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from automata.errors import SpecError
from hybrid.campaign import clopper_pearson, load_campaign, run_plan, run_stream, summarize
from hybrid.campaign.executors import chunked, execute
from hybrid.campaign.runner import make_job, run_chunk, run_one
from hybrid.campaign.summary import percentiles
from hybrid.campaign.targets import apply, validate
from hybrid.errors import CampaignError
from hybrid.plan.format import load_trajectory
from hybrid.settings import settings_of
from hybridctl.resources import default_spec_path, embedded_trajectories

ROOT = Path(__file__).resolve().parent.parent
SMALL = """\
hybridctl_campaign: 1
name: small
spec: default
trajectories: [straight]
duration: 4.0
runs: 2
seed: 11
perturbations:
  realism.mass_mismatch: {grid: [0.0, 0.3]}
  realism.slip: {uniform: [0.0, 0.05]}
  realism.sensor_noise.position: {normal: {mean: 0.002, std: 0.002, clip: [0.0, 0.01]}}
corners:
  - {limits.steering_rate: 1.5, initial.y: 0.1}
"""


def _load(tmp_path, text=SMALL):
    path = tmp_path / "campaign.yaml"
    path.write_text(text, encoding="utf-8")
    return load_campaign(path, default_spec=default_spec_path(), embedded=embedded_trajectories())


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    campaign = _load(tmp_path_factory.mktemp("small"))
    spec = load_spec(default_spec_path())
    return campaign, make_job(campaign, spec, level=5e-4)


def _rows(rows):
    """Rows without their wall time, in run order: what must be identical across executors."""
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in sorted(rows, key=lambda r: r["run"])]


# -- the file ----------------------------------------------------------------------------------
def test_levels_runs_and_parameters(tmp_path):
    campaign = _load(tmp_path)
    assert campaign.levels == ({"realism.mass_mismatch": 0.0}, {"realism.mass_mismatch": 0.3},
                               {"limits.steering_rate": 1.5, "initial.y": 0.1})
    assert campaign.total == 1 * 3 * 2
    assert campaign.parameters == ("realism.mass_mismatch", "realism.slip", "realism.sensor_noise.position",
                                   "limits.steering_rate", "initial.y")
    product = _load(tmp_path, SMALL.replace("corners:\n  - {limits.steering_rate: 1.5, initial.y: 0.1}\n", "")
                    + "  limits.steering_rate: {grid: [3.0, 1.0]}\n")
    assert len(product.levels) == 4
    separate = _load(tmp_path, product.text + "sweep: separate\n")
    assert separate.levels == ({"realism.mass_mismatch": 0.0}, {"realism.mass_mismatch": 0.3},
                               {"limits.steering_rate": 3.0}, {"limits.steering_rate": 1.0})


BAD = [
    ("name: small\n", "name: [1]\n", ":2: name: expected a non-empty string"),
    ("runs: 2\n", "runs: 0\n", ":6: runs: expected an integer of at least 1, found 0"),
    ("seed: 11\n", "seed: -1\n", ":7: seed: expected an integer of at least 0"),
    ("seed: 11\n", "seed: 11\nsweeps: product\n", ":8: sweeps: unknown key 'sweeps' (did you mean 'sweep'?)"),
    ("[straight]", "[nowhere]", ":4: trajectories[0]: no such trajectory file, and no embedded trajectory"),
    ("spec: default", "spec: missing.yaml", ":3: spec: no such spec file"),
    ("realism.slip: {uniform", "realism.slipp: {uniform", "realism.slipp: unknown option 'realism.slipp' "
                                                         "(did you mean 'realism.slip'?)"),
    ("[0.0, 0.05]", "[0.05, 0.0]", ":10: perturbations.realism.slip.uniform: expected low <= high"),
    ("[0.0, 0.05]", "[-0.1, 0.05]", "perturbations.realism.slip.uniform[0]: found -0.1; expected a value of "
                                    "realism.slip in [0, inf)"),
    ("grid: [0.0, 0.3]", "grid: [0.0, -1.0]", "mass_mismatch.grid[1]: found -1.0; expected a value of "
                                              "realism.mass_mismatch in (-1, inf)"),
    ("grid: [0.0, 0.3]", "grid: [0.0, 0.0]", "found a grid value listed twice; expected each once"),
    ("grid: [0.0, 0.3]", "grid: 0.3", "expected a non-empty list of values"),
    (", clip: [0.0, 0.01]", "", ":11: perturbations.realism.sensor_noise.position.normal: a normal distribution "
                                "of realism.sensor_noise.position: found no clip"),
    ("{grid: [0.0, 0.3]}", "{grid: [0.0], uniform: [0, 1]}", "expected one of {grid: [...]}"),
    ("initial.y: 0.1}", "realism.slip: 0.1}", ":13: corners[0].realism.slip: found realism.slip fixed in a corner, "
                                              "but it is sampled"),
    ("initial.y: 0.1}", "modes.q9.min_dwell: 0.1}", "corners[0].modes.q9.min_dwell: unknown option"),
    ("hybridctl_campaign: 1", "hybridctl_campaign: 2", ":1: hybridctl_campaign: expected format version 1"),
    ("duration: 4.0\n", "duration: 4.0\nplant: quantum\n",
     ":6: plant: unknown plant 'quantum'"),
    ("duration: 4.0\n", "duration: 4.0\nplant: {a: 1}\n",       # unhashable: no TypeError (a fuzz find)
     ":6: plant: unknown plant {'a': 1}"),
    ("duration: 4.0", "duration: 0", ":5: duration: duration out of range: found 0 s, expected a value in "
                                     "[0.001, 86400] s"),
    ("duration: 4.0", "duration: 1e9", ":5: duration: duration out of range: found 1e+09 s"),
    ("limits.steering_rate: 1.5", "modes.q1.settings.pair: 7", ":13: corners[0]: modes.q1.settings.pair = 7.0, "
                                                              "initial.y = 0.1 is refused"),
    ("limits.steering_rate: 1.5", "modes.q4.settings.align_sped: 0.1",
     ": modes.q4.settings.align_sped: unknown setting 'align_sped' of controller 'stop' (did you mean "
     "'align_speed'?)"),
    ("limits.steering_rate: 1.5", "modes.q4.settings.align_time: 1e6",
     "modes.q4.settings.align_time: align_time: found 1000000.0, expected a positive number of at most 86400 s"),
    ("seed: 11\n", "", "missing key 'seed'"),
]


@pytest.mark.parametrize(("old", "new", "fragment"), BAD, ids=[b[2][:40] for b in BAD])
def test_bad_campaigns_are_located(tmp_path, old, new, fragment):
    assert old in SMALL
    path = tmp_path / "campaign.yaml"
    with pytest.raises(CampaignError) as info:
        campaign = _load(tmp_path, SMALL.replace(old, new, 1))
        validate(campaign, load_spec(campaign.spec), [load_trajectory(p) for p in campaign.trajectories])
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert fragment in message, message


def test_apply_writes_every_kind_of_option_and_leaves_the_inputs():
    spec = load_spec(default_spec_path())
    plan = load_trajectory(embedded_trajectories()["straight"])
    values = {"realism.slip": 0.02, "realism.sensor_noise.heading": 0.01, "limits.steering_rate": 1.0,
              "control_rate": 25.0, "modes.q1.min_dwell": 0.5, "modes.q0.settings.eta_ref_factor": 3.0,
              "initial.x": 0.5, "initial.heading": 0.1}
    new_spec, new_plan = apply(spec, plan, values)
    new = settings_of(new_spec)
    assert new.simulation.realism.slip == 0.02 and new.simulation.realism.heading_noise == 0.01
    assert new.robot.limits.steering_rate == 1.0 and new.simulation.control_rate == 25.0
    assert new.simulation.control_period == 1.0 / 25.0
    assert new_spec.automaton.modes["q1"].min_dwell == 0.5
    assert new.modes["q0"].eta_ref_factor == 3.0 and settings_of(spec).modes["q0"].eta_ref_factor == 2.0
    assert new_plan.start_pose == pytest.approx((plan.start_pose[0] + 0.5, plan.start_pose[1],
                                                 plan.start_pose[2] + 0.1))
    assert settings_of(spec).simulation.realism.slip == 0.0 and settings_of(spec).robot.limits.steering_rate == 3.0
    assert spec.automaton.modes["q1"].min_dwell == 0.2
    assert apply(spec, plan, {}) == (spec, plan)


def test_applied_settings_equal_the_settings_of_the_edited_spec_text():
    """The typed overrides are what the front door parses from a spec file with the values written in."""
    text = default_spec_path().read_text(encoding="utf-8")
    plan = load_trajectory(embedded_trajectories()["straight"])
    values = {"realism.slip": 0.02, "realism.sensor_noise.heading": 0.01, "realism.mass_mismatch": -0.5,
              "limits.steering_rate": 1.0, "limits.drive_torque": 7, "control_rate": 25}
    edits = {"    slip: 0.0 ": "    slip: 0.02 ", "heading: 0.0}": "heading: 0.01}",
             "mass_mismatch: 0.0": "mass_mismatch: -0.5",
             "steering_rate: 3.0 ": "steering_rate: 1.0 ", "drive_torque: 60.0 ": "drive_torque: 7 ",
             "control_rate: 50.0": "control_rate: 25"}
    for old, new in edits.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    edited = settings_of(load_spec(text))
    applied = settings_of(apply(load_spec(default_spec_path()), plan, values)[0])
    assert applied == edited and applied.robot.limits.drive_torque == 7.0


@pytest.mark.parametrize("name, value, path, message", [
    ("limits.steering_rate", 1e5, "robot.limits.steering_rate", "out of range: found 100000 rad/s"),
    ("realism.slip", 20.0, "simulation.realism.slip", "slip out of range: found 20"),
    ("realism.sensor_noise.heading", 4.0, "simulation.realism.sensor_noise.heading", "heading_noise out of range"),
    ("realism.mass_mismatch", -1.0, "simulation.realism.mass_mismatch", "expected a number greater than -1"),
    ("control_rate", 0.0, "simulation.control_rate", "control_rate: found 0.0, expected a positive number"),
])
def test_an_applied_value_is_checked_as_the_spec_section_checks_it(name, value, path, message):
    spec = load_spec(default_spec_path())
    with pytest.raises(SpecError) as info:
        apply(spec, load_trajectory(embedded_trajectories()["straight"]), {name: value})
    assert message in info.value.message and info.value.where.endswith(f": {path}")


# -- streams and rows --------------------------------------------------------------------------
def test_a_run_stream_is_the_spawned_child():
    children = np.random.SeedSequence(2026).spawn(7)
    for k in (0, 3, 6):
        assert np.array_equal(run_stream(2026, k).generate_state(4), children[k].generate_state(4))


def test_run_plans_are_independent_of_the_order(small):
    campaign, _ = small
    forward = [run_plan(campaign, k) for k in range(campaign.total)]
    backward = [run_plan(campaign, k) for k in reversed(range(campaign.total))][::-1]
    assert forward == backward
    assert len({p.seed for p in forward}) == campaign.total
    assert [p.level for p in forward] == [0, 0, 1, 1, 2, 2]
    for p in forward:
        assert 0.0 <= p.values["realism.slip"] <= 0.05
        assert 0.0 <= p.values["realism.sensor_noise.position"] <= 0.01
    with pytest.raises(IndexError):
        run_plan(campaign, campaign.total)


def test_rows_replay_alone_and_match_every_executor(small):
    campaign, job = small
    chunks = chunked(list(range(campaign.total)), 2)
    serial = [row for _, rows in execute(run_chunk, job, chunks, executor="serial") for row in rows]
    local = [row for _, rows in execute(run_chunk, job, chunks, executor="local", workers=2) for row in rows]
    assert _rows(serial) == _rows(local)
    alone = run_one(job, 3)
    assert _rows([alone]) == [_rows(serial)[3]]
    row = _rows(serial)[4]
    assert row["p.limits.steering_rate"] == 1.5 and row["p.initial.y"] == 0.1
    assert row["p.realism.mass_mismatch"] is None
    assert isinstance(row["completed"], bool)
    assert row["max_v_over_l"] is None  # within 4 s the only reference change is the start at t = 0
    assert row["error"] is None and row["duration_s"] == pytest.approx(4.0)


def test_dask_local_cluster_gives_the_same_rows(small):
    pytest.importorskip("distributed")
    campaign, job = small
    chunks = chunked(list(range(campaign.total)), 2)
    serial = [row for _, rows in execute(run_chunk, job, chunks, executor="serial") for row in rows]
    dask = [row for _, rows in execute(run_chunk, job, chunks, executor="dask", workers=2) for row in rows]
    assert _rows(dask) == _rows(serial)


def test_unknown_executor_and_workers():
    with pytest.raises(CampaignError, match="--executor: unknown executor 'ray'"):
        execute(run_chunk, None, [], executor="ray")
    with pytest.raises(CampaignError, match="--workers: expected a positive number of workers"):
        execute(run_chunk, None, [], workers=0)


# -- statistics --------------------------------------------------------------------------------
def _bisect(f, lo=0.0, hi=1.0):
    """The root of a monotone ``f`` on [lo, hi] by bisection (an independent method)."""
    flo = f(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0) == (flo > 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize(("k", "n"), [(0, 10), (10, 10), (7, 20), (1, 3), (95, 100)])
def test_clopper_pearson_against_the_binomial_tails(k, n):
    lo, hi = clopper_pearson(k, n, 0.95)

    def tail_above(p):  # P(X >= k) - 0.025, increasing in p
        return sum(math.comb(n, j) * p ** j * (1 - p) ** (n - j) for j in range(k, n + 1)) - 0.025

    def tail_below(p):  # P(X <= k) - 0.025, decreasing in p
        return sum(math.comb(n, j) * p ** j * (1 - p) ** (n - j) for j in range(0, k + 1)) - 0.025

    assert lo == (0.0 if k == 0 else pytest.approx(_bisect(tail_above), abs=1e-9))
    assert hi == (1.0 if k == n else pytest.approx(_bisect(tail_below), abs=1e-9))
    if k == 0:
        assert hi == pytest.approx(1 - 0.025 ** (1 / n))  # the closed form of the empty case
    assert clopper_pearson(0, 0) == (0.0, 1.0)


def test_percentiles_are_linear_interpolation():
    values = [5.0, 1.0, None, 3.0, 2.0, 4.0]
    data = sorted(v for v in values if v is not None)

    def linear(q):
        pos = q / 100 * (len(data) - 1)
        i = int(math.floor(pos))
        return data[i] + (pos - i) * (data[min(i + 1, len(data) - 1)] - data[i])

    assert percentiles(values) == pytest.approx({"p50": linear(50), "p95": linear(95), "p99": linear(99)})
    assert percentiles([None]) == {"p50": None, "p95": None, "p99": None}


def test_summary_margins_worst_and_rates(tmp_path):
    campaign = _load(tmp_path, SMALL.replace("runs: 2", "runs: 4").replace("grid: [0.0, 0.3]",
                                                                           "grid: [0.0, 0.3, 0.6]"))
    rows = []
    for k in range(campaign.total):
        p = run_plan(campaign, k)
        mm = p.values.get("realism.mass_mismatch")
        ok = mm is None or mm < 0.5
        rows.append({"run": k, "trajectory": "straight", "level": p.level, "completed": ok,
                     "branicky_ok": not (mm is not None and mm > 0.2), "final_position_error_m": 0.01 * k,
                     "max_tracking_error_m": 0.1, "max_v_over_l": None, "wall_s": 1.0,
                     **{f"p.{n}": p.values.get(n) for n in campaign.parameters}})
    s = summarize(campaign, rows, replay=lambda k: f"replay {k}")
    assert (s["runs"], s["completed"]) == (16, 12)
    assert s["interval"] == list(clopper_pearson(12, 16, 0.95))
    margin = s["margins"]["realism.mass_mismatch"]["all"]
    assert margin == {"goal_up_to": 0.3, "first_failure": 0.6, "branicky_breaks_at": 0.3}
    assert [w["run"] for w in s["worst"]] == [11, 10, 9, 8, 15]
    assert s["worst"][0]["replay"] == "replay 11"
    assert [g["runs"] for g in s["sweeps"]["realism.mass_mismatch"]] == [4, 4, 4]
    assert sum(g["runs"] for g in s["sweeps"]["realism.slip"]) == 16
    assert s["levels"][2]["metrics"]["final_position_error_m"]["p50"] == pytest.approx(0.095)


def test_the_campaign_package_imports_neither_verify_nor_the_command_line():
    for path in (ROOT / "hybrid" / "campaign").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.split(".")[0] in ("verify", "hybridctl") for n in names), (path.name, names)
        assert len(path.read_text(encoding="utf-8").splitlines()) <= 400, path.name
