#pragma once
// One value of a MAT file (MATLAB, Octave, scipy.io.loadmat), as a tree the
// writer (mat_file.h) turns into MAT v5 variables:
//
//   kind        what MATLAB sees                      scipy.io.loadmat gives
//   kMatrix     double matrix, rows×cols (0×0: [])    float64 ndarray of that shape
//   kComplex    complex double matrix                 complex128 ndarray
//   kLogical    logical scalar (true / false)         uint8 [[1]] / [[0]]
//   kString     char row vector (UTF-16)              str in a 1-element array
//   kStrings    1×k cell array of char row vectors     object array of those
//   kStruct     1×1 struct with fields in order       structured array, one field per name
//
// A number is a 1×1 matrix. Strings are UTF-8 here; bytes that are not
// UTF-8, and characters beyond U+FFFF (which scipy cannot read as UTF-16
// surrogate pairs), become U+FFFD. Names of variables and struct fields must be MATLAB
// identifiers: a letter, then letters, digits or '_', at most 63 characters
// (IsMatName).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace concord::mat {

// A MATLAB identifier: [A-Za-z][A-Za-z0-9_]*, at most 63 characters (namelengthmax).
bool IsMatName(const std::string& name);

class MatValue {
 public:
  enum class Kind { kMatrix, kComplex, kLogical, kString, kStrings, kStruct };

  // An empty 0×0 double matrix ([]): what a JSON null becomes.
  MatValue() = default;

  static MatValue Matrix(const Eigen::MatrixXd& m);
  static MatValue Scalar(double x);
  // A column vector (k×1).
  static MatValue Column(const std::vector<double>& v);
  static MatValue Complex(const Eigen::MatrixXcd& m);
  static MatValue Logical(bool b);
  static MatValue String(std::string utf8);
  static MatValue Strings(std::vector<std::string> utf8);
  // An empty struct; fields are added with Add.
  static MatValue Struct();

  // Adds field `name` to a struct (throws std::invalid_argument when this is
  // not a struct, the name is no MATLAB identifier or is there already).
  MatValue& Add(const std::string& name, MatValue value);

  Kind kind() const { return kind_; }
  const Eigen::MatrixXd& matrix() const { return matrix_; }
  const Eigen::MatrixXcd& complex() const { return complex_; }
  bool logical() const { return logical_; }
  const std::string& string() const { return string_; }
  const std::vector<std::string>& strings() const { return strings_; }
  const std::vector<std::pair<std::string, MatValue>>& fields() const { return fields_; }

 private:
  Kind kind_ = Kind::kMatrix;
  Eigen::MatrixXd matrix_;
  Eigen::MatrixXcd complex_;
  bool logical_ = false;
  std::string string_;
  std::vector<std::string> strings_;
  std::vector<std::pair<std::string, MatValue>> fields_;
};

}  // namespace concord::mat
