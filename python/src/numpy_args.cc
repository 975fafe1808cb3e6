#include "numpy_args.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace concord::python {
namespace {

std::string ShapeText(const py::array& a) {
  if (a.ndim() == 0) return "a scalar";
  std::string s;
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    if (k > 0) s += "×";
    s += std::to_string(a.shape(k));
  }
  return std::to_string(a.ndim()) + "-D array of shape " + s;
}

std::string FormatDouble(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

// numpy.asarray(obj) with its dtype converted exactly to float64 (rules in numpy_args.h).
py::array AsFloat64(py::handle obj, const std::string& name, bool* converted = nullptr) {
  if (converted != nullptr) *converted = true;
  if (obj.is_none()) throw ArgTypeError(name + " must be an array of real numbers, got None");
  py::module_ np = py::module_::import("numpy");
  py::array a;
  try {
    a = np.attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    // numpy refuses ragged nested lists with ValueError.
    const bool value = e.matches(PyExc_ValueError);
    const std::string why = std::string(py::str(e.value()));
    if (value) throw ArgValueError(name + " must be a rectangular array of real numbers (" + why + ")");
    throw ArgTypeError(name + " must be an array of real numbers (" + why + ")");
  }
  const py::dtype dt = a.dtype();
  const char kind = dt.kind();
  const py::ssize_t size = dt.itemsize();
  const std::string dtype_name = py::str(static_cast<const py::handle&>(dt)).cast<std::string>();
  if (kind == 'f' && size == 8) {
    if (converted != nullptr) *converted = false;
    return a;
  }
  if ((kind == 'f' && size < 8) || ((kind == 'i' || kind == 'u') && size <= 4))
    return a.attr("astype")(np.attr("float64"));
  if (kind == 'f' || kind == 'i' || kind == 'u') {  // int64, uint64, longdouble: exact only if every value round-trips
    py::array converted = a.attr("astype")(np.attr("float64"));
    const bool exact =
        np.attr("array_equal")(converted.attr("astype")(dt), a, py::arg("equal_nan") = kind == 'f').cast<bool>();
    if (!exact)
      throw ArgTypeError(
          name + " has dtype " + dtype_name +
          " with values that do not convert exactly to float64 (convert it yourself if rounding is meant)");
    return converted;
  }
  std::string what = "dtype " + dtype_name;
  if (kind == 'c') what += " (complex; Concord's matrices are real)";
  if (kind == 'b') what += " (booleans are not numbers here)";
  throw ArgTypeError(name + " must hold real numbers that convert exactly to float64, got " + what);
}

void CheckFinite(const double* data, Eigen::Index rows, Eigen::Index cols, Eigen::Index outer, const std::string& name,
                 bool vector) {
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double x = data[i + j * outer];
      if (std::isfinite(x)) continue;
      const std::string at =
          vector ? "[" + std::to_string(i) + "]" : "[" + std::to_string(i) + ", " + std::to_string(j) + "]";
      throw ArgValueError(name + " must be finite (no NaN or Inf), got " + FormatDouble(x) + " at " + at);
    }
  }
}

bool Native(const py::array& a) { return a.dtype().attr("isnative").cast<bool>(); }

}  // namespace

MatrixArg::MatrixArg(py::handle obj, const std::string& name, long rows, long cols) {
  bool converted = true;
  py::array a = AsFloat64(obj, name, &converted);
  if (a.ndim() == 0) a = a.attr("reshape")(1, 1);
  if (a.ndim() != 2) throw ArgValueError(name + " must be a 2-D array (a matrix), got a " + ShapeText(a));
  const long r = static_cast<long>(a.shape(0)), c = static_cast<long>(a.shape(1));
  if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols)) {
    const std::string want_r = rows >= 0 ? std::to_string(rows) : "any";
    const std::string want_c = cols >= 0 ? std::to_string(cols) : "any";
    throw ArgValueError(name + " must be " + want_r + "×" + want_c + ", got " + std::to_string(r) + "×" +
                        std::to_string(c));
  }
  // In place when Eigen can read it as column-major with an outer stride.
  const py::ssize_t s0 = a.strides(0), s1 = a.strides(1);
  const bool aligned = reinterpret_cast<std::uintptr_t>(a.data()) % alignof(double) == 0;
  const bool column_major = (s0 == 8 || r <= 1) && s1 > 0 && s1 % 8 == 0 && (s1 / 8 >= r || c <= 1);
  mapped_ = !converted && aligned && column_major && Native(a) && r > 0 && c > 0;
  if (!mapped_) {  // one copy, column-major, native float64 (also from a byte-swapped one)
    py::module_ np = py::module_::import("numpy");
    a = np.attr("asfortranarray")(a, py::arg("dtype") = np.attr("float64"));
  }
  keep_ = a;
  const Eigen::Index outer = mapped_ ? (c <= 1 ? std::max<long>(r, 1) : s1 / 8) : std::max<long>(r, 1);
  const double* data = static_cast<const double*>(a.data());
  data_ = data;
  rows_ = r;
  cols_ = c;
  outer_ = outer;
  CheckFinite(data, r, c, outer, name, false);
}

Eigen::VectorXd VectorArg(py::handle obj, const std::string& name, long size) {
  py::array a = AsFloat64(obj, name);
  if (a.ndim() == 0) a = a.attr("reshape")(1);
  if (a.ndim() != 1) throw ArgValueError(name + " must be a 1-D array (a vector), got a " + ShapeText(a));
  const long n = static_cast<long>(a.shape(0));
  if (size >= 0 && n != size)
    throw ArgValueError(name + " must have " + std::to_string(size) + " entries, got " + std::to_string(n));
  auto v = py::array_t<double, py::array::forcecast>::ensure(a).unchecked<1>();
  Eigen::VectorXd out(n);
  for (long i = 0; i < n; ++i) out[i] = v(i);
  CheckFinite(out.data(), n, 1, std::max<long>(n, 1), name, true);
  return out;
}

std::vector<Eigen::Vector2d> PlanarArg(py::handle obj, const std::string& name, long n, long rows) {
  py::array a = AsFloat64(obj, name);
  if (a.ndim() != 2 || a.shape(0) != rows || (n >= 0 && a.shape(1) != n)) {
    const std::string want = std::to_string(rows) + "×" + (n >= 0 ? std::to_string(n) : std::string("N"));
    throw ArgValueError(name + " must be a " + want + " array (one column per agent), got a " + ShapeText(a));
  }
  auto v = py::array_t<double, py::array::forcecast>::ensure(a).unchecked<2>();
  const long cols = static_cast<long>(a.shape(1));
  std::vector<Eigen::Vector2d> out(cols);
  for (long j = 0; j < cols; ++j) {
    for (long i = 0; i < 2; ++i) {
      const double x = v(i, j);
      if (!std::isfinite(x))
        throw ArgValueError(name + " must be finite (no NaN or Inf), got " + FormatDouble(x) + " at [" +
                            std::to_string(i) + ", " + std::to_string(j) + "]");
      out[j][i] = x;
    }
  }
  return out;
}

double ScalarArg(py::handle obj, const std::string& name, bool positive, bool non_negative) {
  py::array a = AsFloat64(obj, name);
  if (a.ndim() != 0) throw ArgValueError(name + " must be a number, got a " + ShapeText(a));
  const double x = py::array_t<double, py::array::forcecast>::ensure(a).at();
  if (!std::isfinite(x)) throw ArgValueError(name + " must be finite (no NaN or Inf), got " + FormatDouble(x));
  if (positive && !(x > 0.0)) throw ArgValueError(name + " must be > 0, got " + FormatDouble(x));
  if (non_negative && !(x >= 0.0)) throw ArgValueError(name + " must be ≥ 0, got " + FormatDouble(x));
  return x;
}

py::array_t<double> ToNumpy(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  py::array_t<double> out({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) w(i, j) = M(i, j);
  return out;
}

py::array_t<double> ToNumpyVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto w = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return out;
}

py::array_t<double> ToNumpyPlanar(const std::vector<Eigen::Vector2d>& points, long rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(points.size())});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t j = 0; j < points.size(); ++j)
    for (long i = 0; i < rows; ++i) w(i, j) = points[j][i];
  return out;
}

}  // namespace concord::python
