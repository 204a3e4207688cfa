"""beliefbench from Python: estimators, verification tools and closed-loop tasks.

The estimators and the runs are beliefbench's C++ code (the extension ``beliefbench._core``);
numpy arrays go in and come out. See docs/python.md for the guide and the API reference.
"""

import numpy as np

from ._core import (
    Belief,
    BeliefEnv,
    Estimator,
    InconsistentDataWarning,
    Model,
    Task,
    estimate,
    estimators,
    falsify,
    load_plugin,
    make_estimator,
    make_task,
    tasks,
)
from ._core import _run_suite as _core_run_suite
from .belief_wrapper import BeliefWrapper

__all__ = [
    "Belief",
    "BeliefEnv",
    "BeliefWrapper",
    "Estimator",
    "InconsistentDataWarning",
    "Model",
    "Task",
    "box",
    "ellipsoid",
    "estimate",
    "estimators",
    "falsify",
    "load_plugin",
    "make_estimator",
    "make_task",
    "run_suite",
    "tasks",
]


def box(half_widths):
    """The noise bound |w_i| <= half_widths[i], for Model(process_noise=..., ...)."""
    return {"box": half_widths}


def ellipsoid(shape):
    """The noise bound w^T shape^-1 w <= 1, for Model(process_noise=..., ...)."""
    return {"ellipsoid": shape}


def _records(columns):
    """Columns as one numpy structured array, in column order: the labels come as lists of str
    (as str fields, also when there are no rows), the figures as arrays."""
    arrays = {
        name: np.asarray(values, dtype=str) if isinstance(values, list) else np.asarray(values)
        for name, values in columns.items()
    }
    length = len(next(iter(arrays.values()))) if arrays else 0
    out = np.empty(length, dtype=[(name, array.dtype) for name, array in arrays.items()])
    for name, array in arrays.items():
        out[name] = array
    return out


def run_suite(suite, threads=None):
    """Runs a suite (a suite file's path, or a dict with the suite file's keys) as
    ``beliefbench run`` does, and returns a dict:

    - ``results``: the results.json document (suite, run, host, cells or closed_loop_cells);
    - ``trials``: one record per (cell, trial) as a numpy structured array (cell, the row's
      labels, trial, steps, misses, ..., ns_mean; the closed loop adds total_return, cost,
      violation_steps, shield_interventions);
    - ``steps``: one record per recorded step (the suite's ``record_steps``), same labels.

    The GIL is released while it runs; Ctrl-C stops it with KeyboardInterrupt.
    """
    raw = _core_run_suite(suite, threads)
    return {
        "results": raw["results"],
        "trials": _records(raw["trials"]),
        "steps": _records(raw["steps"]),
    }
