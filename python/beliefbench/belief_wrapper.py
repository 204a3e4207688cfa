"""BeliefWrapper: any reset/step environment seen through an estimator's belief.

The wrapped environment keeps its own observation and dynamics; the wrapper runs the estimator
alongside it and hands the policy the belief's feature vector instead of the observation, in the
order of beliefbench's C++ closed loop (suites/include/bb/suites/belief_env.h), so a policy sees
here what it would see in the suites and the trainer:

    reset:    env.reset(), [estimator.set_seed(env.estimator_seed)], estimator.reset(),
              update(y_0)                                          -> features of x_0's belief
    step(a):  env.step(a), predict(u_t), update(y_{t+1})           -> features of x_{t+1}'s belief

A missing observation (None, or all NaN) is update_missing() instead of update().
"""

import numpy as np

__all__ = ["BeliefWrapper"]


def _is_missing(y):
    if y is None:
        return True
    array = np.asarray(y, dtype=float)
    return array.size > 0 and array.ndim <= 1 and bool(np.all(np.isnan(array)))


class BeliefWrapper:
    """Wraps ``env`` (reset(seed=None, options=None) -> (observation, info) and step(action) ->
    (observation, reward, terminated, truncated, info), the Gymnasium signatures) so that both
    return ``estimator``'s belief features (Estimator.features(features)) as the observation.

    estimator: made by the caller for the environment's model (make_estimator(name, task.model)
    for a beliefbench Task; a beliefbench.Model of one's own for one's own environment).
    features: the feature map ("set", "gaussian", "particle"); None: the map for the estimator's
    belief form.
    observation: callable (observation, info) -> y, or None for a missing observation. Default:
    info["y"] when the info has it, else the observation itself.
    action_input: callable (action, info) -> u_t, the input the dynamics applied. Default:
    info["applied_input"] when the info has it (the clipped action), else the action itself.

    The info dicts gain "belief_status" (the status of the update the features come from) and,
    after a step, "predict_status". Other attributes are looked up on the wrapped environment.
    """

    def __init__(self, env, estimator, features=None, observation=None, action_input=None):
        self.env = env
        self.estimator = estimator
        self.features = features
        self._observation = observation
        self._action_input = action_input
        # Checks the feature map against the estimator now (an unknown map, or moments the
        # belief does not carry, raise ValueError here rather than at the first step).
        self.feature_dim = len(estimator.features(features))

    def _y(self, observation, info):
        if self._observation is not None:
            return self._observation(observation, info)
        if isinstance(info, dict) and "y" in info:
            return info["y"]
        return observation

    def _u(self, action, info):
        if self._action_input is not None:
            return self._action_input(action, info)
        if isinstance(info, dict) and "applied_input" in info:
            return info["applied_input"]
        return action

    def _observe(self, observation, info):
        y = self._y(observation, info)
        if _is_missing(y):
            status = self.estimator.update_missing()
        else:
            status = self.estimator.update(y)
        info = dict(info) if isinstance(info, dict) else {}
        info["belief_status"] = status
        return self.estimator.features(self.features), info

    def reset(self, *, seed=None, options=None):
        """env.reset(seed=seed, options=options), then the estimator from its model's initial set
        conditioned on y_0 (seeded first with env.estimator_seed when the environment has one).
        Returns (features, info)."""
        observation, info = self.env.reset(seed=seed, options=options)
        # An environment that names the estimator's seed for its episode (a beliefbench Task:
        # the C++ closed loop's) gets it, so a sampling estimator draws what it draws there.
        estimator_seed = getattr(self.env, "estimator_seed", None)
        if estimator_seed is not None:
            self.estimator.set_seed(estimator_seed)
        self.estimator.reset()
        return self._observe(observation, info)

    def step(self, action):
        """env.step(action), predict(u_t), update(y_{t+1}). Returns (features, reward, terminated,
        truncated, info)."""
        observation, reward, terminated, truncated, info = self.env.step(action)
        predict_status = self.estimator.predict(self._u(action, info))
        features, info = self._observe(observation, info)
        info["predict_status"] = predict_status
        return features, reward, terminated, truncated, info

    def __getattr__(self, name):
        # Only reached for names the wrapper lacks; "env" itself missing means __init__ has not
        # set it (copy, pickle), where forwarding would recurse.
        if name == "env" or name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.env, name)

    def __repr__(self):
        return f"<beliefbench.BeliefWrapper {self.estimator!r} on {self.env!r}>"
