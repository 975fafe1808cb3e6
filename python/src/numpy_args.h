#pragma once
// Arguments from Python to Eigen, checked once at the door (docs/python.md,
// "Arrays"):
//
//  * anything numpy.asarray accepts (arrays, nested lists, scalars) whose
//    dtype converts exactly to float64: float64 as is; float16/float32 and
//    integers up to 32 bits always; int64/uint64/longdouble when every value
//    round-trips; otherwise (complex, bool, object, strings, a value that
//    would be rounded) TypeError naming the argument and the dtype;
//  * the number of dimensions and the sizes the call needs, and finite
//    entries: ValueError naming the argument and the rule
//    ("A must be 4×4, got 4×3"; "Q must be finite (no NaN or Inf), got nan at [1, 0]").
//
// A float64 array whose layout Eigen can use in place (column-major, i.e.
// Fortran order, aligned, native byte order) is mapped without a copy; any
// other is copied once. The Python object is kept alive by the argument.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace concord::python {

namespace py = pybind11;

// Thrown as TypeError / ValueError (registered in module.cc).
struct ArgTypeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct ArgValueError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MatrixArg {
 public:
  // `rows`/`cols` < 0: any. A 0-d value is a 1×1 matrix; a 1-D array is
  // refused (the call needs a matrix).
  MatrixArg(py::handle obj, const std::string& name, long rows = -1, long cols = -1);
  Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> ref() const {
    return Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(data_, rows_, cols_,
                                                                      Eigen::OuterStride<>(outer_));
  }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  bool mapped() const { return mapped_; }  // true when no copy was made

 private:
  py::object keep_;
  const double* data_ = nullptr;
  Eigen::Index rows_ = 0, cols_ = 0, outer_ = 1;
  bool mapped_ = false;
};

// A vector (1-D; a 0-d value has length 1). size < 0: any.
Eigen::VectorXd VectorArg(py::handle obj, const std::string& name, long size = -1);

// A 2×N array of planar points or vectors (N ≥ 0; n < 0: any N) as N columns.
std::vector<Eigen::Vector2d> PlanarArg(py::handle obj, const std::string& name, long n = -1, long rows = 2);

// A finite real number (Python int/float or a 0-d array); TypeError for
// other types, ValueError when not finite or the rule `positive` fails.
double ScalarArg(py::handle obj, const std::string& name, bool positive = false, bool non_negative = false);

// Eigen → a new numpy array (a copy the caller owns).
py::array_t<double> ToNumpy(const Eigen::Ref<const Eigen::MatrixXd>& M);
py::array_t<double> ToNumpyVector(const Eigen::Ref<const Eigen::VectorXd>& v);
py::array_t<double> ToNumpyPlanar(const std::vector<Eigen::Vector2d>& points, long rows = 2);

}  // namespace concord::python
