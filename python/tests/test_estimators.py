"""Every estimator through the module against the C++ command line on the same data, bit for bit;
the Estimator object's calls, views and errors."""

import csv
import gc

import numpy as np
import pytest

import beliefbench as bb
from conftest import cli_error, run_cli

NAMES = [entry["name"] for entry in bb.estimators()]


def read_cli_output(path, n):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    center = np.array([[float(row[f"c{i}"]) for i in range(n)] for row in rows])
    shape = np.array(
        [[[float(row[f"P{i}_{j}"]) for j in range(n)] for i in range(n)] for row in rows]
    )
    return {
        "status": np.array([row["status"] for row in rows]),
        "center": center,
        "shape": shape,
        "trace": np.array([float(row["trace"]) for row in rows]),
        "contained": np.array([row["contained"] == "true" for row in rows]),
        "unresolved": np.array([row["contained"] == "unresolved" for row in rows]),
        "distance": np.array([float(row["distance"]) for row in rows]),
    }


def test_listing_has_the_builtins_with_their_parameters():
    names = set(NAMES)
    assert {"sm-ellipsoid", "sm-sdp", "sbm", "sm-box", "kf", "ekf", "ukf", "pf"} <= names
    kf = next(e for e in bb.estimators() if e["name"] == "kf")
    assert kf["guarantee"] == "confidence" and kf["belief_form"] == "gaussian"
    confidence = next(p for p in kf["params"] if p["name"] == "confidence")
    assert confidence["type"] == "double" and 0 < confidence["min"] < confidence["max"] < 1
    assert float(confidence["default"]) == 0.99
    assert next(e for e in bb.estimators() if e["name"] == "sm-ellipsoid")["guarantee"] == (
        "guaranteed"
    )
    sbm = {p["name"]: p for p in next(e for e in bb.estimators() if e["name"] == "sbm")["params"]}
    assert sbm["gain"]["type"] == "choice" and sbm["gain"]["choices"] == ["optimal", "fixed", "learned"]
    # Free text (a file path) is "text", as `beliefbench list` prints it, with no choices.
    assert sbm["gain_file"]["type"] == "text" and "choices" not in sbm["gain_file"]


@pytest.mark.parametrize("name", NAMES)
def test_every_estimator_is_bit_identical_to_the_command_line(
    name, executable, model, model_file, data, data_file, tmp_path
):
    out = tmp_path / "out.csv"
    run_cli(executable, "estimate", "--model", str(model_file), "--data", str(data_file),
            "--estimator", name, "--out", str(out), "--quiet")
    expected = read_cli_output(out, model.state_dim)

    # estimate() on the data file and on the arrays.
    for source in (str(data_file), data):
        got = bb.estimate(model, source, name)
        for key in ("center", "shape", "trace", "contained", "unresolved", "distance"):
            assert np.array_equal(got[key], expected[key], equal_nan=key != "contained"), key
        assert list(got["status"]) == list(expected["status"])

    # The same steps by hand: update / update_missing, the belief, predict.
    est = bb.make_estimator(name, model)
    for t in range(len(data["y"])):
        y = data["y"][t]
        if np.isnan(y).all():
            est.update_missing()
        else:
            est.update(y)
        assert np.array_equal(est.belief.center, expected["center"][t]), t
        assert np.array_equal(est.belief.shape, expected["shape"][t]), t
        est.predict(data["u"][t])


@pytest.mark.parametrize("name", NAMES)
def test_belief_arrays_are_live_read_only_views(name, model, data):
    est = bb.make_estimator(name, model)
    center, shape = est.center, est.shape
    assert not center.flags.writeable and not shape.flags.writeable
    assert np.shares_memory(center, est.belief.center)
    address = center.__array_interface__["data"][0]
    # The storage never moves, across steps and resets: a view taken once stays valid.
    for t in range(10):
        est.step(data["y"][t], data["u"][t])
        assert np.array_equal(center, est.belief.center)
    est.reset()
    est.step(data["y"][0], data["u"][0])
    assert est.center.__array_interface__["data"][0] == address
    assert np.array_equal(shape, np.array(est.belief.shape))
    # The view keeps its estimator alive.
    del est
    gc.collect()
    assert np.isfinite(center).all()


def test_step_is_update_then_predict(model, data):
    by_step = bb.make_estimator("sm-ellipsoid", model)
    by_hand = bb.make_estimator("sm-ellipsoid", model)
    for t in range(len(data["y"])):
        status = by_step.step(data["y"][t], data["u"][t])
        if np.isnan(data["y"][t]).all():
            by_hand.update_missing()
        else:
            by_hand.update(data["y"][t])
        by_hand.predict(data["u"][t])
        assert status in ("ok", "degenerate")
        assert np.array_equal(by_step.center, by_hand.center)
        assert np.array_equal(by_step.shape, by_hand.shape)
    # None is a missing observation too.
    a = bb.make_estimator("kf", model)
    b = bb.make_estimator("kf", model)
    a.step(None, data["u"][0])
    b.update_missing()
    b.predict(data["u"][0])
    assert np.array_equal(a.center, b.center) and np.array_equal(a.shape, b.shape)


def test_guaranteed_belief_contains_the_truth_and_reset_to_a_given_set(model, data):
    est = bb.make_estimator("sm-ellipsoid", model)
    for t in range(len(data["y"])):
        y = data["y"][t]
        est.update_missing() if np.isnan(y).all() else est.update(y)
        assert est.contains(data["x"][t]) == "contained"
        assert est.distance(data["x"][t]) <= 1 + 1e-9
        est.predict(data["u"][t])
    est.reset(np.array([1.0, 2.0]), np.diag([0.25, 4.0]))
    assert np.array_equal(est.center, [1.0, 2.0])
    assert np.array_equal(est.shape, np.diag([0.25, 4.0]))
    assert est.contains(np.array([1.0, 4.0])) == "contained"
    assert est.contains(np.array([1.0, 4.1])) == "missed"


def test_features_follow_the_belief_form(model, data):
    kf = bb.make_estimator("kf", model)
    kf.update(data["y"][0])
    belief = kf.belief
    expected = np.concatenate([belief.mean, np.sqrt(np.diag(belief.covariance))])
    assert np.array_equal(kf.features(), expected)
    sm = bb.make_estimator("sm-ellipsoid", model)
    sm.update(data["y"][0])
    assert np.array_equal(sm.features(), np.concatenate([sm.center, np.sqrt(np.diag(sm.shape))]))
    assert sm.belief.mean is None
    with pytest.raises(ValueError, match="gaussian"):
        sm.features("gaussian")


def test_pf_seed_makes_runs_reproducible(model, data):
    def run(seed):
        est = bb.make_estimator("pf", model)
        est.set_seed(seed)
        est.reset()
        for t in range(10):
            est.step(data["y"][t], data["u"][t])
        return np.array(est.center)

    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


def test_inconsistent_observation_is_flagged_and_warned(model, data):
    est = bb.make_estimator("sm-ellipsoid", model)
    assert est.update(np.array([50.0])) == "inconsistent"
    assert est.status == "inconsistent"
    bad = {key: np.array(value) for key, value in data.items()}
    bad["y"][3] = [50.0]
    with pytest.warns(bb.InconsistentDataWarning, match=r"1 of 40 steps inconsistent.*t = 3"):
        result = bb.estimate(model, bad, "sm-ellipsoid")
    assert result["status"][3] == "inconsistent"
    assert (result["status"][:3] != "inconsistent").all()


def test_a_truth_outside_the_bounds_is_reported_as_the_command_line_reports_it(
    executable, model, model_file, data, tmp_path
):
    from conftest import write_data_csv

    bad = {key: np.array(value) for key, value in data.items()}
    bad["x"][10, 1] += 0.5  # the velocity of x_10 alone: w_9 and w_10 far outside their box
    path = tmp_path / "bad.csv"
    write_data_csv(path, bad)
    done = run_cli(executable, "estimate", "--model", str(model_file), "--data", str(path),
                   "--estimator", "sm-ellipsoid", "--out", str(tmp_path / "o.csv"), "--quiet")
    assert "the ground truth violates the declared bounds 2 times " in done.stderr
    with pytest.warns(bb.InconsistentDataWarning,
                      match=r"violates the declared bounds 2 times .*process noise at t = 9"):
        result = bb.estimate(model, bad, "sm-ellipsoid")
    assert [(v["term"], v["t"]) for v in result["bound_violations"]] == [
        ("process noise", 9), ("process noise", 10)]
    assert all(v["gauge"] > 20 for v in result["bound_violations"])
    assert bb.estimate(model, data, "sm-ellipsoid")["bound_violations"] == []


def test_bad_calls_raise_value_errors_naming_the_argument(model):
    est = bb.make_estimator("kf", model)
    with pytest.raises(ValueError, match=r"^update: y: expected 1 entries, got 2$"):
        est.update(np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match=r"^update: y: entry 0 is not a finite number \(nan\)$"):
        est.update(np.array([np.nan]))
    with pytest.raises(ValueError, match=r"^predict: u: entry 0 is not a finite number \(inf\)$"):
        est.predict(np.array([np.inf]))
    with pytest.raises(ValueError, match=r"^predict: u: expected 1 entries, got None$"):
        est.predict()
    with pytest.raises(ValueError, match=r"^reset: shape: expected shape \(2, 2\), got"):
        est.reset(np.zeros(2), np.eye(3))
    with pytest.raises(ValueError, match="positive semidefinite"):
        est.reset(np.zeros(2), np.array([[1.0, 0.0], [0.0, -1.0]]))
    with pytest.raises(ValueError, match="give both center and shape"):
        est.reset(np.zeros(2))


def test_unknown_names_and_bad_parameters_give_the_command_line_message(
    executable, model, model_file, data_file, tmp_path
):
    out = str(tmp_path / "o.csv")
    base = ["estimate", "--model", str(model_file), "--data", str(data_file), "--out", out]
    for args, call in [
        (["--estimator", "nope"], lambda: bb.make_estimator("nope", model)),
        (["--estimator", "kf", "--param", "confidence=2"],
         lambda: bb.make_estimator("kf", model, confidence=2)),
        (["--estimator", "kf", "--param", "nosuch=1"],
         lambda: bb.make_estimator("kf", model, nosuch=1)),
        (["--estimator", "pf", "--param", "particles=0.5"],
         lambda: bb.make_estimator("pf", model, particles=0.5)),
    ]:
        expected = cli_error(executable, *base, *args)
        with pytest.raises(ValueError) as raised:
            call()
        assert str(raised.value) == expected


def test_plugin_load_errors_are_one_line_value_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^load_plugin .*missing\.so: no such file$"):
        bb.load_plugin(str(tmp_path / "missing.so"))
    not_a_library = tmp_path / "empty.so"
    not_a_library.write_bytes(b"")
    with pytest.raises(ValueError, match=r"^load_plugin .*empty\.so: cannot load: "):
        bb.load_plugin(str(not_a_library))
