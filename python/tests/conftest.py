"""Shared fixtures: the executable to compare against, and a small model with its data."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import beliefbench as bb

# A 2-state constant-velocity system with one input and a position sensor; box bounds.
MODEL_YAML = """\
A: [[1, 0.1], [0, 1]]
B: [[0.005], [0.1]]
C: [[1, 0]]
process_noise: {box: [0.01, 0.02]}
observation_noise: {box: [0.1]}
initial_set: {center: [0, 0], box: [1, 1]}
"""

STEPS = 40


@pytest.fixture(scope="session")
def executable():
    path = os.environ.get("BB_EXECUTABLE")
    if not path:
        pytest.skip("BB_EXECUTABLE (the beliefbench executable) is not set; ctest sets it")
    return path


def run_cli(executable, *args, check=True):
    """Runs `beliefbench ARGS`; returns the completed process (stderr as text)."""
    done = subprocess.run([executable, *args], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"beliefbench {' '.join(args)} failed: {done.stderr}")
    return done


def cli_error(executable, *args):
    """The one-line message of a command that must fail with exit status 2, without the
    'beliefbench: error: ' prefix."""
    done = run_cli(executable, *args, check=False)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    prefix = "beliefbench: error: "
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):]


@pytest.fixture(scope="session")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "model.yaml"
    path.write_text(MODEL_YAML)
    return path


@pytest.fixture(scope="session")
def model(model_file):
    return bb.Model.from_file(str(model_file))


def simulate(model, steps=STEPS, seed=7, missing=(5, 6, 17)):
    """A trajectory inside the bounds (uniform noise), with missing observations: the dict
    estimate() takes (y with NaN rows)."""
    rng = np.random.default_rng(seed)
    a, b, c = model.A, model.B, model.C
    q = model.process_noise["box"]
    r = model.observation_noise["box"]
    x = rng.uniform(-0.5, 0.5, size=2)
    xs, ys, us = [], [], []
    for t in range(steps):
        xs.append(x)
        y = c @ x + rng.uniform(-r, r)
        ys.append(np.full(1, np.nan) if t in missing else y)
        u = np.array([np.sin(0.3 * t)])
        us.append(u)
        x = a @ x + b @ u + rng.uniform(-q, q)
    return {"u": np.array(us), "y": np.array(ys), "x": np.array(xs)}


def write_data_csv(path, data):
    """The data file of the same trajectory (header t,u0,y0,x0,x1; empty y cells = missing),
    numbers in repr form so that the file holds exactly the arrays' doubles."""
    lines = ["t,u0,y0,x0,x1"]
    for t in range(len(data["y"])):
        y = data["y"][t]
        y_text = "" if np.isnan(y).all() else repr(float(y[0]))
        cells = [str(t), repr(float(data["u"][t][0])), y_text]
        cells += [repr(float(v)) for v in data["x"][t]]
        lines.append(",".join(cells))
    pathlib.Path(path).write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="session")
def data(model):
    return simulate(model)


@pytest.fixture(scope="session")
def data_file(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("data") / "data.csv"
    write_data_csv(path, data)
    return path
