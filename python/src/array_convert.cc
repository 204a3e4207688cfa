#include "array_convert.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "bb/core/error.h"

namespace bb::python {

namespace py = pybind11;

namespace {

std::string ShapeText(const py::array& array) {
  std::vector<py::ssize_t> shape(array.shape(), array.shape() + array.ndim());
  if (shape.size() == 1) return fmt::format("({},)", shape[0]);
  return fmt::format("({})", fmt::join(shape, ", "));
}

void CheckFinite(const double* data, Eigen::Index count, Eigen::Index stride,
                 const std::string& name) {
  for (Eigen::Index i = 0; i < count; ++i) {
    const double value = data[i * stride];
    if (!std::isfinite(value)) {
      throw InputError(name, fmt::format("entry {} is not a finite number ({})", i, value));
    }
  }
}

void MarkReadOnly(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace

std::string DescribeValue(const py::handle& value) {
  if (py::isinstance<py::array>(value)) {
    const py::array array = py::reinterpret_borrow<py::array>(value);
    return fmt::format("{} array of shape {}", py::str(array.dtype()).cast<std::string>(),
                       ShapeText(array));
  }
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

DoubleArray ArrayOf(const py::handle& value, const std::string& name, const std::string& expected) {
  // ensure() returns a null array (the Python error cleared) when numpy cannot convert.
  DoubleArray array = DoubleArray::ensure(value);
  if (!array) {
    throw InputError(name, fmt::format("expected {}, got {}", expected, DescribeValue(value)));
  }
  return array;
}

VecMap VectorView(const DoubleArray& array, const std::string& name, Eigen::Index size) {
  if (array.ndim() > 1) {
    throw InputError(
        name, fmt::format("expected a vector (a 1-D array), got shape {}", ShapeText(array)));
  }
  const Eigen::Index count = array.ndim() == 0 ? 1 : array.shape(0);
  if (array.ndim() == 0 && size != 1) {
    throw InputError(name, "expected a vector (a 1-D array), got a scalar");
  }
  if (size >= 0 && count != size) {
    throw InputError(name, fmt::format("expected {} entries, got {}", size, count));
  }
  const Eigen::Index stride = array.ndim() == 0 ? 1
                                                : static_cast<Eigen::Index>(array.strides(0)) /
                                                      static_cast<Eigen::Index>(sizeof(double));
  CheckFinite(array.data(), count, stride, name);
  return VecMap(array.data(), count, Eigen::InnerStride<>(stride));
}

Mat MatrixFrom(const py::handle& value, const std::string& name, Eigen::Index rows,
               Eigen::Index cols) {
  const DoubleArray array = ArrayOf(value, name, "a matrix of numbers");
  if (array.ndim() != 2) {
    throw InputError(
        name, fmt::format("expected a matrix (a 2-D array), got shape {}", ShapeText(array)));
  }
  if ((rows >= 0 && array.shape(0) != rows) || (cols >= 0 && array.shape(1) != cols)) {
    throw InputError(name, fmt::format("expected shape ({}, {}), got {}",
                                       rows >= 0 ? std::to_string(rows) : "any",
                                       cols >= 0 ? std::to_string(cols) : "any", ShapeText(array)));
  }
  Mat out(array.shape(0), array.shape(1));
  const auto view = array.unchecked<2>();
  for (py::ssize_t i = 0; i < view.shape(0); ++i) {
    for (py::ssize_t j = 0; j < view.shape(1); ++j) {
      if (!std::isfinite(view(i, j))) {
        throw InputError(
            name, fmt::format("entry [{}, {}] is not a finite number ({})", i, j, view(i, j)));
      }
      out(i, j) = view(i, j);
    }
  }
  return out;
}

py::array_t<double> CopyToArray(const Vec& vector) {
  py::array_t<double> out(vector.size());
  std::copy(vector.data(), vector.data() + vector.size(), out.mutable_data());
  return out;
}

py::array_t<double> CopyToArray(const Mat& matrix) {
  py::array_t<double> out({matrix.rows(), matrix.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) view(i, j) = matrix(i, j);
  }
  return out;
}

py::array_t<double> ViewOf(const Vec& vector, const py::handle& owner) {
  py::array_t<double> out({vector.size()}, {static_cast<py::ssize_t>(sizeof(double))},
                          vector.data(), owner);
  MarkReadOnly(out);
  return out;
}

py::array_t<double> ViewOf(const Mat& matrix, const py::handle& owner) {
  const auto element = static_cast<py::ssize_t>(sizeof(double));
  // Eigen stores column-major: entry (i, j) at i + j * rows.
  py::array_t<double> out({matrix.rows(), matrix.cols()}, {element, element * matrix.rows()},
                          matrix.data(), owner);
  MarkReadOnly(out);
  return out;
}

}  // namespace bb::python
