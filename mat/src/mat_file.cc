// The one wrapper of matio (docs/style.md item 3): MatValue trees become
// matvar_t trees, written compressed into a MAT v5 file.

#include "concord/mat/mat_file.h"

#include <matio.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "concord/io/atomic_file.h"

namespace concord::mat {
namespace {

// matio reports through a log function that by default prints to stderr
// (the command line's stderr is one line). Concord's replaces it once:
// messages go to the calling thread's capture, or nowhere.
thread_local std::string* log_capture = nullptr;

void CaptureLog(int /*level*/, char* message) {
  if (log_capture != nullptr && message != nullptr) {
    if (!log_capture->empty()) log_capture->append("; ");
    log_capture->append(message);
  }
}

void InstallLogFunction() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("concord", &CaptureLog); });
}

// Captures matio's messages and the system's reason for a failed write
// (matio does not check fwrite; errno still says why) while alive.
class Watch {
 public:
  explicit Watch(std::string* log) {
    previous_ = log_capture;
    log_capture = log;
    errno = 0;
  }
  ~Watch() { log_capture = previous_; }
  // The errno of a failed write, or 0.
  static int WriteError() {
    const int e = errno;
    return (e == EFBIG || e == ENOSPC || e == EIO || e == EDQUOT) ? e : 0;
  }

 private:
  std::string* previous_;
};

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

// UTF-8 to UTF-16 code units of the BMP; a byte that starts no valid
// sequence, and a character beyond U+FFFF, is U+FFFD.
std::vector<std::uint16_t> Utf16(const std::string& s) {
  std::vector<std::uint16_t> out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    char32_t cp = extra == 0 ? c : extra == 1 ? (c & 0x1F) : extra == 2 ? (c & 0x0F) : (c & 0x07);
    bool ok = extra >= 0 && i + static_cast<size_t>(extra) < s.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) ok = false;
      cp = (cp << 6) | (d & 0x3F);
    }
    const char32_t min[] = {0, 0x80, 0x800, 0x10000};
    if (ok && (cp < min[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))) ok = false;
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    // Beyond the BMP a character would take two code units (a surrogate
    // pair), which scipy.io.loadmat cannot read (it sizes the array by code
    // points): U+FFFD.
    out.push_back(cp >= 0x10000 ? std::uint16_t{0xFFFD} : static_cast<std::uint16_t>(cp));
    i += static_cast<size_t>(extra) + 1;
  }
  return out;
}

Var Created(matvar_t* v, const std::string& what) {
  if (v == nullptr) throw std::runtime_error("MAT file: matio could not create " + what);
  return Var(v);
}

Var StringVar(const char* name, const std::string& utf8) {
  std::vector<std::uint16_t> units = Utf16(utf8);
  size_t dims[2] = {1, units.size()};
  return Created(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF16, 2, dims, units.empty() ? nullptr : units.data(), 0),
                 "a string");
}

// The matio variable of `value` (named `name`, or unnamed inside a struct or cell).
Var ToVar(const char* name, const MatValue& value) {
  switch (value.kind()) {
    case MatValue::Kind::kMatrix: {
      const Eigen::MatrixXd& m = value.matrix();  // column-major, as MAT files store matrices
      size_t dims[2] = {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
      void* data = m.size() ? const_cast<double*>(m.data()) : nullptr;
      return Created(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data, 0), "a matrix");
    }
    case MatValue::Kind::kComplex: {
      const Eigen::MatrixXcd& m = value.complex();
      Eigen::MatrixXd re = m.real(), im = m.imag();
      mat_complex_split_t split{re.data(), im.data()};
      size_t dims[2] = {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
      return Created(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &split, MAT_F_COMPLEX),
                     "a complex matrix");
    }
    case MatValue::Kind::kLogical: {
      std::uint8_t b = value.logical() ? 1 : 0;
      size_t dims[2] = {1, 1};
      return Created(Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &b, MAT_F_LOGICAL), "a logical");
    }
    case MatValue::Kind::kString:
      return StringVar(name, value.string());
    case MatValue::Kind::kStrings: {
      size_t dims[2] = {1, value.strings().size()};
      Var cell = Created(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "a cell array");
      for (size_t i = 0; i < value.strings().size(); ++i) {
        Var s = StringVar(nullptr, value.strings()[i]);
        Mat_VarSetCell(cell.get(), static_cast<int>(i), s.release());  // the cell owns it now
      }
      return cell;
    }
    case MatValue::Kind::kStruct: {
      std::vector<const char*> names;
      for (const auto& f : value.fields()) names.push_back(f.first.c_str());
      names.push_back(nullptr);
      size_t dims[2] = {1, 1};
      Var s = Created(Mat_VarCreateStruct2(name, 2, dims, names.data()), "a struct");
      for (const auto& f : value.fields()) {
        // The struct owns the field from here (matio returns the previous field, none).
        Mat_VarSetStructFieldByName(s.get(), f.first.c_str(), 0, ToVar(nullptr, f.second).release());
      }
      return s;
    }
  }
  throw std::logic_error("MatValue: unknown kind");
}

}  // namespace

struct MatFileWriter::Impl {
  std::filesystem::path tmp;
  mat_t* file = nullptr;
  std::vector<std::string> names;  // written, in order
  int write_error = 0;             // the first errno of a failed write
  std::string log;                 // matio's messages
  bool committed = false;

  void Note() {
    if (write_error == 0) write_error = Watch::WriteError();
  }
  void Discard() {
    if (file != nullptr) Mat_Close(file);
    file = nullptr;
    std::error_code ignored;
    if (!tmp.empty()) std::filesystem::remove(tmp, ignored);
  }
};

MatFileWriter::MatFileWriter(std::filesystem::path path) : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  InstallLogFunction();
  impl_->tmp = io::CreateTemporaryBeside(path_);
  Watch watch(&impl_->log);
  impl_->file = Mat_CreateVer(impl_->tmp.c_str(), "MATLAB 5.0 MAT-file, written by Concord", MAT_FT_MAT5);
  if (impl_->file == nullptr) {
    const int error = errno;
    impl_->Discard();
    io::FailWrite(path_, "create", error != 0 ? std::strerror(error) : "matio could not create the file");
  }
}

MatFileWriter::~MatFileWriter() {
  if (!impl_->committed) impl_->Discard();
}

void MatFileWriter::Write(const std::string& name, const MatValue& value) {
  if (impl_->committed || impl_->file == nullptr) throw std::logic_error("MatFileWriter::Write after Commit");
  if (!IsMatName(name))
    throw std::invalid_argument("MatFileWriter::Write: '" + name +
                                "' is not a MATLAB identifier (a letter, then letters, digits or _, at most 63)");
  for (const std::string& n : impl_->names)
    if (n == name) throw std::invalid_argument("MatFileWriter::Write: variable '" + name + "' written twice");
  Var var = ToVar(name.c_str(), value);
  Watch watch(&impl_->log);
  const int rc = Mat_VarWrite(impl_->file, var.get(), MAT_COMPRESSION_ZLIB);
  impl_->Note();
  if (rc != 0) {
    const std::string reason = impl_->write_error ? std::strerror(impl_->write_error) : "matio: " + impl_->log;
    impl_->Discard();
    io::FailWrite(path_, "write", reason);
  }
  impl_->names.push_back(name);
}

void MatFileWriter::WriteStruct(const std::string& name, const MatValue& fields) {
  if (fields.kind() != MatValue::Kind::kStruct)
    throw std::invalid_argument("MatFileWriter::WriteStruct: '" + name + "' is not a struct");
  Write(name, fields);
}

void MatFileWriter::Commit() {
  if (impl_->committed || impl_->file == nullptr) throw std::logic_error("MatFileWriter::Commit twice");
  {
    Watch watch(&impl_->log);
    const int rc = Mat_Close(impl_->file);
    impl_->file = nullptr;
    impl_->Note();
    if (rc != 0 && impl_->write_error == 0) impl_->write_error = EIO;
  }
  if (impl_->write_error != 0) {
    const int error = impl_->write_error;
    impl_->Discard();
    io::FailWrite(path_, "write", std::strerror(error));
  }
  // Read everything back: a write the library lost shows as a variable that
  // is missing or does not decompress.
  std::string read_log;
  std::vector<std::string> read;
  {
    Watch watch(&read_log);
    mat_t* in = Mat_Open(impl_->tmp.c_str(), MAT_ACC_RDONLY);
    if (in != nullptr) {
      while (matvar_t* v = Mat_VarReadNext(in)) {
        read.emplace_back(v->name != nullptr ? v->name : "");
        Mat_VarFree(v);
      }
      Mat_Close(in);
    } else {
      read_log = "cannot open it again";
    }
  }
  if (read != impl_->names || !read_log.empty()) {
    impl_->Discard();
    io::FailWrite(path_, "write",
                  "the file does not read back complete (" + std::to_string(read.size()) + " of " +
                      std::to_string(impl_->names.size()) + " variables" +
                      (read_log.empty() ? std::string() : "; " + read_log) + ")");
  }
  io::CommitTemporary(impl_->tmp, path_);  // flush, rename; removes the temporary file on failure
  impl_->committed = true;
}

}  // namespace concord::mat
