// numpy arrays in and out. In: float64 views of the caller's array where its layout allows
// (pybind11 copies only when it must convert), checked for shape and finiteness with one-line
// ValueErrors that name the argument. Out: copies into new arrays, or read-only views of C++
// storage kept alive by an owner.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "bb/core/linalg.h"

namespace bb::python {

using DoubleArray = pybind11::array_t<double, pybind11::array::forcecast>;
using VecMap = Eigen::Map<const Vec, 0, Eigen::InnerStride<>>;

// `value` as a float64 array (a view when it already is one; numpy converts lists, tuples and
// other numbers). ValueError "<name>: expected <expected>, got <what value is>" when numpy cannot.
DoubleArray ArrayOf(const pybind11::handle& value, const std::string& name,
                    const std::string& expected);

// A vector of `size` entries (any size when size < 0) from a 1-D array (or a scalar when size is
// 1), every entry finite. The map aliases `array`, which the caller keeps alive.
VecMap VectorView(const DoubleArray& array, const std::string& name, Eigen::Index size);

// A copy of a 2-D array (rows x cols, either < 0: any), every entry finite.
Mat MatrixFrom(const pybind11::handle& value, const std::string& name, Eigen::Index rows,
               Eigen::Index cols);

// A new 1-D or 2-D array holding a copy.
pybind11::array_t<double> CopyToArray(const Vec& vector);
pybind11::array_t<double> CopyToArray(const Mat& matrix);

// Read-only views of `vector` / `matrix` storage (column-major: strides follow), alive as long as
// `owner` (the Python object that owns the storage) is.
pybind11::array_t<double> ViewOf(const Vec& vector, const pybind11::handle& owner);
pybind11::array_t<double> ViewOf(const Mat& matrix, const pybind11::handle& owner);

// "float64 array of shape (2, 3)" / "list" / "str": how a bad argument is described.
std::string DescribeValue(const pybind11::handle& value);

}  // namespace bb::python
