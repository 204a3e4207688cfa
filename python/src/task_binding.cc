// tasks(), make_task(name, noise, noise_params, **params) and the Task object: a closed-loop task
// as a Gymnasium-style environment (reset/step with Gymnasium's signatures, duck-typed); and
// BeliefEnv, the C++ closed loop's learning environment (suites/belief_env.h), for comparing a
// Python loop with the one the suites and the trainer run.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <climits>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "array_convert.h"
#include "bb/core/error.h"
#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/features.h"
#include "bb/suites/belief_env.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"
#include "bindings.h"
#include "model_binding.h"
#include "param_dict.h"
#include "python_args.h"

namespace bb::python {

namespace py = pybind11;

namespace {

// What a Python user's make_task is called in the messages (a suite says "suite.yaml: tasks[0]",
// the command line "--task").
constexpr const char* kTaskWhere = "task";

struct PyTask {
  std::shared_ptr<const Task> task;
  std::unique_ptr<TaskEpisode> episode;  // references *task: declared after it, destroyed first
  std::string noise;
  RawParams params, noise_params;  // as given, for repr
  std::uint64_t seed = 0;          // the stream of the current episode
  std::int64_t next_episode = 0;   // what reset() without a seed starts
  int current_episode = 0;         // the episode reset last started
  bool started = false;            // reset was called
};

py::list TaskList() {
  py::list out;
  for (const TaskInfo& info : Tasks()) {
    py::dict entry;
    entry["name"] = info.name;
    entry["description"] = info.description;
    entry["params"] = ParamList(info.params);
    out.append(entry);
  }
  return out;
}

PyTask MakePyTask(const std::string& name, const std::string& noise, const py::object& noise_params,
                  const py::kwargs& params) {
  TaskEntry entry;
  entry.name = entry.type = name;
  entry.params = RawParamsFrom(params, fmt::format("{} {}", kTaskWhere, name));
  entry.noise = noise;
  entry.noise_params =
      ParamsFromDict(noise_params, "noise_params", fmt::format("{}.noise {}", kTaskWhere, noise));
  entry.where = kTaskWhere;
  PyTask out;
  out.task = MakeTaskFromEntry(entry);
  out.episode = out.task->NewEpisode();
  out.noise = noise;
  out.params = entry.params;
  out.noise_params = entry.noise_params;
  return out;
}

// The action as a vector of the action space's dimension, every entry finite. The map aliases
// `array`, which the caller keeps.
VecMap ActionView(const py::object& action, DoubleArray& array, int dim) {
  array = ArrayOf(action, "step: action", fmt::format("a vector of {} numbers", dim));
  return VectorView(array, "step: action", dim);
}

// The episode's step state as the info dict (Gymnasium's fifth return value).
py::dict StepInfo(const TaskEpisode& episode, double cost) {
  py::dict info;
  info["t"] = episode.t();
  info["y"] = CopyToArray(episode.observation());
  info["observed"] = episode.observed();
  info["state"] = CopyToArray(episode.state());
  info["applied_input"] = CopyToArray(episode.applied_input());
  info["cost"] = cost;
  info["target"] = CopyToArray(episode.context().target);
  return info;
}

py::tuple Reset(PyTask& self, const py::object& seed, const py::object& options) {
  std::optional<std::int64_t> episode;
  if (!options.is_none()) {
    if (!py::isinstance<py::dict>(options)) {
      throw InputError("reset: options",
                       fmt::format("expected a dict or None, got {}", DescribeValue(options)));
    }
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(options)) {
      const std::string name = py::str(key).cast<std::string>();
      if (name != "episode") {
        throw InputError("reset: options", fmt::format("unknown key '{}' (valid: episode)", name));
      }
      episode = WholeNumber(value, 0, INT_MAX, "reset: options: episode");
    }
  }
  if (!seed.is_none()) {
    self.seed = SeedNumber(seed, "reset: seed");
    self.next_episode = 0;
  }
  if (!episode) {
    if (self.next_episode > INT_MAX) {
      throw InputError("reset",
                       fmt::format("stream {} has no episode after {}", self.seed, INT_MAX));
    }
    episode = self.next_episode;
  }
  self.episode->Reset(self.seed, static_cast<int>(*episode));
  self.current_episode = static_cast<int>(*episode);
  self.next_episode = *episode + 1;
  self.started = true;
  return py::make_tuple(CopyToArray(self.episode->RawObservation()), StepInfo(*self.episode, 0.0));
}

py::tuple Step(PyTask& self, const py::object& action) {
  TaskEpisode& episode = *self.episode;
  if (!self.started) throw std::logic_error("step: no episode yet; call reset() first");
  if (episode.done()) {
    throw std::logic_error(fmt::format(
        "step: the episode ended at its horizon ({} steps); call reset() for the next one",
        self.task->horizon()));
  }
  DoubleArray array;
  const VecMap a = ActionView(action, array, self.task->actions().dim);
  const TaskStep outcome = episode.Step(a);
  // Every episode of a task ends at its horizon: a truncation, never a termination.
  return py::make_tuple(CopyToArray(episode.RawObservation()), outcome.reward, false,
                        episode.done(), StepInfo(episode, outcome.cost));
}

std::string ParamsText(const RawParams& params) {
  std::string text;
  for (const auto& [key, value] : params) text += fmt::format(" {}={}", key, value);
  return text;
}

// The C++ closed loop's environment over a task, with the estimator made from its name.
struct PyBeliefEnv {
  std::shared_ptr<const Task> task;  // BeliefEnv references it
  std::unique_ptr<BeliefEnv> env;
  std::string estimator;  // "" for the observation baseline
  bool started = false;
  bool done = false;
};

PyBeliefEnv MakeBeliefEnv(const PyTask& task, const std::optional<std::string>& estimator,
                          const py::kwargs& params) {
  PyBeliefEnv out;
  out.task = task.task;
  std::unique_ptr<Estimator> made;
  FeatureKind features = FeatureKind::kObservation;
  if (estimator) {
    const Registry& registry = BuiltinRegistry();
    made = registry.Create(*estimator, task.task->model(),
                           RawParamsFrom(params, "estimator " + *estimator));
    features = FeaturesFor(registry.Info(*estimator).belief_form);
    out.estimator = *estimator;
  } else if (!params.empty()) {
    throw InputError("BeliefEnv",
                     "parameters without an estimator (the observation baseline "
                     "takes none)");
  }
  out.env = std::make_unique<BeliefEnv>(*out.task, std::move(made), features);
  return out;
}

}  // namespace

void BindTasks(py::module_& module) {
  module.def("tasks", &TaskList,
             "Every closed-loop task as a dict: name, description, params (as in estimators()).");

  py::class_<PyTask>(module, "Task",
                     R"(A closed-loop task (make_task) as a Gymnasium-style environment.

reset(seed=None, options=None) -> (observation, info); step(action) -> (observation, reward,
terminated, truncated, info). The observation is what a policy without an estimator sees: the
raw observation [y, distractors] (raw_observation_dim entries; zeros when the step's observation
was blanked). info: t, y (the model's observation, obs_dim entries, NaN when blanked), observed,
state (the truth x_t), applied_input (u_t, the clipped action; zeros after reset), cost, target.
terminated is always False; truncated is True at the horizon, after which step raises.

Seeding: reset(seed=s) starts episode 0 of stream s, each later reset() without a seed the next
episode of the same stream; a first reset without a seed uses stream 0. options={"episode": k}
starts episode k of the current stream instead. An episode depends only on (task, seed, episode)
and the actions: the noise is drawn in full at reset.)")
      .def("reset", &Reset, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none())
      .def("step", &Step, py::arg("action"))
      .def_property_readonly(
          "model",
          [](const PyTask& self) {
            // Shares ownership of the task: the model lives inside it.
            return PyModel{std::shared_ptr<const SystemModel>(self.task, &self.task->model()),
                           "task " + self.task->name()};
          },
          "The task's system model (for make_estimator): the estimators know it exactly.")
      .def_property_readonly("name", [](const PyTask& self) { return self.task->name(); })
      .def_property_readonly("horizon", [](const PyTask& self) { return self.task->horizon(); })
      .def_property_readonly("state_dim", [](const PyTask& self) { return self.task->state_dim(); })
      .def_property_readonly(
          "obs_dim", [](const PyTask& self) { return self.task->obs_dim(); },
          "Entries of info['y'], the model's observation")
      .def_property_readonly(
          "raw_observation_dim",
          [](const PyTask& self) { return self.task->raw_observation_dim(); },
          "Entries of the observation reset and step return: y and the distractors")
      .def_property_readonly("action_dim",
                             [](const PyTask& self) { return self.task->actions().dim; })
      .def_property_readonly(
          "action_clip",
          [](const PyTask& self) {
            return std::string(self.task->actions().kind == ActionSpace::Kind::kBox ? "box"
                                                                                    : "norm-ball");
          },
          "How an action becomes the input: 'box' clamps each entry to [action_low, "
          "action_high], 'norm-ball' scales it to norm at most action_radius")
      .def_property_readonly(
          "action_radius",
          [](const PyTask& self) -> py::object {
            const ActionSpace& actions = self.task->actions();
            if (actions.kind == ActionSpace::Kind::kBox) return py::none();
            return py::float_(actions.radius);
          },
          "The norm-ball's radius (None for a box)")
      .def_property_readonly(
          "action_low",
          [](const PyTask& self) {
            const ActionSpace& actions = self.task->actions();
            return CopyToArray(Vec(actions.kind == ActionSpace::Kind::kBox
                                       ? Vec(-actions.half_widths)
                                       : Vec(Vec::Constant(actions.dim, -actions.radius))));
          },
          "The smallest input per entry (a box's bounds, or -radius)")
      .def_property_readonly(
          "action_high",
          [](const PyTask& self) {
            const ActionSpace& actions = self.task->actions();
            return CopyToArray(actions.kind == ActionSpace::Kind::kBox
                                   ? actions.half_widths
                                   : Vec(Vec::Constant(actions.dim, actions.radius)));
          },
          "The largest input per entry (a box's bounds, or radius)")
      .def_property_readonly(
          "t", [](const PyTask& self) { return self.started ? self.episode->t() : 0; },
          "Steps taken in the current episode")
      .def_property_readonly(
          "estimator_seed",
          [](const PyTask& self) -> py::object {
            if (!self.started) return py::none();
            return py::int_(ClosedLoopEstimatorSeed(*self.task, self.seed, self.current_episode));
          },
          "The seed the C++ closed loop gives a sampling estimator (pf) for the current "
          "episode (None before reset); BeliefWrapper passes it to set_seed")
      .def("__repr__", [](const PyTask& self) {
        return fmt::format("<beliefbench.Task {}{} noise={}{}>", self.task->name(),
                           ParamsText(self.params), self.noise, ParamsText(self.noise_params));
      });

  module.def("make_task", &MakePyTask, py::arg("name"), py::arg("noise") = "uniform",
             py::arg("noise_params") = py::none(),
             "A closed-loop task (tasks()) with its parameters as keywords, its process and "
             "observation noise drawn by the noise generator `noise` (as in a suite's task "
             "entry; noise_params: that generator's parameters).");

  py::class_<PyBeliefEnv>(module, "BeliefEnv", R"(The C++ closed loop's learning environment.

BeliefEnv(task, estimator, **params): the estimator (by name; None: the observation baseline)
runs inside C++ exactly as in the suites and the trainer: reset(seed=0, episode=0) and
step(action) -> (input, reward, cost, done) return the learned policy's input [features,
target - position]; `features` is its first feature_dim entries, the feature map of the
estimator's belief form. For checking a Python loop (BeliefWrapper) against the C++ one.)")
      .def(py::init(&MakeBeliefEnv), py::arg("task"), py::arg("estimator"))
      .def(
          "reset",
          [](PyBeliefEnv& self, const py::object& seed, const py::object& episode) {
            self.env->Reset(SeedNumber(seed, "reset: seed"),
                            static_cast<int>(WholeNumber(episode, 0, INT_MAX, "reset: episode")));
            self.started = true;
            self.done = false;
            return CopyToArray(self.env->input());
          },
          py::arg("seed") = 0, py::arg("episode") = 0)
      .def(
          "step",
          [](PyBeliefEnv& self, const py::object& action) {
            if (!self.started) throw std::logic_error("step: no episode yet; call reset() first");
            if (self.done) {
              throw std::logic_error(fmt::format(
                  "step: the episode ended at its horizon ({} steps); call reset() for the next "
                  "one",
                  self.task->horizon()));
            }
            DoubleArray array;
            const VecMap a = ActionView(action, array, self.task->actions().dim);
            const BeliefEnvStep outcome = self.env->Step(a);
            self.done = outcome.done;
            return py::make_tuple(CopyToArray(self.env->input()), outcome.reward, outcome.cost,
                                  outcome.done);
          },
          py::arg("action"))
      .def_property_readonly("input",
                             [](const PyBeliefEnv& self) { return CopyToArray(self.env->input()); })
      .def_property_readonly(
          "features",
          [](const PyBeliefEnv& self) {
            return CopyToArray(Vec(self.env->input().head(self.env->feature_dim())));
          })
      .def_property_readonly("feature_dim",
                             [](const PyBeliefEnv& self) { return self.env->feature_dim(); })
      .def_property_readonly("input_dim",
                             [](const PyBeliefEnv& self) { return self.env->input_dim(); })
      .def_property_readonly(
          "feature_kind",
          [](const PyBeliefEnv& self) { return std::string(ToString(self.env->features())); })
      .def_property_readonly("estimator", [](const PyBeliefEnv& self) -> py::object {
        if (self.estimator.empty()) return py::none();
        return py::str(self.estimator);
      });
}

}  // namespace bb::python
