#pragma once
// Writing a MAT file (MAT v5, every variable zlib-compressed) that MATLAB,
// Octave and scipy.io.loadmat read, complete or absent like every Concord
// output (io/atomic_file.h): the variables go to a temporary file beside
// `path`; Commit() closes it, reads every variable back, flushes it to disk
// and renames it over `path`. Without a successful Commit() — an exception,
// an early return — the destructor removes the temporary file and `path`
// is untouched.
//
//   concord::mat::MatFileWriter out("gains.mat");
//   out.WriteMatrix("K", K);
//   out.WriteScalar("epsilon", 0.1);
//   out.Write("certificate", MatValue::Struct().Add("condition", MatValue::String("lmi_2_19")));
//   out.Commit();
//
// The library underneath (matio) does not check its own writes, so a full
// disk or a file-size limit would leave a truncated file that looks
// written; Commit() catches that by reading the file back, and reports the
// system's reason ("File too large") when one was seen.

#include <filesystem>
#include <memory>
#include <string>

#include "concord/mat/mat_value.h"

namespace concord::mat {

class MatFileWriter {
 public:
  // Creates the temporary file; throws std::runtime_error naming `path` and
  // the reason ("cannot write 'PATH' (create): Permission denied").
  explicit MatFileWriter(std::filesystem::path path);
  ~MatFileWriter();
  MatFileWriter(const MatFileWriter&) = delete;
  MatFileWriter& operator=(const MatFileWriter&) = delete;

  // Writes variable `name`. Throws std::invalid_argument when the name is no
  // MATLAB identifier (IsMatName) or was written already, std::logic_error
  // after Commit(), std::runtime_error when the library fails.
  void Write(const std::string& name, const MatValue& value);
  void WriteMatrix(const std::string& name, const Eigen::MatrixXd& m) { Write(name, MatValue::Matrix(m)); }
  void WriteScalar(const std::string& name, double x) { Write(name, MatValue::Scalar(x)); }
  void WriteString(const std::string& name, const std::string& utf8) { Write(name, MatValue::String(utf8)); }
  // `fields` must be a struct (MatValue::Struct()); throws std::invalid_argument otherwise.
  void WriteStruct(const std::string& name, const MatValue& fields);

  // Closes, verifies, flushes and renames (see above). Throws
  // std::runtime_error naming `path` ("cannot write 'PATH' (write): File too
  // large"); the temporary file is then removed.
  void Commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace concord::mat
