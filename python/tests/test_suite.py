"""run_suite: the same figures as `beliefbench run` for a file and for a dict, records as numpy
structured arrays, the suite reader's messages, and Ctrl-C."""

import json
import os
import signal
import threading
import time

import numpy as np
import pytest
import beliefbench as bb
from conftest import run_cli

SUITE = {
    "name": "py-small",
    "seed": 11,
    "trials": 12,
    "steps": 30,
    "record_steps": 2,
    "scenarios": [
        {"type": "constant-velocity", "noise": "uniform", "missing_probability": 0.1},
        {"name": "rs", "type": "random-stable", "params": {"state_dim": 3, "seed": 2},
         "noise": "boundary"},
    ],
    "estimators": [{"type": "sm-ellipsoid"}, {"name": "kf-999", "type": "kf",
                                              "params": {"confidence": 0.999}}],
}

CLOSED_LOOP = {
    "name": "py-loop",
    "seed": 3,
    "trials": 4,
    "record_steps": 1,
    "tasks": [{"name": "hike", "type": "mountain-hike", "noise": "uniform"}],
    "estimators": [{"type": "sm-ellipsoid"}, {"type": "none"}],
    "policies": [{"type": "greedy"}, {"type": "random"}],
}

TIMINGS = {"ns_median", "ns_p99", "environment_ns", "estimator_ns", "policy_ns"}


def without_timings(cells):
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in TIMINGS}
        return value

    return [strip(cell) for cell in cells]


@pytest.mark.parametrize("suite", [SUITE, CLOSED_LOOP], ids=["open-loop", "closed-loop"])
def test_figures_match_the_command_line(suite, executable, tmp_path):
    path = tmp_path / "suite.yaml"
    # JSON is YAML: the file holds exactly the dict.
    path.write_text(json.dumps(suite))
    run_cli(executable, "run", str(path), "--out", str(tmp_path / "out"), "--quiet",
            "--threads", "2")
    expected = json.loads((tmp_path / "out" / "results.json").read_text())
    key = "closed_loop_cells" if "tasks" in suite else "cells"
    for given, threads in ((suite, 1), (str(path), 2)):
        got = bb.run_suite(given, threads=threads)
        assert without_timings(got["results"][key]) == without_timings(expected[key])
        assert got["results"]["run"]["threads"] == threads


def test_records_are_structured_arrays():
    result = bb.run_suite(SUITE, threads=2)
    trials, steps = result["trials"], result["steps"]
    cells = result["results"]["cells"]
    assert len(trials) == len(cells) * SUITE["trials"]
    assert trials.dtype.names[:4] == ("cell", "scenario", "noise", "estimator")
    assert set(trials["estimator"]) == {"sm-ellipsoid", "kf-999"}
    for i, cell in enumerate(cells):
        rows = trials[trials["cell"] == i]
        assert list(rows["trial"]) == list(range(SUITE["trials"]))
        assert rows["misses"].sum() == cell["misses"]
        assert rows["max_distance"].max() == cell["max_distance"]
    # record_steps: 2 -> the steps of trials 0 and 1 of every cell.
    assert len(steps) == len(cells) * 2 * SUITE["steps"]
    assert set(steps["trial"]) == {0, 1}
    assert steps["contained"].dtype == np.int64
    sm = steps[steps["estimator"] == "sm-ellipsoid"]
    assert (sm["contained"] == 1).all()


def test_record_arrays_keep_their_fields_without_rows():
    result = bb.run_suite({**SUITE, "record_steps": False})
    steps = result["steps"]
    assert len(steps) == 0
    assert steps.dtype.names == ("cell", "scenario", "noise", "estimator", "trial", "t", "trace",
                                 "distance", "contained", "error_norm", "ns")
    assert steps["estimator"].dtype.kind == "U" and steps["trial"].dtype == np.int64


def test_closed_loop_records_carry_returns():
    result = bb.run_suite(CLOSED_LOOP)
    trials = result["trials"]
    assert trials.dtype.names[:4] == ("cell", "task", "estimator", "policy")
    for i, cell in enumerate(result["results"]["closed_loop_cells"]):
        rows = trials[trials["cell"] == i]
        assert np.isclose(rows["total_return"].mean(), cell["return_mean"], rtol=1e-12)


def test_bad_suites_raise_the_suite_readers_message(tmp_path):
    bad = {**SUITE, "scenarios": [{"type": "constant-velocity", "nosie": "uniform"}]}
    path = tmp_path / "bad.yaml"
    path.write_text(json.dumps(bad))
    with pytest.raises(ValueError) as from_file:
        bb.run_suite(str(path))
    with pytest.raises(ValueError) as from_dict:
        bb.run_suite(bad)
    file_message = str(from_file.value)
    assert "scenarios[0].nosie: unknown key (valid: " in file_message
    # "<path>:<line>:<column>: scenarios[0]..." -> "suite: scenarios[0]..."
    assert str(from_dict.value) == "suite: " + file_message.split(": ", 1)[1]
    with pytest.raises(ValueError, match=r"estimators\[0\].*unknown estimator 'nope'"):
        bb.run_suite({**SUITE, "estimators": [{"type": "nope"}]})
    with pytest.raises(ValueError, match=r"^threads: expected 1 to 1024, got 0$"):
        bb.run_suite(SUITE, threads=0)


def test_ctrl_c_stops_a_long_run_and_restores_the_handler():
    long_suite = {**SUITE, "trials": 1_000_000, "steps": 1000, "record_steps": False}
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        bb.run_suite(long_suite, threads=2)
    assert time.monotonic() - start < 30
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
