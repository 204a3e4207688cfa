// estimators(), make_estimator(name, model, **params), load_plugin(path) and the Estimator object:
// the C++ Estimator's calls one to one (reset, update, update_missing, predict), the common pair
// step(y, u), and its belief as read-only numpy views of the C++ storage.
#include "estimator_binding.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>

#include "array_convert.h"
#include "bb/core/containment.h"
#include "bb/core/error.h"
#include "bb/policies/features.h"
#include "bb/policies/registry.h"
#include "bb/suites/plugin_loader.h"
#include "bindings.h"
#include "param_dict.h"
#include "python_args.h"

namespace bb::python {

namespace py = pybind11;

namespace {

py::list EstimatorList() {
  py::list out;
  const Registry& registry = BuiltinRegistry();
  for (const std::string& name : registry.names()) {
    const EstimatorInfo& info = registry.Info(name);
    py::dict entry;
    entry["name"] = info.name;
    entry["description"] = info.description;
    entry["guarantee"] = std::string(ToString(info.guarantee));
    entry["belief_form"] = std::string(ToString(info.belief_form));
    entry["accepts_nonlinear"] = info.accepts_nonlinear;
    entry["params"] = ParamList(info.params);
    out.append(entry);
  }
  return out;
}

// A missing observation in the data-array convention: a 1-D array whose entries are all NaN.
bool AllNan(const DoubleArray& y) {
  if (y.ndim() > 1 || y.size() == 0) return false;
  const double* data = y.data();
  for (py::ssize_t i = 0; i < y.size(); ++i) {
    if (!std::isnan(data[i])) return false;
  }
  return true;
}

StepStatus Update(PyEstimator& self, const DoubleArray& y) {
  const VecMap view = VectorView(y, "update: y", self.estimator->obs_dim());
  return self.estimator->Update(view);
}

StepStatus Predict(PyEstimator& self, const py::object& u) {
  Estimator& estimator = *self.estimator;
  if (u.is_none()) {
    if (estimator.input_dim() != 0) {
      throw InputError("predict: u",
                       fmt::format("expected {} entries, got None", estimator.input_dim()));
    }
    return estimator.Predict(Vec());
  }
  const DoubleArray array = ArrayOf(u, "predict: u", "a vector");
  return estimator.Predict(VectorView(array, "predict: u", estimator.input_dim()));
}

std::string StatusText(StepStatus status) { return std::string(ToString(status)); }

// The belief of an estimator as a Python object of views (see the class's docs).
struct PyBelief {
  py::array_t<double> center, shape;
  py::object mean, covariance;  // None without moments
  std::string guarantee;
  double level = 1;
};

PyBelief BeliefOf(const py::object& owner) {
  const Belief& belief = owner.cast<PyEstimator&>().estimator->belief();
  PyBelief out;
  out.center = ViewOf(belief.set.center(), owner);
  out.shape = ViewOf(belief.set.shape(), owner);
  out.mean = belief.has_moments ? py::object(ViewOf(belief.mean, owner)) : py::none();
  out.covariance = belief.has_moments ? py::object(ViewOf(belief.covariance, owner)) : py::none();
  out.guarantee = std::string(ToString(belief.guarantee));
  out.level = belief.level;
  return out;
}

}  // namespace

PyEstimator MakeEstimator(const std::string& name, const PyModel& model, const RawParams& params) {
  PyEstimator out;
  out.model = model.model;
  out.info = &BuiltinRegistry().Info(name);
  out.estimator = BuiltinRegistry().Create(name, *out.model, params);
  out.params = params;
  out.estimator->Reset(out.model->initial_set());
  return out;
}

void BindEstimators(py::module_& module) {
  module.def("estimators", &EstimatorList,
             "Every registered estimator (built-in and from loaded plugins) as a dict: name, "
             "description, guarantee, belief_form, accepts_nonlinear, params (name, type, "
             "default, min, max or choices, help).");
  module.def(
      "load_plugin",
      [](const py::object& path_argument) {
        const std::string path = PathText(path_argument, "load_plugin: path");
        LoadPlugin(path, PluginHostRegistry(), PluginHostPolicyRegistry(),
                   fmt::format("load_plugin {}", path));
      },
      py::arg("path"),
      "Loads a plugin library (docs/plugins.md); its estimators join estimators() and "
      "make_estimator.");

  py::class_<PyBelief>(module, "Belief", R"(An estimator's belief about x_t.

center, shape: the set E(c, P) = {c + P^(1/2) z : |z| <= 1}; mean, covariance: the distribution's
moments for kf, ekf, ukf and pf (None otherwise); guarantee: "guaranteed" or "confidence" at
`level`. The arrays are read-only views of the estimator's storage, without a copy: they change
with its next call (np.array(b.center) keeps a value).)")
      .def_readonly("center", &PyBelief::center)
      .def_readonly("shape", &PyBelief::shape)
      .def_readonly("mean", &PyBelief::mean)
      .def_readonly("covariance", &PyBelief::covariance)
      .def_readonly("guarantee", &PyBelief::guarantee)
      .def_readonly("level", &PyBelief::level);

  py::class_<PyEstimator>(module, "Estimator", R"(A belief-state estimator (make_estimator).

A step at time t is update(y_t) (update_missing() without an observation) followed by
predict(u_t); step(y, u) does both. After update the belief is the set for x_t given y_0..y_t,
after predict the set for x_{t+1}. A new estimator starts from the model's initial set.)")
      .def(
          "reset",
          [](PyEstimator& self, const py::object& center, const py::object& shape) {
            if (center.is_none() != shape.is_none()) {
              throw InputError("reset",
                               "give both center and shape, or neither (the model's "
                               "initial set)");
            }
            if (center.is_none()) {
              self.estimator->Reset(self.model->initial_set());
              return;
            }
            const int n = self.estimator->state_dim();
            const DoubleArray c = ArrayOf(center, "reset: center", "a vector");
            const Vec c_vec = VectorView(c, "reset: center", n);
            Mat p = MatrixFrom(shape, "reset: shape", n, n);
            const Ellipsoid set =
                InputErrorAt("reset", [&] { return Ellipsoid(c_vec, std::move(p)); });
            self.estimator->Reset(set);
          },
          py::arg("center") = py::none(), py::arg("shape") = py::none(),
          "Starts again from E(center, shape), or from the model's initial set.")
      .def(
          "set_seed", [](PyEstimator& self, std::uint64_t seed) { self.estimator->SetSeed(seed); },
          py::arg("seed"), "Seeds a sampling estimator's own stream (pf); call before reset.")
      .def(
          "update",
          [](PyEstimator& self, const DoubleArray& y) { return StatusText(Update(self, y)); },
          py::arg("y"),
          "Conditions the belief on y_t (obs_dim finite entries); returns the status.")
      .def(
          "update_missing",
          [](PyEstimator& self) { return StatusText(self.estimator->UpdateMissing()); },
          "No observation at this step: the belief stays as predicted.")
      .def(
          "predict",
          [](PyEstimator& self, const py::object& u) { return StatusText(Predict(self, u)); },
          py::arg("u") = py::none(),
          "Propagates the belief through the dynamics with the input u_t (None: no input).")
      .def(
          "step",
          [](PyEstimator& self, const py::object& y, const py::object& u) {
            StepStatus status = StepStatus::kOk;
            if (y.is_none()) {
              status = self.estimator->UpdateMissing();
            } else {
              // Converted once: the missing-row test and the update read the same array.
              const DoubleArray array = ArrayOf(y, "update: y", "a vector");
              status = AllNan(array) ? self.estimator->UpdateMissing() : Update(self, array);
            }
            return StatusText(Worst(status, Predict(self, u)));
          },
          py::arg("y"), py::arg("u") = py::none(),
          "update(y) (update_missing() when y is None or all NaN), then predict(u); returns the "
          "worse of the two statuses.")
      .def_property_readonly("belief", &BeliefOf)
      .def_property_readonly(
          "center",
          [](const py::object& self) {
            return ViewOf(self.cast<PyEstimator&>().estimator->belief().set.center(), self);
          },
          "belief.center, a read-only view")
      .def_property_readonly(
          "shape",
          [](const py::object& self) {
            return ViewOf(self.cast<PyEstimator&>().estimator->belief().set.shape(), self);
          },
          "belief.shape, a read-only view")
      .def_property_readonly(
          "status", [](const PyEstimator& self) { return StatusText(self.estimator->status()); },
          "The status of the last call: ok, inconsistent, degenerate, solver-failed.")
      .def(
          "contains",
          [](const PyEstimator& self, const DoubleArray& x) {
            const Vec point = VectorView(x, "contains: x", self.estimator->state_dim());
            const ContainmentCheck check = CheckContainment(self.estimator->belief().set, point);
            return std::string(ToString(check.verdict));
          },
          py::arg("x"),
          "The containment verdict for the point x: contained, missed or unresolved (the "
          "verdict of every beliefbench report, with its tolerances).")
      .def(
          "distance",
          [](const PyEstimator& self, const DoubleArray& x) {
            const Vec point = VectorView(x, "distance: x", self.estimator->state_dim());
            return self.estimator->belief().set.NormalizedDistance(point);
          },
          py::arg("x"), "(x - c)^T P^+ (x - c): 1 on the boundary of the set.")
      .def(
          "features",
          [](const PyEstimator& self, const std::optional<std::string>& kind) {
            const Estimator& estimator = *self.estimator;
            const FeatureKind feature_kind =
                kind ? FeatureKindFromString(*kind) : FeaturesFor(self.info->belief_form);
            const FeatureMap map(feature_kind, estimator.state_dim(), estimator.obs_dim());
            map.CheckSource(true, estimator.belief().has_moments);
            if (!map.reads_belief()) {
              throw InputError("features", "observation is not a feature of a belief");
            }
            py::array_t<double> out(map.dim());
            Eigen::Map<Vec> view(out.mutable_data(), map.dim());
            map.Write(&estimator.belief(), nullptr, view);
            return out;
          },
          py::arg("kind") = py::none(),
          "The belief's feature vector (a new array): set [c, sqrt(diag P)], gaussian [mean, "
          "sqrt(diag Sigma)], particle [mean, std]; default: the map for the estimator's "
          "belief form, as a policy reads it.")
      .def_property_readonly("name", [](const PyEstimator& self) { return self.info->name; })
      .def_property_readonly("params", [](const PyEstimator& self) { return self.params; })
      .def_property_readonly(
          "guarantee",
          [](const PyEstimator& self) { return std::string(ToString(self.info->guarantee)); })
      .def_property_readonly("state_dim",
                             [](const PyEstimator& self) { return self.estimator->state_dim(); })
      .def_property_readonly("input_dim",
                             [](const PyEstimator& self) { return self.estimator->input_dim(); })
      .def_property_readonly("obs_dim",
                             [](const PyEstimator& self) { return self.estimator->obs_dim(); })
      .def("__repr__", [](const PyEstimator& self) {
        std::vector<std::string> params;
        for (const auto& [key, value] : self.params) {
          params.push_back(fmt::format("{}={}", key, value));
        }
        return fmt::format("<beliefbench.Estimator {}{}{}>", self.info->name,
                           params.empty() ? "" : " ", fmt::join(params, " "));
      });

  module.def(
      "make_estimator",
      [](const std::string& name, const PyModel& model, const py::kwargs& params) {
        return MakeEstimator(name, model, RawParamsFrom(params, "estimator " + name));
      },
      py::arg("name"), py::arg("model"),
      "A registered estimator for the model, with its parameters as keywords "
      "(make_estimator('kf', model, confidence=0.999)); it starts from the model's initial set.");
}

}  // namespace bb::python
