"""Model from arrays, from a file and from a scenario: the same model, and for bad input the same
message as the model file reader's (the file's line and column aside)."""

import re

import numpy as np
import pytest

import beliefbench as bb
from conftest import MODEL_YAML

GOOD = dict(
    A=np.array([[1, 0.1], [0, 1]]),
    C=np.array([[1.0, 0.0]]),
    B=np.array([[0.005], [0.1]]),
    process_noise=bb.box([0.01, 0.02]),
    observation_noise=bb.box([0.1]),
    initial_set={"center": [0, 0], "box": [1, 1]},
)


def test_arrays_and_file_give_the_same_model(model):
    m = bb.Model(**GOOD)
    assert (m.state_dim, m.input_dim, m.obs_dim, m.is_linear) == (2, 1, 1, True)
    for key in ("A", "B", "C"):
        assert np.array_equal(getattr(m, key), getattr(model, key))
    assert np.array_equal(m.process_noise["box"], model.process_noise["box"])
    assert np.array_equal(m.initial_set["shape"], model.initial_set["shape"])
    # A box initial set enters as its minimum-trace ellipsoid: (sum q) diag(q).
    assert np.array_equal(m.initial_set["shape"], np.diag([2.0, 2.0]))
    ellipsoidal = bb.Model(**{**GOOD, "observation_noise": bb.ellipsoid([[0.01]])})
    assert np.array_equal(ellipsoidal.observation_noise["ellipsoid"], [[0.01]])
    no_input = bb.Model(**{k: v for k, v in GOOD.items() if k != "B"})
    assert no_input.input_dim == 0


def test_scenario_models_include_the_nonlinear_ones():
    cv = bb.Model.from_scenario("constant-velocity", dt=0.2)
    assert cv.state_dim == 4 and cv.is_linear
    assert cv.A[0, 2] == 0.2
    pendulum = bb.Model.from_scenario("pendulum")
    assert not pendulum.is_linear
    with pytest.raises(ValueError, match="unknown scenario"):
        bb.Model.from_scenario("nope")


def file_message(tmp_path, text):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as raised:
        bb.Model.from_file(str(path))
    # "<file>:<line>:<column>: key: what" -> "key: what"
    return re.sub(r"^[^:]*m\.yaml(:\d+:\d+)?: ", "", str(raised.value))


@pytest.mark.parametrize(
    "change, yaml_line",
    [
        ({"A": [[1, 0, 0], [0, 1, 0]]}, "A: [[1, 0, 0], [0, 1, 0]]"),
        ({"C": [[1, 0, 0]]}, "C: [[1, 0, 0]]"),
        ({"B": [[1]]}, "B: [[1]]"),
        ({"A": [[1, float("nan")], [0, 1]]}, "A: [[1, nan], [0, 1]]"),
        ({"A": [[1, float("inf")], [0, 1]]}, "A: [[1, inf], [0, 1]]"),
        ({"process_noise": {"box": [0.01, -1]}}, "process_noise: {box: [0.01, -1]}"),
        ({"process_noise": {"box": [0.01]}}, "process_noise: {box: [0.01]}"),
        ({"process_noise": {"ellipsoid": [[1, 0], [0, -1]]}},
         "process_noise: {ellipsoid: [[1, 0], [0, -1]]}"),
        ({"process_noise": {"ellipsoid": [[1, 2], [0, 1]]}},
         "process_noise: {ellipsoid: [[1, 2], [0, 1]]}"),
        ({"process_noise": {"sphere": [1]}}, "process_noise: {sphere: [1]}"),
        ({"initial_set": {"center": [0, 0]}}, "initial_set: {center: [0, 0]}"),
        ({"initial_set": {"center": [0], "box": [1, 1]}}, "initial_set: {center: [0], box: [1, 1]}"),
        ({"A": [[1, 0], [0]]}, "A: [[1, 0], [0]]"),
        ({"A": "eye"}, "A: eye"),
    ],
)
def test_bad_models_raise_the_file_readers_message(tmp_path, change, yaml_line):
    key = yaml_line.split(":")[0]
    text = "\n".join(
        yaml_line if line.startswith(key + ":") else line for line in MODEL_YAML.splitlines()
    )
    expected = file_message(tmp_path, text)
    with pytest.raises(ValueError) as raised:
        bb.Model(**{**GOOD, **change})
    assert str(raised.value) == "Model: " + expected


def test_missing_bound_and_foreign_values():
    with pytest.raises(ValueError, match=r"^Model: observation_noise: missing"):
        bb.Model(**{k: v for k, v in GOOD.items() if k != "observation_noise"})
    with pytest.raises(ValueError, match=r"^Model: A: cannot be written in a document: object"):
        bb.Model(**{**GOOD, "A": object()})
    with pytest.raises(ValueError, match=r"no such file"):
        bb.Model.from_file("/nonexistent/model.yaml")
    with pytest.raises(ValueError, match=r"^Model\.from_file: path: expected a path"):
        bb.Model.from_file(3)


def test_from_file_takes_a_pathlike(model_file, model):
    assert np.array_equal(bb.Model.from_file(model_file).A, model.A)
