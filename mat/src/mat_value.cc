#include "concord/mat/mat_value.h"

#include <algorithm>
#include <stdexcept>

namespace concord::mat {

bool IsMatName(const std::string& name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || name.size() > 63 || !letter(name.front())) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || digit(c) || c == '_'; });
}

MatValue MatValue::Matrix(const Eigen::MatrixXd& m) {
  MatValue v;
  v.matrix_ = m;
  return v;
}

MatValue MatValue::Scalar(double x) { return Matrix(Eigen::MatrixXd::Constant(1, 1, x)); }

MatValue MatValue::Column(const std::vector<double>& values) {
  return Matrix(Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
}

MatValue MatValue::Complex(const Eigen::MatrixXcd& m) {
  MatValue v;
  v.kind_ = Kind::kComplex;
  v.complex_ = m;
  return v;
}

MatValue MatValue::Logical(bool b) {
  MatValue v;
  v.kind_ = Kind::kLogical;
  v.logical_ = b;
  return v;
}

MatValue MatValue::String(std::string utf8) {
  MatValue v;
  v.kind_ = Kind::kString;
  v.string_ = std::move(utf8);
  return v;
}

MatValue MatValue::Strings(std::vector<std::string> utf8) {
  MatValue v;
  v.kind_ = Kind::kStrings;
  v.strings_ = std::move(utf8);
  return v;
}

MatValue MatValue::Struct() {
  MatValue v;
  v.kind_ = Kind::kStruct;
  return v;
}

MatValue& MatValue::Add(const std::string& name, MatValue value) {
  if (kind_ != Kind::kStruct) throw std::invalid_argument("MatValue::Add: '" + name + "' added to a non-struct");
  if (!IsMatName(name))
    throw std::invalid_argument("MatValue::Add: field name '" + name +
                                "' is not a MATLAB identifier (a letter, then letters, digits or _, at most 63)");
  for (const auto& f : fields_)
    if (f.first == name) throw std::invalid_argument("MatValue::Add: field '" + name + "' is there already");
  fields_.emplace_back(name, std::move(value));
  return *this;
}

}  // namespace concord::mat
