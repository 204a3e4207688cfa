"""estimate() on arrays: the data checks and their messages, and the result's layout."""

import numpy as np
import pytest

import beliefbench as bb


def test_result_layout_and_containment(model, data):
    result = bb.estimate(model, data, "sm-ellipsoid")
    steps = len(data["y"])
    assert result["center"].shape == (steps, 2)
    assert result["shape"].shape == (steps, 2, 2)
    assert result["status"].shape == (steps,)
    assert np.array_equal(result["t"], np.arange(steps))
    assert result["contained"].all() and (result["distance"] <= 1 + 1e-9).all()
    assert (result["trace"] == np.trace(result["shape"], axis1=1, axis2=2)).all()
    without_truth = bb.estimate(model, {"u": data["u"], "y": data["y"]}, "sm-ellipsoid")
    assert "contained" not in without_truth and "distance" not in without_truth
    assert np.array_equal(without_truth["center"], result["center"])


def test_parameters_and_an_estimator_object(model, data):
    a = bb.estimate(model, data, "kf", confidence=0.999)
    est = bb.make_estimator("kf", model, confidence=0.999)
    b = bb.estimate(model, data, est)
    assert np.array_equal(a["shape"], b["shape"])
    assert not np.array_equal(a["shape"], bb.estimate(model, data, "kf")["shape"])
    with pytest.raises(ValueError, match="another Model"):
        bb.estimate(bb.Model.from_scenario("constant-velocity"), data, est)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"y": np.ones((40, 2))}, r"^data: y: expected a T x 1 array \(the observation dimension is 1\) or a 1-D array, got float64 array of shape \(40, 2\)$"),
        ({"u": np.ones(39)}, r"^data: u: expected 40 rows \(as the other arrays\), got 39$"),
        ({"x": np.ones((40, 3))}, r"^data: x: expected a 40 x 2 array \(the state dimension is 2\), got float64 array of shape \(40, 3\)$"),
        ({"u": np.where(np.arange(40)[:, None] == 4, np.inf, 0.0)},
         r"^data: u\[4\]\[0\]: not a finite number \(inf\)$"),
        ({"x": np.where(np.arange(40)[:, None] == 2, np.nan, np.zeros((40, 2)))},
         r"^data: x\[2\]\[0\]: not a finite number \(nan\)$"),
        ({"t": np.r_[0:20, 19:39]}, r"^data: t\[20\]: 19 does not increase \(t\[19\] is 19\)$"),
        ({"z": np.ones(40)}, r"^data: unknown key 'z' \(valid: t, u, y, x\)$"),
        ({"y": "abc"}, r"^data: y: expected an array of numbers, got str$"),
    ],
)
def test_bad_data_raise_naming_key_and_row(model, data, change, message):
    with pytest.raises(ValueError, match=message):
        bb.estimate(model, {**data, **change}, "kf")


def test_partly_missing_observation_is_an_error():
    model = bb.Model(
        A=np.eye(2), C=np.eye(2), process_noise=bb.box([0.1, 0.1]),
        observation_noise=bb.box([0.1, 0.1]), initial_set={"center": [0, 0], "box": [1, 1]},
    )
    y = np.zeros((5, 2))
    y[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"^data: y\[3\]: 1 of 2 entries are NaN: a missing "):
        bb.estimate(model, {"y": y}, "kf")
    with pytest.raises(ValueError, match=r"^data: missing key 'y'"):
        bb.estimate(model, {}, "kf")
    y[3] = np.nan
    result = bb.estimate(model, {"y": y}, "sm-ellipsoid")
    assert np.array_equal(result["shape"][3], result["shape"][3])  # a missing step still has a set


def test_data_file_errors_name_the_file_and_row(model, tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("t,u0,y0\n0,0,1\n1,zero,1\n")
    with pytest.raises(ValueError, match=r"d\.csv:3"):
        bb.estimate(model, str(path), "kf")
    with pytest.raises(ValueError, match=r"d\.csv:3"):
        bb.estimate(model, path, "kf")  # an os.PathLike as well as a str
    with pytest.raises(ValueError, match=r"^data: expected a data file's path or a dict"):
        bb.estimate(model, 3, "kf")
