#include "trajectory_arrays.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <limits>

#include "array_convert.h"
#include "bb/core/error.h"

namespace bb::python {

namespace py = pybind11;

namespace {

constexpr const char* kWhere = "data";

// `key` as a T x dim matrix (a 1-D array when dim is 1), transposed into dim x T columns.
// With `present` (the observations), a whole row of NaN is a missing row: present[t] = 0 and its
// column zero. Any other NaN, and every NaN without `present`, is an error.
Mat Columns(const py::dict& data, const char* key, Eigen::Index dim, const char* dim_name,
            Eigen::Index* steps, std::vector<std::uint8_t>* present) {
  const std::string name = fmt::format("{}: {}", kWhere, key);
  DoubleArray array = ArrayOf(data[key], name, "an array of numbers");
  if (array.ndim() == 1 && dim == 1) array = array.reshape({array.shape(0), py::ssize_t{1}});
  if (array.ndim() != 2 || array.shape(1) != dim) {
    throw InputError(
        name, fmt::format("expected a {} x {} array (the {} dimension is {}){}, got {}",
                          *steps >= 0 ? std::to_string(*steps) : std::string("T"), dim, dim_name,
                          dim, dim == 1 ? " or a 1-D array" : "", DescribeValue(array)));
  }
  const Eigen::Index rows = array.shape(0);
  if (*steps >= 0 && rows != *steps) {
    throw InputError(name,
                     fmt::format("expected {} rows (as the other arrays), got {}", *steps, rows));
  }
  if (rows == 0) throw InputError(name, "no rows (a trajectory has at least one step)");
  *steps = rows;
  Mat out(dim, rows);
  const auto view = array.unchecked<2>();
  if (present != nullptr) present->assign(static_cast<std::size_t>(rows), 1);
  for (py::ssize_t t = 0; t < rows; ++t) {
    int nan_count = 0;
    for (py::ssize_t i = 0; i < dim; ++i) {
      const double value = view(t, i);
      if (std::isnan(value) && present != nullptr) {
        ++nan_count;
      } else if (!std::isfinite(value)) {
        throw InputError(fmt::format("{}[{}][{}]", name, t, i),
                         fmt::format("not a finite number ({})", value));
      }
      out(i, t) = value;
    }
    if (nan_count > 0 && nan_count < dim) {
      throw InputError(fmt::format("{}[{}]", name, t),
                       fmt::format("{} of {} entries are NaN: a missing observation is a whole "
                                   "row of NaN",
                                   nan_count, dim));
    }
    if (nan_count == dim && dim > 0) {
      (*present)[static_cast<std::size_t>(t)] = 0;
      out.col(t).setZero();
    }
  }
  return out;
}

}  // namespace

Trajectory TrajectoryFromArrays(const py::dict& data, const SystemModel& model) {
  for (const auto& [key, value] : data) {
    const std::string name = py::str(key).cast<std::string>();
    if (name != "t" && name != "u" && name != "y" && name != "x") {
      throw InputError(kWhere, fmt::format("unknown key '{}' (valid: t, u, y, x)", name));
    }
  }
  if (!data.contains("y")) throw InputError(kWhere, "missing key 'y' (the observations)");
  Trajectory trajectory;
  Eigen::Index steps = -1;
  trajectory.observations =
      Columns(data, "y", model.obs_dim(), "observation", &steps, &trajectory.observed);
  if (data.contains("u")) {
    trajectory.inputs = Columns(data, "u", model.input_dim(), "input", &steps, nullptr);
  } else if (model.input_dim() > 0) {
    throw InputError(kWhere,
                     fmt::format("missing key 'u' (the model has {} inputs)", model.input_dim()));
  } else {
    trajectory.inputs = Mat(0, steps);
  }
  if (data.contains("x")) {
    trajectory.states = Columns(data, "x", model.state_dim(), "state", &steps, nullptr);
  }
  trajectory.times.resize(static_cast<std::size_t>(steps));
  if (data.contains("t")) {
    const Mat t = Columns(data, "t", 1, "time", &steps, nullptr);
    for (Eigen::Index i = 0; i < steps; ++i) {
      if (i > 0 && !(t(0, i) > t(0, i - 1))) {
        throw InputError(
            fmt::format("{}: t[{}]", kWhere, i),
            fmt::format("{} does not increase (t[{}] is {})", t(0, i), i - 1, t(0, i - 1)));
      }
      trajectory.times[static_cast<std::size_t>(i)] = t(0, i);
    }
  } else {
    for (Eigen::Index i = 0; i < steps; ++i) {
      trajectory.times[static_cast<std::size_t>(i)] = static_cast<double>(i);
    }
  }
  return trajectory;
}

py::dict TrajectoryToArrays(const Trajectory& trajectory) {
  const int steps = trajectory.steps();
  py::dict out;
  py::array_t<double> t(steps);
  std::copy(trajectory.times.begin(), trajectory.times.end(), t.mutable_data());
  out["t"] = t;
  out["u"] = CopyToArray(Mat(trajectory.inputs.transpose()));
  Mat y = trajectory.observations.transpose();
  for (int i = 0; i < steps; ++i) {
    if (trajectory.observed[static_cast<std::size_t>(i)] == 0) {
      y.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  out["y"] = CopyToArray(y);
  if (trajectory.has_truth()) out["x"] = CopyToArray(Mat(trajectory.states.transpose()));
  return out;
}

}  // namespace bb::python
