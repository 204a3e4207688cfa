// Model(A, C, B=None, process_noise=..., observation_noise=..., initial_set=...),
// Model.from_file(path), Model.from_scenario(name, **params).
#include "model_binding.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "array_convert.h"
#include "bb/envs/model_file.h"
#include "bb/envs/scenario.h"
#include "bindings.h"
#include "python_args.h"
#include "python_yaml.h"

namespace bb::python {

namespace py = pybind11;

namespace {

// Where messages about a model given as arrays point: the constructor's keyword arguments carry
// the names of the file's keys.
constexpr const char* kModelWhere = "Model";

PyModel FromArrays(const py::object& a, const py::object& c, const py::object& b,
                   const py::object& process_noise, const py::object& observation_noise,
                   const py::object& initial_set) {
  py::dict document;
  const auto put = [&](const char* key, const py::object& value) {
    if (!value.is_none()) document[key] = value;
  };
  put("A", a);
  put("B", b);
  put("C", c);
  put("process_noise", process_noise);
  put("observation_noise", observation_noise);
  put("initial_set", initial_set);
  const YAML::Node root = ToYamlNode(document, kModelWhere);
  return {std::make_shared<const SystemModel>(ModelFromNode(root, kModelWhere)), "Model(...)"};
}

py::dict NoiseDict(const NoiseBound& bound) {
  py::dict out;
  if (bound.is_box()) {
    out["box"] = CopyToArray(bound.half_widths());
  } else {
    out["ellipsoid"] = CopyToArray(bound.ellipsoid_shape());
  }
  return out;
}

}  // namespace

RawParams RawParamsFrom(const py::kwargs& params, const std::string& where) {
  RawParams raw;
  for (const auto& [name, value] : params) {
    const std::string key = name.cast<std::string>();
    raw[key] = ParamText(value, fmt::format("{}: {}", where, key));
  }
  return raw;
}

void BindModel(py::module_& module) {
  py::class_<PyModel>(module, "Model", R"(A UBB system model: x+ = f(x, u) + w, y = h(x) + v.

Model(A, C, B=None, process_noise=..., observation_noise=..., initial_set=...) builds a linear
model from matrices; each bound is {"box": half_widths} or {"ellipsoid": shape}, the initial set
{"center": c, "shape": P} or {"center": c, "box": half_widths}, exactly as in a model file. Bad
input raises ValueError with the message the model file reader gives.)")
      .def(py::init(&FromArrays), py::arg("A"), py::arg("C"), py::kw_only(),
           py::arg("B") = py::none(), py::arg("process_noise") = py::none(),
           py::arg("observation_noise") = py::none(), py::arg("initial_set") = py::none())
      .def_static(
          "from_file",
          [](const py::object& path_argument) {
            const std::string path = PathText(path_argument, "Model.from_file: path");
            return PyModel{std::make_shared<const SystemModel>(ReadModelFile(path)), path};
          },
          py::arg("path"), "A model file (YAML, docs/file-formats.md).")
      .def_static(
          "from_scenario",
          [](const std::string& name, const py::kwargs& params) {
            const std::unique_ptr<Scenario> scenario =
                MakeScenario(name, RawParamsFrom(params, "scenario " + name), "scenario");
            return PyModel{std::make_shared<const SystemModel>(scenario->model()),
                           "scenario " + name};
          },
          py::arg("name"), "The model of a built-in scenario (linear or not), with its parameters.")
      .def_property_readonly("state_dim", [](const PyModel& m) { return m.model->state_dim(); })
      .def_property_readonly("input_dim", [](const PyModel& m) { return m.model->input_dim(); })
      .def_property_readonly("obs_dim", [](const PyModel& m) { return m.model->obs_dim(); })
      .def_property_readonly("is_linear", [](const PyModel& m) { return m.model->is_linear(); })
      .def_property_readonly(
          "A", [](const PyModel& m) { return CopyToArray(m.model->linear.A); },
          "A (for a nonlinear model: the Jacobian at the nominal point)")
      .def_property_readonly("B", [](const PyModel& m) { return CopyToArray(m.model->linear.B); })
      .def_property_readonly("C", [](const PyModel& m) { return CopyToArray(m.model->linear.C); })
      .def_property_readonly("process_noise",
                             [](const PyModel& m) { return NoiseDict(m.model->process_noise()); })
      .def_property_readonly(
          "observation_noise",
          [](const PyModel& m) { return NoiseDict(m.model->observation_noise()); })
      .def_property_readonly("initial_set",
                             [](const PyModel& m) {
                               py::dict out;
                               out["center"] = CopyToArray(m.model->initial_set().center());
                               out["shape"] = CopyToArray(m.model->initial_set().shape());
                               return out;
                             })
      .def("__repr__", [](const PyModel& m) {
        return fmt::format("<beliefbench.Model {}: n={} m={} p={}{}>", m.source,
                           m.model->state_dim(), m.model->input_dim(), m.model->obs_dim(),
                           m.model->is_linear() ? "" : " nonlinear");
      });
}

}  // namespace bb::python
