#include "concord/design/sdpa_format.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "concord/io/atomic_file.h"
#include "concord/io/input_error.h"
#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"

namespace concord::design {
namespace {

class LineReader {
 public:
  LineReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  // Next line's tokens (separators: blanks , { } ( )); false at end of file.
  bool Next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      // NUL and control bytes would silently cut a number short (strtod stops there).
      if (const io::TextProblem bad = io::FindTextProblem(line); bad.found) Fail(io::DescribeTextProblem(bad));
      tokens.clear();
      std::string cur;
      for (char ch : line) {
        if (ch == ' ' || ch == '\t' || ch == '\r' || ch == ',' || ch == '{' || ch == '}' || ch == '(' || ch == ')') {
          if (!cur.empty()) tokens.push_back(cur), cur.clear();
        } else {
          cur += ch;
        }
      }
      if (!cur.empty()) tokens.push_back(cur);
      if (tokens.empty()) continue;
      return true;
    }
    return false;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw io::InputError::At(source_ + ":" + std::to_string(line_number_),
                             source_ + " line " + std::to_string(line_number_) + ": " + what);
  }
  [[noreturn]] void FailEof(const std::string& what) const {
    throw io::InputError::At(
        source_ + ":" + std::to_string(line_number_ + 1),
        source_ + " line " + std::to_string(line_number_ + 1) + ": unexpected end of file, " + what);
  }

  double Number(const std::string& token, const std::string& what) const {
    const char* s = token.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0') Fail("expects a number for " + what + ", got '" + token + "'");
    if (!std::isfinite(v)) Fail(what + " is not finite ('" + token + "')");
    return v;
  }

  long Integer(const std::string& token, const std::string& what) const {
    const double v = Number(token, what);
    if (v != std::floor(v) || std::abs(v) > 1e9) Fail("expects an integer for " + what + ", got '" + token + "'");
    return static_cast<long>(v);
  }

  int line_number() const { return line_number_; }

  // Header lines: the numeric tokens up to the first token that is not a
  // number (the rest of the line, e.g. "= mDIM", is a trailing comment).
  static void KeepLeadingNumbers(std::vector<std::string>& tokens) {
    size_t k = 0;
    for (; k < tokens.size(); ++k) {
      const char* s = tokens[k].c_str();
      char* end = nullptr;
      std::strtod(s, &end);
      if (end == s || *end != '\0') break;
    }
    if (k > 0) tokens.resize(k);
  }

 private:
  std::istream& in_;
  std::string source_;
  int line_number_ = 0;
};

}  // namespace

SdpProblem ParseSdpa(std::istream& in, const std::string& source_name) {
  LineReader reader(in, source_name);
  std::vector<std::string> tok;
  // Comment lines before the header.
  bool have = false;
  while ((have = reader.Next(tok))) {
    if (tok[0][0] == '"' || tok[0][0] == '*') continue;
    break;
  }
  if (!have) reader.FailEof("expects the number of variables m");
  LineReader::KeepLeadingNumbers(tok);
  const long m = reader.Integer(tok[0], "the number of variables m");
  if (m < 0) reader.Fail("the number of variables m must be ≥ 0, got " + std::to_string(m));
  if (!reader.Next(tok)) reader.FailEof("expects the number of blocks");
  LineReader::KeepLeadingNumbers(tok);
  const long nblocks = reader.Integer(tok[0], "the number of blocks");
  if (nblocks <= 0) reader.Fail("the number of blocks must be ≥ 1, got " + std::to_string(nblocks));

  SdpProblem p;
  // Block sizes (may span lines).
  while (static_cast<long>(p.block_sizes.size()) < nblocks) {
    if (!reader.Next(tok)) reader.FailEof("expects " + std::to_string(nblocks) + " block sizes");
    LineReader::KeepLeadingNumbers(tok);
    for (const std::string& t : tok) {
      if (static_cast<long>(p.block_sizes.size()) == nblocks) {
        reader.Fail("more block sizes than the " + std::to_string(nblocks) + " announced");
      }
      const long s = reader.Integer(t, "a block size");
      if (s == 0) reader.Fail("block size 0");
      p.block_sizes.push_back(static_cast<int>(s));
    }
  }
  // The dense storage the solver will need, before anything is allocated.
  double dense = static_cast<double>(m) * static_cast<double>(m);
  for (const int b : p.block_sizes) dense += b > 0 ? static_cast<double>(b) * b : -static_cast<double>(b);
  if (8.0 * dense > io::kMaxSdpDenseBytes) {
    std::ostringstream os;
    os << "the blocks and the m×m Schur complement need " << std::setprecision(3) << 8.0 * dense / 1e9
       << " GB as dense matrices, more than the limit of " << io::kMaxSdpDenseBytes / 1e9
       << " GB (io::kMaxSdpDenseBytes)";
    reader.Fail(os.str());
  }
  const int sizes_line = reader.line_number();
  // Objective vector (may span lines).
  std::vector<double> c;
  while (static_cast<long>(c.size()) < m) {
    if (!reader.Next(tok)) reader.FailEof("expects " + std::to_string(m) + " objective coefficients");
    LineReader::KeepLeadingNumbers(tok);
    for (const std::string& t : tok) {
      if (static_cast<long>(c.size()) == m) {
        reader.Fail("more objective coefficients than m = " + std::to_string(m));
      }
      c.push_back(reader.Number(t, "an objective coefficient"));
    }
  }
  p.c = Eigen::Map<Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
  p.F.assign(m + 1, SdpMatrix{});

  std::map<std::tuple<int, int, int, int>, double> seen;
  // Rows of each block that some entry touches: a block declared larger than
  // its entries cover has rows that are zero in every F_k.
  std::vector<std::vector<bool>> touched(p.block_sizes.size());
  for (size_t b = 0; b < p.block_sizes.size(); ++b) touched[b].assign(std::abs(p.block_sizes[b]), false);
  while (reader.Next(tok)) {
    if (tok[0][0] == '"' || tok[0][0] == '*') continue;
    if (tok.size() != 5) {
      reader.Fail("expects an entry 'matrix block row col value' (5 fields), got " + std::to_string(tok.size()) +
                  " fields");
    }
    const long k = reader.Integer(tok[0], "the matrix number");
    const long b = reader.Integer(tok[1], "the block number");
    long i = reader.Integer(tok[2], "the row index");
    long j = reader.Integer(tok[3], "the column index");
    const double v = reader.Number(tok[4], "the entry value");
    if (k < 0 || k > m) reader.Fail("matrix number " + std::to_string(k) + " out of range 0.." + std::to_string(m));
    if (b < 1 || b > nblocks) {
      reader.Fail("block number " + std::to_string(b) + " out of range 1.." + std::to_string(nblocks));
    }
    const int size = p.block_sizes[b - 1];
    const long n = std::abs(size);
    if (i < 1 || i > n || j < 1 || j > n) {
      reader.Fail("index (" + std::to_string(i) + ", " + std::to_string(j) + ") out of range for block " +
                  std::to_string(b) + " of size " + std::to_string(n));
    }
    if (size < 0 && i != j) {
      reader.Fail("off-diagonal entry (" + std::to_string(i) + ", " + std::to_string(j) + ") in diagonal block " +
                  std::to_string(b));
    }
    if (i > j) std::swap(i, j);
    const auto key =
        std::make_tuple(static_cast<int>(k), static_cast<int>(b - 1), static_cast<int>(i - 1), static_cast<int>(j - 1));
    auto it = seen.find(key);
    if (it != seen.end()) {
      if (it->second != v) {
        std::ostringstream os;
        os << std::setprecision(17) << "entry (" << i << ", " << j << ") of block " << b << " of F_" << k
           << " given twice with different values (" << it->second << " and " << v << ")";
        reader.Fail(os.str());
      }
      continue;
    }
    seen.emplace(key, v);
    if (v != 0.0) {
      touched[b - 1][i - 1] = true;
      touched[b - 1][j - 1] = true;
      p.F[k].entries.push_back(SdpEntry{static_cast<int>(b - 1), static_cast<int>(i - 1), static_cast<int>(j - 1), v});
    }
  }
  for (size_t b = 0; b < touched.size(); ++b) {
    size_t missing = 0, first = 0;
    for (size_t r = touched[b].size(); r-- > 0;)
      if (!touched[b][r]) ++missing, first = r;
    if (missing > 0)
      throw io::InputError::At(
          source_name + ":" + std::to_string(sizes_line),
          source_name + " line " + std::to_string(sizes_line) + ": block " + std::to_string(b + 1) + " of size " +
              std::to_string(touched[b].size()) + " has " + std::to_string(missing) +
              " row(s) (the first: " + std::to_string(first + 1) +
              ") with no non-zero entry in any F_k, so F(y) is singular for every y: the size does not fit the "
              "entries given");
  }
  for (SdpMatrix& M : p.F) M.Canonicalize();
  return p;
}

SdpProblem ReadSdpaFile(const std::string& path) {
  std::istringstream in(io::ReadInputFile(path, "SDPA file"));
  return ParseSdpa(in, path);
}

void WriteSdpa(const SdpProblem& problem, std::ostream& out, const std::string& comment) {
  problem.Validate();
  std::ostringstream os;
  os << std::setprecision(17);
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) os << '"' << line << '\n';
  }
  os << problem.num_variables() << " = m\n" << problem.num_blocks() << " = nblocks\n";
  for (size_t b = 0; b < problem.block_sizes.size(); ++b) os << (b ? " " : "") << problem.block_sizes[b];
  os << '\n';
  for (int i = 0; i < problem.num_variables(); ++i) os << (i ? " " : "") << problem.c(i);
  os << '\n';
  for (size_t k = 0; k < problem.F.size(); ++k) {
    for (const SdpEntry& e : problem.F[k].entries) {
      os << k << ' ' << e.block + 1 << ' ' << e.row + 1 << ' ' << e.col + 1 << ' ' << e.value << '\n';
    }
  }
  out << os.str();
}

void WriteSdpaFile(const SdpProblem& problem, const std::string& path, const std::string& comment) {
  std::ostringstream out;
  WriteSdpa(problem, out, comment);
  io::WriteFileAtomically(path, out.str());
}

}  // namespace concord::design
