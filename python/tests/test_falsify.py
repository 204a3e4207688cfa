"""falsify(): the search of `beliefbench falsify`, its options and its counterexample's replay."""

import csv
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import beliefbench as bb

SCENARIO = "constant-velocity"
TOL = 1e-9  # the containment tolerance (kContainmentTol)


def executable():
    path = os.environ.get("BB_EXECUTABLE")
    if not path:
        pytest.skip("BB_EXECUTABLE (the beliefbench executable) is not set")
    return path


def cli_error(*args):
    """The one error line of `beliefbench falsify ARGS`, without the program's prefix and the
    options' dashes: what the Python call says for the same mistake."""
    run = subprocess.run([executable(), "falsify", *args], capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    line = run.stderr.strip()
    assert "\n" not in line
    return line.removeprefix("beliefbench: error: ").replace("--", "")


def replayed_value(result, estimator, **params):
    """The objective recomputed from estimate() over the returned trajectory: the largest
    distance, a NaN distance counting as +inf and a step the containment check admits as at most
    1 + tol. Returns (value, first step with it)."""
    model = bb.Model.from_scenario(SCENARIO)
    out = bb.estimate(model, result["trajectory"], estimator, **params)
    d = np.where(np.isnan(out["distance"]), np.inf, out["distance"])
    d = np.where(out["contained"], np.minimum(d, 1 + TOL), d)
    return d.max(), int(np.argmax(d))


def test_a_guaranteed_estimator_has_no_counterexample():
    r = bb.falsify(SCENARIO, "sm-ellipsoid", horizon=10, budget=400)
    assert r["guarantee"] == "guaranteed" and r["level"] == 1.0
    assert r["guarantee_broken"] is False
    assert 0 < r["value"] <= 1 + TOL
    assert r["evaluations"] == 400 and r["nan_evaluations"] == 0
    assert r["starts"] == 40  # a tenth of the budget by default
    model = bb.Model.from_scenario(SCENARIO)
    n, p = model.state_dim, model.obs_dim
    # x_0, the process noise of the first T - 1 steps and the observation noise of all T
    # (docs/falsification.md: 4 + 9 * 4 + 10 * 2).
    assert r["dim"] == n + 9 * n + 10 * p == 60 and r["point"].shape == (60,)
    assert np.all(np.abs(r["point"]) <= 1)
    trajectory = r["trajectory"]
    assert trajectory["x"].shape == (10, n) and trajectory["y"].shape == (10, p)
    assert np.array_equal(trajectory["t"], np.arange(10.0))
    assert r["generator_value"] <= r["value"]
    assert r["seconds"] >= 0


def test_a_confidence_set_is_reported_as_such_and_its_trajectory_replays():
    r = bb.falsify(SCENARIO, "kf", horizon=10, budget=400, seed=3, confidence=0.9)
    assert r["guarantee"] == "confidence" and r["level"] == 0.9
    assert r["guarantee_broken"] is False
    # The worst-case noise of a bounded-noise search puts the truth outside a 90 % set.
    assert r["value"] > 1 + TOL
    value, step = replayed_value(r, "kf", confidence=0.9)
    assert value == r["value"] and step == r["step"]  # bit for bit


def test_the_search_is_deterministic_and_seeded():
    a = bb.falsify(SCENARIO, "kf", horizon=6, budget=150, seed=1)
    b = bb.falsify(SCENARIO, "kf", horizon=6, budget=150, seed=1)
    c = bb.falsify(SCENARIO, "kf", horizon=6, budget=150, seed=2, starts=0)
    assert a["value"] == b["value"] and np.array_equal(a["point"], b["point"])
    assert c["starts"] == 0 and c["generator_value"] == -np.inf
    assert not np.array_equal(a["point"], c["point"])


def test_the_command_line_finds_the_same_counterexample(tmp_path):
    r = bb.falsify(SCENARIO, "kf", horizon=8, budget=200, seed=5, scenario_params={"dt": 0.2})
    out = tmp_path / "worst.csv"
    run = subprocess.run(
        [executable(), "falsify", "--scenario", SCENARIO, "--scenario-param", "dt=0.2",
         "--estimator", "kf", "--horizon", "8", "--budget", "200", "--seed", "5", "--quiet",
         "--out", str(out)],
        capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    # The data file holds the numbers exactly (shortest round-trip form): the same trajectory.
    cells = np.genfromtxt(out, delimiter=",", names=True)
    p = r["trajectory"]["y"].shape[1]
    n = r["trajectory"]["x"].shape[1]
    assert np.array_equal(cells["t"], r["trajectory"]["t"])
    for i in range(p):
        assert np.array_equal(cells[f"y{i}"], r["trajectory"]["y"][:, i])
    for i in range(n):
        assert np.array_equal(cells[f"x{i}"], r["trajectory"]["x"][:, i])
    # And `beliefbench estimate --scenario` replays it to the same largest distance.
    replay = tmp_path / "replay.csv"
    run = subprocess.run(
        [executable(), "estimate", "--scenario", SCENARIO, "--scenario-param", "dt=0.2",
         "--data", str(out), "--estimator", "kf", "--out", str(replay)],
        capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    with open(replay, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8 and {row["contained"] for row in rows} <= {"true", "false"}
    distance = [min(float(row["distance"]), 1 + TOL) if row["contained"] == "true"
                else float(row["distance"]) for row in rows]
    assert max(distance) == r["value"]


@pytest.mark.parametrize(
    "python_kwargs, cli_args",
    [
        ({"horizon": 0}, ["--horizon", "0"]),
        ({"horizon": 100001}, ["--horizon", "100001"]),
        ({"horizon": 1.5}, ["--horizon", "1.5"]),
        ({"budget": 0}, ["--budget", "0"]),
        ({"budget": 10, "starts": 11}, ["--budget", "10", "--starts", "11"]),
        ({"starts": -1}, ["--starts", "-1"]),
        ({"seed": -1}, ["--seed", "-1"]),
        ({"seed": 2**53}, ["--seed", str(2**53)]),
    ],
)
def test_bad_options_get_the_command_lines_message(python_kwargs, cli_args):
    expected = cli_error("--scenario", SCENARIO, "--estimator", "kf", *cli_args)
    with pytest.raises(ValueError) as error:
        bb.falsify(SCENARIO, "kf", **python_kwargs)
    assert str(error.value) == expected


def test_bad_names_and_parameters_are_value_errors():
    with pytest.raises(ValueError, match="unknown scenario"):
        bb.falsify("no-such-scenario", "kf", budget=10)
    with pytest.raises(ValueError, match="unknown estimator"):
        bb.falsify(SCENARIO, "no-such-estimator", budget=10)
    with pytest.raises(ValueError, match="confidence"):
        bb.falsify(SCENARIO, "kf", budget=10, confidence=2)
    with pytest.raises(ValueError, match="^scenario_params: expected a dict"):
        bb.falsify(SCENARIO, "kf", budget=10, scenario_params=["dt", 0.2])
    with pytest.raises(ValueError, match="horizon: expected a whole number, got str"):
        bb.falsify(SCENARIO, "kf", horizon="20")


def test_ctrl_c_stops_the_search():
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach only the main thread")
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # Minutes of work: only the interrupt ends it this early.
            bb.falsify(SCENARIO, "sm-ellipsoid", horizon=20, budget=5_000_000)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 30
