"""Closed-loop tasks from Python: the Gymnasium-style Task, the C++ BeliefEnv and BeliefWrapper."""

import gc

import numpy as np
import pytest

import beliefbench as bb

HORIZON = 12


def actions(dim, steps, seed=1):
    """A fixed action sequence, large enough that the clipping acts on some of them."""
    return np.random.default_rng(seed).uniform(-1.0, 1.0, size=(steps, dim))


def run_episode(task, seed=None, options=None, steps=None):
    """Every return value of one episode under actions(), as lists of arrays and numbers."""
    observation, info = task.reset(seed=seed, options=options)
    record = {"obs": [observation], "state": [info["state"]], "y": [info["y"]], "reward": []}
    for a in actions(task.action_dim, steps or task.horizon):
        observation, reward, terminated, truncated, info = task.step(a)
        record["obs"].append(observation)
        record["state"].append(info["state"])
        record["y"].append(info["y"])
        record["reward"].append(reward)
    return {key: np.array(value) for key, value in record.items()}


def assert_same_episode(a, b):
    for key in a:
        assert np.array_equal(a[key], b[key], equal_nan=True), key


def test_tasks_lists_every_task_with_the_estimators_parameter_shape():
    listed = {t["name"]: t for t in bb.tasks()}
    assert {"mountain-hike", "safe-nav"} <= set(listed)
    hike = listed["mountain-hike"]
    assert hike["description"]
    params = {p["name"]: p for p in hike["params"]}
    assert params["horizon"]["type"] == "int"
    assert params["horizon"]["default"] == "75"
    assert params["start_mode"]["choices"] == ["single", "multi"]
    estimator_param = bb.estimators()[0]["params"][0]
    number_keys = {"name", "type", "default", "min", "max", "help"}
    assert set(params["horizon"]) == number_keys
    assert set(estimator_param) <= number_keys | {"choices"}


def test_an_episode_runs_to_the_horizon():
    task = bb.make_task("mountain-hike", horizon=HORIZON, distractors=3)
    assert (task.name, task.horizon, task.action_dim) == ("mountain-hike", HORIZON, 2)
    assert (task.state_dim, task.obs_dim, task.raw_observation_dim) == (2, 2, 5)
    assert task.action_clip == "norm-ball" and task.action_radius == 0.5
    assert np.array_equal(task.action_high, [0.5, 0.5])
    assert np.array_equal(task.action_low, [-0.5, -0.5])

    observation, info = task.reset(seed=3)
    assert observation.shape == (5,) and info["t"] == 0
    assert np.array_equal(observation[:2], info["y"])
    assert np.array_equal(info["applied_input"], [0.0, 0.0])
    for t, a in enumerate(actions(2, HORIZON), start=1):
        observation, reward, terminated, truncated, info = task.step(list(a))
        assert observation.shape == (5,)
        assert info["state"].shape == (2,) and info["y"].shape == (2,)
        assert isinstance(reward, float) and info["cost"] == 0.0
        assert info["t"] == t and task.t == t
        assert terminated is False
        assert truncated is (t == HORIZON)
        # The clipping: u = a min(1, 0.5 / |a|).
        expected = a * min(1.0, 0.5 / np.linalg.norm(a))
        assert np.allclose(info["applied_input"], expected, rtol=0, atol=1e-15)
    with pytest.raises(RuntimeError, match=r"ended at its horizon \(12 steps\); call reset"):
        task.step([0.0, 0.0])
    task.reset()
    task.step([0.0, 0.0])  # a new episode steps again


def test_step_before_reset_raises():
    task = bb.make_task("safe-nav", horizon=3)
    with pytest.raises(RuntimeError, match="call reset"):
        task.step([0.0, 0.0])


def test_seeding_follows_gymnasium():
    task = bb.make_task("mountain-hike", horizon=HORIZON, distractors=2)
    first = run_episode(task, seed=5)
    second = run_episode(task)  # the next episode of stream 5
    assert_same_episode(run_episode(task, seed=5), first)
    assert not np.array_equal(first["state"], second["state"])
    assert not np.array_equal(first["obs"], second["obs"])
    assert_same_episode(run_episode(task, seed=5, options={"episode": 1}), second)
    assert not np.array_equal(run_episode(task, seed=6)["state"], first["state"])
    # A first reset without a seed is stream 0, episode 0.
    fresh = bb.make_task("mountain-hike", horizon=HORIZON, distractors=2)
    assert_same_episode(run_episode(fresh), run_episode(task, seed=0))


def test_a_blanked_observation():
    task = bb.make_task("mountain-hike", horizon=40, flicker=0.5, distractors=1)
    task.reset(seed=1)
    blanked = observed = 0
    for a in actions(2, 40):
        observation, _, _, _, info = task.step(a)
        if info["observed"]:
            observed += 1
            assert np.all(np.isfinite(info["y"])) and np.array_equal(observation[:2], info["y"])
        else:
            blanked += 1
            assert np.all(np.isnan(info["y"])) and np.array_equal(observation, np.zeros(3))
    assert blanked > 0 and observed > 0


def test_bad_actions_are_one_line_value_errors():
    task = bb.make_task("safe-nav", horizon=5)
    task.reset(seed=0)
    with pytest.raises(ValueError, match=r"^step: action: expected 2 entries, got 3$"):
        task.step([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^step: action: entry 1 is not a finite number \(nan\)$"):
        task.step(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match=r"^step: action: expected a vector of 2 numbers, got str$"):
        task.step("left")
    with pytest.raises(ValueError, match="expected a vector"):
        task.step(np.zeros((2, 1)))
    assert task.t == 0  # nothing stepped
    task.step((0.5, -0.5))  # a tuple is a vector


def test_bad_reset_arguments():
    task = bb.make_task("safe-nav", horizon=5)
    with pytest.raises(ValueError, match=r"^reset: seed: '-1' is outside \[0, 9007199254740991\]$"):
        task.reset(seed=-1)
    with pytest.raises(ValueError, match=r"^reset: seed: '1.5' is not a whole number$"):
        task.reset(seed=1.5)
    with pytest.raises(ValueError, match=r"^reset: options: unknown key 'level' \(valid: episode\)$"):
        task.reset(options={"level": 2})
    with pytest.raises(ValueError, match=r"^reset: options: episode: '-2' is outside"):
        task.reset(options={"episode": -2})
    task.reset(seed=np.uint64(4), options={"episode": np.int32(1)})  # numpy integers are ints


def test_bad_tasks_are_value_errors_naming_the_part():
    with pytest.raises(ValueError, match=r"^task: unknown task 'hike'"):
        bb.make_task("hike")
    with pytest.raises(ValueError, match=r"^task.*horizon.*'0'"):
        bb.make_task("mountain-hike", horizon=0)
    with pytest.raises(ValueError, match=r"^task\.noise.*unknown noise generator 'loud'"):
        bb.make_task("mountain-hike", noise="loud")
    with pytest.raises(ValueError, match=r"^noise_params: expected a dict of parameters, got list$"):
        bb.make_task("mountain-hike", noise="uniform", noise_params=[1])
    bb.make_task("mountain-hike", noise="truncated-gaussian", noise_params={"sigma": 0.5})


def test_the_model_keeps_the_task_alive():
    task = bb.make_task("safe-nav", horizon=5)
    model = task.model
    A = np.array(model.A)
    del task
    gc.collect()
    assert model.state_dim == 4 and np.array_equal(model.A, A)
    estimator = bb.make_estimator("kf", model)
    assert estimator.state_dim == 4


def test_noise_generator_changes_the_episode():
    uniform = run_episode(bb.make_task("mountain-hike", horizon=HORIZON), seed=2)
    vertex = run_episode(bb.make_task("mountain-hike", horizon=HORIZON, noise="vertex"), seed=2)
    assert not np.array_equal(uniform["state"], vertex["state"])


@pytest.mark.parametrize(
    "task_name, estimator, params",
    [
        ("mountain-hike", "sm-ellipsoid", {}),
        ("mountain-hike", "kf", {"confidence": 0.99}),
        ("safe-nav", "sm-ellipsoid", {}),
        ("safe-nav", "kf", {}),
        # A sampling estimator: the wrapper seeds it with the task's estimator_seed.
        ("mountain-hike", "pf", {"particles": 200}),
    ],
)
def test_the_wrapper_sees_what_the_cpp_closed_loop_sees(task_name, estimator, params):
    # Blanked observations too: the missing update is part of the order compared.
    task = bb.make_task(task_name, horizon=30, flicker=0.3)
    cpp = bb.BeliefEnv(task, estimator, **params)
    wrapper = bb.BeliefWrapper(task, bb.make_estimator(estimator, task.model, **params))
    assert wrapper.feature_dim == cpp.feature_dim == 2 * task.state_dim
    assert cpp.feature_kind == {"sm-ellipsoid": "set", "kf": "gaussian", "pf": "particle"}[estimator]

    seed, episode = 11, 2
    features, info = wrapper.reset(seed=seed, options={"episode": episode})
    expected = cpp.reset(seed, episode)
    assert info["belief_status"] == "ok"
    steps = blanked = 0
    for a in actions(task.action_dim, task.horizon, seed=4) * 3:  # clipped often
        assert np.array_equal(features, cpp.features)
        # The rest of the learned policy's input: the target relative to the belief's position.
        assert np.array_equal(expected[cpp.feature_dim :], info["target"] - features[:2])
        features, reward, _, truncated, info = wrapper.step(a)
        expected, cpp_reward, cpp_cost, done = cpp.step(a)
        assert reward == cpp_reward and info["cost"] == cpp_cost and truncated == done
        steps += 1
        blanked += not info["observed"]
    assert np.array_equal(features, cpp.features)
    assert done and steps == task.horizon and blanked > 0
    with pytest.raises(RuntimeError, match="call reset"):
        cpp.step(np.zeros(task.action_dim))


def test_the_cpp_env_without_an_estimator_reads_the_raw_observation():
    task = bb.make_task("mountain-hike", horizon=4, distractors=2)
    cpp = bb.BeliefEnv(task, None)
    assert cpp.feature_kind == "observation" and cpp.estimator is None
    observation, _ = task.reset(seed=8)
    cpp.reset(8, 0)
    assert np.array_equal(cpp.features, observation)
    with pytest.raises(ValueError, match="without an estimator"):
        bb.BeliefEnv(task, None, confidence=0.9)
    with pytest.raises(ValueError, match="unknown estimator"):
        bb.BeliefEnv(task, "kalman")


class LinearEnv:
    """A user's own environment in numpy: x+ = A x + B clip(a) + w, y = C x + v, with w, v uniform
    in their boxes; every third observation is lost (an all-NaN y). No "y" or "applied_input" in
    its info, so the wrapper reads the observation and the action by default."""

    A = np.array([[1.0, 0.1], [0.0, 0.95]])
    B = np.array([[0.0], [0.1]])
    C = np.array([[1.0, 0.0]])
    W, V = np.array([0.01, 0.02]), np.array([0.05])

    def __init__(self, horizon=25):
        self.horizon = horizon
        self.model = bb.Model(
            self.A,
            self.C,
            B=self.B,
            process_noise=bb.box(self.W),
            observation_noise=bb.box(self.V),
            initial_set={"center": [0.0, 0.0], "box": [0.5, 0.5]},
        )

    def observe(self):
        if self.t % 3 == 2:
            self.y = np.full(1, np.nan)
        else:
            self.y = self.C @ self.x + self.rng.uniform(-self.V, self.V)
        return self.y

    def reset(self, *, seed=None, options=None):
        self.rng = np.random.default_rng(seed)
        self.x = self.rng.uniform(-0.5, 0.5, size=2)
        self.t = 0
        return self.observe(), {"true_state": self.x.copy()}

    def step(self, action):
        u = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        self.x = self.A @ self.x + self.B @ u + self.rng.uniform(-self.W, self.W)
        self.t += 1
        return self.observe(), -float(self.x @ self.x), False, self.t == self.horizon, {}


def by_hand(estimator, observations, inputs, kind=None):
    """The wrapper's order written out: update(y_0); then predict(u_t), update(y_{t+1})."""
    out = []
    estimator.reset()
    for t, y in enumerate(observations):
        if t > 0:
            estimator.predict(inputs[t - 1])
        if np.all(np.isnan(y)):
            estimator.update_missing()
        else:
            estimator.update(y)
        out.append(estimator.features(kind))
    return np.array(out)


@pytest.mark.parametrize("estimator, kind", [("sm-ellipsoid", None), ("kf", None), ("kf", "set")])
def test_the_wrapper_on_a_users_own_env(estimator, kind):
    env = LinearEnv()
    wrapper = bb.BeliefWrapper(env, bb.make_estimator(estimator, env.model), features=kind)
    assert wrapper.horizon == env.horizon  # other attributes come from the env
    acts = actions(1, env.horizon, seed=9) * 2
    features, info = wrapper.reset(seed=4)
    assert "true_state" in info and info["belief_status"] == "ok"
    seen, observations = [features], [env.y]
    for a in acts:
        features, reward, terminated, truncated, info = wrapper.step(a)
        seen.append(features)
        observations.append(env.y)
        assert "predict_status" in info
    assert truncated
    # The wrapper passes the raw action (not clipped: the env's info has no applied_input).
    expected = by_hand(bb.make_estimator(estimator, env.model), observations, acts, kind)
    assert np.array_equal(np.array(seen), expected)
    # Features of the unclipped action differ from those of the clipped one: the test sees u.
    clipped = by_hand(bb.make_estimator(estimator, env.model), observations,
                      np.clip(acts, -1, 1), kind)
    assert not np.array_equal(clipped, expected)


def test_the_wrapper_with_callables():
    env = LinearEnv()
    est = bb.make_estimator("sm-ellipsoid", env.model)
    # The user's callables: the input is the clipped action, and every observation is dropped.
    wrapper = bb.BeliefWrapper(
        env,
        est,
        observation=lambda observation, info: None,
        action_input=lambda action, info: np.clip(action, -1.0, 1.0),
    )
    acts = actions(1, env.horizon, seed=9) * 2
    features, _ = wrapper.reset(seed=4)
    seen = [features]
    for a in acts:
        seen.append(wrapper.step(a)[0])
    nan = np.full(1, np.nan)
    expected = by_hand(bb.make_estimator("sm-ellipsoid", env.model), [nan] * len(seen),
                       np.clip(acts, -1, 1))
    assert np.array_equal(np.array(seen), expected)


def test_the_wrapper_checks_the_feature_map_up_front():
    env = LinearEnv()
    with pytest.raises(ValueError, match="features"):
        bb.BeliefWrapper(env, bb.make_estimator("sm-ellipsoid", env.model), features="gaussian")
    with pytest.raises(ValueError, match="features"):
        bb.BeliefWrapper(env, bb.make_estimator("kf", env.model), features="pixels")
