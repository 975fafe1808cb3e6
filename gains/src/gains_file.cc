#include "concord/gains/gains_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"

namespace concord::gains {
namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;  // writes keys in the order given

// The first problem found while reading; thrown inside this file only and
// turned into the result's status at the entry points.
struct Refusal {
  GainsStatus status;
  std::string field;
  std::string message;
};

[[noreturn]] void Refuse(GainsStatus s, std::string field, std::string message) {
  throw Refusal{s, std::move(field), std::move(message)};
}

std::string Brief(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

std::string PointerToken(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

// A JSON object being read: every lookup checks presence and type, and at
// the end Finish() refuses keys nobody asked for (unless the file's schema is
// a newer minor version, whose additions this reader may not know).
class Object {
 public:
  Object(const json& j, std::string path, bool allow_unknown) : j_(j), path_(std::move(path)), allow_(allow_unknown) {
    if (!j_.is_object()) Refuse(GainsStatus::kWrongType, Where(), "expects an object, got " + Brief(j_));
  }
  std::string Where() const { return path_.empty() ? "/" : path_; }
  std::string Sub(const std::string& key) const { return path_ + "/" + PointerToken(key); }

  bool Has(const std::string& key) const { return j_.contains(key); }
  const json& At(const std::string& key) {
    seen_.insert(key);
    if (!j_.contains(key)) Refuse(GainsStatus::kMissingField, Sub(key), "missing (required)");
    return j_.at(key);
  }
  // The field if present (marked as seen), else nullptr.
  const json* Find(const std::string& key) {
    seen_.insert(key);
    return j_.contains(key) ? &j_.at(key) : nullptr;
  }
  Object Child(const std::string& key) { return Object(At(key), Sub(key), allow_); }

  std::string String(const std::string& key) {
    const json& v = At(key);
    if (!v.is_string()) Refuse(GainsStatus::kWrongType, Sub(key), "expects a string, got " + Brief(v));
    return v.get<std::string>();
  }
  double Number(const std::string& key) { return NumberAt(At(key), Sub(key)); }
  int Count(const std::string& key) {
    const json& v = At(key);
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1'000'000)
      Refuse(GainsStatus::kWrongType, Sub(key), "expects an integer in [1, 1e6], got " + Brief(v));
    return static_cast<int>(v.get<long long>());
  }
  // A matrix rows×cols (−1: any size ≥ 1), as an array of rows.
  Eigen::MatrixXd Matrix(const std::string& key, int rows, int cols, const std::string& size_name) {
    return MatrixAt(At(key), Sub(key), rows, cols, size_name);
  }

  void Finish() const {
    if (allow_) return;
    for (const auto& item : j_.items())
      if (!seen_.count(item.key()))
        Refuse(
            GainsStatus::kUnknownField, Sub(item.key()),
            "unknown field (not in schema " + std::to_string(kSchemaMajor) + "." + std::to_string(kSchemaMinor) + ")");
  }

  static double NumberAt(const json& v, const std::string& where) {
    if (!v.is_number()) Refuse(GainsStatus::kWrongType, where, "expects a number, got " + Brief(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Refuse(GainsStatus::kNonFinite, where, "must be finite, got " + Brief(v));
    return x;
  }
  static Eigen::MatrixXd MatrixAt(const json& v, const std::string& where, int rows, int cols,
                                  const std::string& size_name) {
    if (!v.is_array() || v.empty() || !v[0].is_array())
      Refuse(GainsStatus::kWrongType, where, "expects a matrix (an array of rows), got " + Brief(v));
    const int r = static_cast<int>(v.size()), c = static_cast<int>(v[0].size());
    for (int i = 0; i < r; ++i)
      if (!v[i].is_array() || static_cast<int>(v[i].size()) != c)
        Refuse(GainsStatus::kWrongSize, where + "/" + std::to_string(i),
               "every row must have " + std::to_string(c) + " entries");
    if (c < 1) Refuse(GainsStatus::kWrongSize, where, "expects a non-empty matrix");
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
      Refuse(GainsStatus::kWrongSize, where,
             "expects " + size_name + " = " + (rows >= 0 ? std::to_string(rows) : "?") + "×" +
                 (cols >= 0 ? std::to_string(cols) : "?") + ", got " + std::to_string(r) + "×" + std::to_string(c));
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int k = 0; k < c; ++k)
        M(i, k) = NumberAt(v[i][k], where + "/" + std::to_string(i) + "/" + std::to_string(k));
    return M;
  }

 private:
  const json& j_;
  std::string path_;
  bool allow_;
  std::set<std::string> seen_;
};

// A symmetric matrix n×n, or null (→ empty) when `nullable`.
Eigen::MatrixXd OptionalMatrix(Object& o, const std::string& key, int rows, int cols, const std::string& size_name) {
  const json& v = o.At(key);
  if (v.is_null()) return Eigen::MatrixXd();
  return Object::MatrixAt(v, o.Sub(key), rows, cols, size_name);
}

// Header common to every gains file; returns whether unknown fields are allowed.
bool ReadHeader(const json& root, const char* kind) {
  if (!root.is_object()) Refuse(GainsStatus::kNotJson, "", "a gains file is one JSON object, got " + Brief(root));
  if (!root.contains("schema")) Refuse(GainsStatus::kMissingField, "/schema", "missing (required: \"concord.gains\")");
  if (root["schema"] != kSchemaName)
    Refuse(
        GainsStatus::kWrongSchema, "/schema",
        "expects \"" + std::string(kSchemaName) + "\", got " + Brief(root["schema"]) + " (not a Concord gains file)");
  if (!root.contains("schema_version"))
    Refuse(GainsStatus::kMissingField, "/schema_version", "missing (required: \"MAJOR.MINOR\")");
  const json& v = root["schema_version"];
  int major = -1, minor = 0;
  if (v.is_number_integer()) {
    major = v.get<int>();
  } else if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char tail = 0;
    if (std::sscanf(s.c_str(), "%d.%d%c", &major, &minor, &tail) != 2) major = -1;
  }
  if (major < 0 || minor < 0)
    Refuse(GainsStatus::kWrongType, "/schema_version", "expects \"MAJOR.MINOR\", got " + Brief(v));
  const std::string supported = std::to_string(kSchemaMajor) + ".x";
  if (major > kSchemaMajor)
    Refuse(GainsStatus::kUnsupportedVersion, "/schema_version",
           "written by a newer Concord: schema_version " + Brief(v) + ", this reader supports " + supported);
  if (major < kSchemaMajor)
    Refuse(GainsStatus::kUnsupportedVersion, "/schema_version",
           "schema_version " + Brief(v) +
               (major < 2 ? " has no re-checkable certificate" : " carries no content digest") +
               "; this reader supports " + supported + " (re-run `concord design PROBLEM -o FILE`)");
  if (!root.contains("controller_kind"))
    Refuse(GainsStatus::kMissingField, "/controller_kind", std::string("missing (required: \"") + kind + "\")");
  if (root["controller_kind"] != kind)
    Refuse(GainsStatus::kWrongKind, "/controller_kind",
           std::string("expects \"") + kind + "\", got " + Brief(root["controller_kind"]));
  return minor > kSchemaMinor;
}

// "YYYY-MM-DDTHH:MM:SSZ", as the writer stamps it.
bool IsUtcStamp(const std::string& s) {
  static const char pattern[] = "dddd-dd-ddTdd:dd:ddZ";
  if (s.size() != sizeof pattern - 1) return false;
  for (size_t i = 0; i < s.size(); ++i)
    if (pattern[i] == 'd' ? !std::isdigit(static_cast<unsigned char>(s[i])) : s[i] != pattern[i]) return false;
  return true;
}

Provenance ReadProvenance(Object o) {
  Provenance p;
  p.problem = o.String("problem");
  p.problem_source = o.String("problem_source");
  p.concord_version = o.String("concord_version");
  p.created_utc = o.String("created_utc");
  if (!IsUtcStamp(p.created_utc))
    Refuse(GainsStatus::kWrongType, o.Sub("created_utc"),
           "expects a UTC time \"YYYY-MM-DDTHH:MM:SSZ\", got " + Brief(json(p.created_utc)));
  for (const char* key : {"problem", "concord_version"})
    if (o.Find(key)->get_ref<const std::string&>().empty())
      Refuse(GainsStatus::kWrongType, o.Sub(key), "expects a non-empty string");
  o.Finish();
  return p;
}

ordered ProvenanceJson(const Provenance& p) {
  return {{"problem", p.problem},
          {"problem_source", p.problem_source},
          {"concord_version", p.concord_version},
          {"created_utc", p.created_utc}};
}

ordered MatrixJson(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return nullptr;
  ordered rows = ordered::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    ordered row = ordered::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}

ordered MarginsJson(const CertificateCheck& c) {
  ordered names = ordered::object();
  for (size_t i = 0; i < c.names.size(); ++i)
    names[c.names[i]] = std::isfinite(c.margins[i]) ? ordered(c.margins[i]) : ordered(nullptr);
  return {
      {"passed", c.passed}, {"worst", std::isfinite(c.worst) ? ordered(c.worst) : ordered(nullptr)}, {"blocks", names}};
}

bool IsScalar(const ordered& v) { return !v.is_object() && !v.is_array(); }
bool IsFlat(const ordered& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), [](const ordered& e) { return IsScalar(e); });
}

// JSON for people: objects one key per line, a vector on one line, a matrix
// one row per line; numbers as nlohmann writes them (they read back exactly).
void Print(const ordered& v, int indent, std::string& out) {
  const std::string pad(indent, ' '), inner(indent + 2, ' ');
  if (IsScalar(v)) {
    out += v.dump();
  } else if (IsFlat(v)) {
    out += "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i].dump();
    out += "]";
  } else if (v.is_array()) {
    out += "[\n";
    for (size_t i = 0; i < v.size(); ++i) {
      out += inner;
      Print(v[i], indent + 2, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else if (v.empty()) {
    out += "{}";
  } else {
    out += "{\n";
    size_t k = 0;
    for (const auto& item : v.items()) {
      out += inner + ordered(item.key()).dump() + ": ";
      Print(item.value(), indent + 2, out);
      out += ++k < v.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  }
}

std::string Text(const ordered& v) {
  std::string out;
  Print(v, 0, out);
  return out + "\n";
}

// The margins the file states: its verdict, which must say passed, and the
// numbers, which must be the ones the re-check computes (CheckMarginsAgree).
struct StoredMargins {
  json worst;   // a number, or null for a non-finite margin
  json blocks;  // name → number or null
};

StoredMargins ReadMargins(Object o) {
  const json& passed = o.At("passed");
  if (!passed.is_boolean()) Refuse(GainsStatus::kWrongType, o.Sub("passed"), "expects true or false");
  if (!passed.get<bool>())
    Refuse(GainsStatus::kCertificateFailed, o.Sub("passed"), "the file's own certificate says it failed");
  StoredMargins m;
  m.worst = o.At("worst");
  if (!m.worst.is_null()) Object::NumberAt(m.worst, o.Sub("worst"));
  m.blocks = o.At("blocks");
  if (!m.blocks.is_object())
    Refuse(GainsStatus::kWrongType, o.Sub("blocks"), "expects an object of margins by block, got " + Brief(m.blocks));
  for (const auto& item : m.blocks.items())
    if (!item.value().is_null()) Object::NumberAt(item.value(), o.Sub("blocks") + "/" + PointerToken(item.key()));
  o.Finish();
  return m;
}

// The stated margins agree with the recomputed ones, to 1e-9 relative plus
// 1e-12 absolute (the same doubles give the same eigenvalues up to rounding;
// a margin may be as small as 1e-8): a file whose numbers contradict its own
// gains and variables is refused, even when the gains are certified by them,
// since something in it was changed after it was written.
void CheckMarginsAgree(const StoredMargins& stored, const CertificateCheck& check) {
  const std::string blocks = "/certificate/margins/blocks";
  auto agree = [](const json& v, double x) {
    if (v.is_null()) return !std::isfinite(x);
    const double s = v.get<double>();
    return std::isfinite(x) && std::abs(s - x) <= 1e-9 * std::max(std::abs(s), std::abs(x)) + 1e-12;
  };
  auto contradiction = [](const std::string& field, const std::string& what, const json& v, double x) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    Refuse(GainsStatus::kCertificateFailed, field,
           "the file contradicts itself: its margin " + what + " is " + Brief(v) +
               ", the stored gains and certificate variables give " + buf);
  };
  for (const auto& item : stored.blocks.items())
    if (std::find(check.names.begin(), check.names.end(), item.key()) == check.names.end())
      Refuse(GainsStatus::kCertificateFailed, blocks + "/" + PointerToken(item.key()),
             "the file contradicts itself: the re-check has no block \"" + item.key() + "\"");
  for (size_t i = 0; i < check.names.size(); ++i) {
    const std::string field = blocks + "/" + PointerToken(check.names[i]);
    if (!stored.blocks.contains(check.names[i]))
      Refuse(GainsStatus::kCertificateFailed, field,
             "the file contradicts itself: no margin for the block \"" + check.names[i] + "\" it is checked by");
    const json& v = stored.blocks.at(check.names[i]);
    if (!agree(v, check.margins[i])) contradiction(field, check.names[i], v, check.margins[i]);
  }
  if (!agree(stored.worst, check.worst))
    contradiction("/certificate/margins/worst", "worst", stored.worst, check.worst);
}

// FNV-1a (64 bit) of the canonical JSON (sorted keys, no spaces, numbers as
// nlohmann writes them) of everything but "digest": it detects a file
// changed after it was written; it is no signature.
std::string DigestOf(json root) {
  root.erase("digest");
  const std::string canonical = root.dump(-1, ' ', false, json::error_handler_t::replace);
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : canonical) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void CheckDigest(const json& root) {
  const std::string want = DigestOf(root);
  const std::string& got = root.at("digest").get_ref<const std::string&>();
  if (got != want)
    Refuse(GainsStatus::kDigestMismatch, "/digest",
           "the file was changed after it was written: its content gives " + want + ", the file says " + Brief(got) +
               " (write it again with `concord design PROBLEM -o FILE`)");
}

bool Close(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max({1.0, std::abs(a), std::abs(b)});
}

void ExpectMatrix(const Eigen::MatrixXd& expected, const Eigen::MatrixXd& stored, const std::string& field,
                  const char* what) {
  if (expected.size() == 0) return;
  if (expected.rows() != stored.rows() || expected.cols() != stored.cols())
    Refuse(GainsStatus::kMismatch, field,
           std::string("the gains are for another system: ") + what + " is " + std::to_string(stored.rows()) + "×" +
               std::to_string(stored.cols()) + ", the caller's is " + std::to_string(expected.rows()) + "×" +
               std::to_string(expected.cols()));
  const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
  const double d = (expected - stored).cwiseAbs().maxCoeff();
  if (!(d <= 1e-12 * scale)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " differs from the caller's by %.3g", d);
    Refuse(GainsStatus::kMismatch, field, std::string("the gains are for another system: ") + what + buf);
  }
}

void ExpectCount(int expected, int stored, const std::string& field, const char* what) {
  if (expected >= 0 && expected != stored)
    Refuse(GainsStatus::kMismatch, field,
           std::string("the gains are for another system: ") + what + " " + std::to_string(stored) + ", the caller's " +
               std::to_string(expected));
}

template <class Gains>
GainsReadResult<Gains> Refused(const Refusal& r) {
  GainsReadResult<Gains> out;
  out.status = r.status;
  out.field = r.field;
  out.message = (r.field.empty() ? std::string() : r.field + ": ") + r.message;
  return out;
}

template <class Gains>
GainsReadResult<Gains> WithCertificate(Gains g) {
  GainsReadResult<Gains> out;
  out.certificate = CheckCertificate(g);
  out.gains = std::move(g);
  if (out.certificate.passed) {
    out.status = GainsStatus::kOk;
  } else {
    out.status = GainsStatus::kCertificateFailed;
    out.field = out.certificate.field;
    out.message = out.certificate.field + ": " + out.certificate.message;
  }
  return out;
}

json ParseRoot(std::string_view text) {
  const io::NestingScan nesting = io::ScanJsonNesting(text, io::kMaxNestingDepth);
  if (nesting.line_over_limit > 0)
    Refuse(GainsStatus::kNotJson, "",
           "line " + std::to_string(nesting.line_over_limit) + ": arrays and objects nested more than " +
               std::to_string(io::kMaxNestingDepth) + " deep (the limit io::kMaxNestingDepth)");
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    std::string what = e.what();
    for (char& ch : what)
      if (ch == '\n' || ch == '\r') ch = ' ';
    // nlohmann's out_of_range.406: a number too large for a double.
    Refuse(e.id == 406 ? GainsStatus::kNonFinite : GainsStatus::kNotJson, "", "not JSON: " + what);
  }
}

// The fields every gains file has, with the caller's sizes checked.
struct Common {
  Provenance provenance;
  int num_agents = 0, n = 0, m = 0, p = 0;
};
Common ReadCommon(Object& top, int expect_agents, int expect_n, int expect_m, bool with_disturbance) {
  top.At("schema");
  top.At("schema_version");
  top.At("controller_kind");
  top.String("digest");
  Common c;
  c.provenance = ReadProvenance(top.Child("provenance"));
  Object prob = top.Child("problem");
  c.num_agents = prob.Count("num_agents");
  c.n = prob.Count("state_dim");
  c.m = prob.Count("input_dim");
  if (with_disturbance) c.p = prob.Count("disturbance_dim");
  prob.Finish();
  ExpectCount(expect_agents, c.num_agents, "/problem/num_agents", "num_agents");
  ExpectCount(expect_n, c.n, "/problem/state_dim", "state_dim");
  ExpectCount(expect_m, c.m, "/problem/input_dim", "input_dim");
  return c;
}

IsmcGains ReadIsmc(const json& root, const IsmcExpectation& expect, StoredMargins* margins) {
  Object top(root, "", ReadHeader(root, kIsmcKind));
  const Common common = ReadCommon(top, expect.num_agents, expect.state_dim, expect.input_dim, true);
  const int n = common.n, m = common.m, p = common.p;
  IsmcGains g;
  g.provenance = common.provenance;
  g.num_agents = common.num_agents;

  Object gains = top.Child("gains");
  g.K = gains.Matrix("K", m, n, "m×n");
  g.Psi = gains.Matrix("Psi", n, n, "n×n");
  g.M = gains.Matrix("M", m, n, "m×n");
  g.epsilon = gains.Number("epsilon");
  g.tau_max = gains.Number("tau_max");
  g.gamma = gains.Number("gamma");
  gains.Finish();

  Object cert = top.Child("certificate");
  const std::string condition = cert.String("condition");
  if (condition == "lmi_2_19") {
    g.condition = Theorem21Condition::kLmi219;
  } else if (condition == "analysis") {
    g.condition = Theorem21Condition::kAnalysis;
  } else {
    Refuse(GainsStatus::kWrongType, "/certificate/condition",
           "expects \"lmi_2_19\" or \"analysis\", got \"" + condition + "\"");
  }
  g.solver_status = cert.String("solver_status");
  if (g.solver_status != "optimal")
    Refuse(GainsStatus::kCertificateFailed, "/certificate/solver_status",
           "the SDP did not end optimal (\"" + g.solver_status + "\"): no certificate");
  Object plant = cert.Child("plant");
  g.A = plant.Matrix("A", n, n, "n×n");
  g.Ad = plant.Matrix("Ad", n, n, "n×n");
  g.B = plant.Matrix("B", n, m, "n×m");
  g.D = plant.Matrix("D", n, p, "n×p");
  plant.Finish();
  const json& lambdas = cert.At("laplacian_eigenvalues");
  if (!lambdas.is_array() || lambdas.empty())
    Refuse(GainsStatus::kWrongType, "/certificate/laplacian_eigenvalues",
           "expects a non-empty array of numbers, got " + Brief(lambdas));
  if (static_cast<int>(lambdas.size()) > g.num_agents - 1)
    Refuse(GainsStatus::kWrongSize, "/certificate/laplacian_eigenvalues",
           "a graph of num_agents = " + std::to_string(g.num_agents) + " agents has at most " +
               std::to_string(g.num_agents - 1) + " non-zero Laplacian eigenvalues, got " +
               std::to_string(lambdas.size()));
  for (size_t i = 0; i < lambdas.size(); ++i)
    g.lambdas.push_back(Object::NumberAt(lambdas[i], "/certificate/laplacian_eigenvalues/" + std::to_string(i)));
  Object vars = cert.Child("variables");
  if (g.condition == Theorem21Condition::kLmi219) {
    g.lmi.Pt = vars.Matrix("Pt", n, n, "n×n");
    g.lmi.Qt = vars.Matrix("Qt", n, n, "n×n");
    g.lmi.Rt = vars.Matrix("Rt", n, n, "n×n");
    g.lmi.Zt = vars.Matrix("Zt", n, n, "n×n");
    g.lmi.Psit = OptionalMatrix(vars, "Psit", n, n, "n×n");
    g.lmi.F = vars.Matrix("F", m, n, "m×n");
    g.lmi.gamma2 = vars.Number("gamma2");
  } else {
    g.analysis.P = vars.Matrix("P", n, n, "n×n");
    g.analysis.Q = vars.Matrix("Q", n, n, "n×n");
    g.analysis.R = vars.Matrix("R", n, n, "n×n");
    g.analysis.Z = vars.Matrix("Z", n, n, "n×n");
    g.analysis.Psi = OptionalMatrix(vars, "Psi", n, n, "n×n");
    g.analysis.gamma2 = vars.Number("gamma2");
  }
  vars.Finish();
  *margins = ReadMargins(cert.Child("margins"));
  cert.Finish();
  top.Finish();

  ExpectMatrix(expect.A, g.A, "/certificate/plant/A", "A");
  ExpectMatrix(expect.Ad, g.Ad, "/certificate/plant/Ad", "A_d");
  ExpectMatrix(expect.B, g.B, "/certificate/plant/B", "B");
  ExpectMatrix(expect.D, g.D, "/certificate/plant/D", "D");
  if (!expect.laplacian_eigenvalues.empty()) {
    const auto [lo, hi] = std::minmax_element(expect.laplacian_eigenvalues.begin(), expect.laplacian_eigenvalues.end());
    for (double want : {*lo, *hi}) {
      const bool covered =
          std::any_of(g.lambdas.begin(), g.lambdas.end(), [want](double l) { return Close(l, want, 1e-9); });
      if (!covered) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the certificate does not cover the caller's graph: its Laplacian eigenvalue %.10g is not "
                      "among the certified ones",
                      want);
        Refuse(GainsStatus::kMismatch, "/certificate/laplacian_eigenvalues", buf);
      }
    }
  }
  return g;
}

LqrConsensusGains ReadLqr(const json& root, const LqrConsensusExpectation& expect, StoredMargins* margins) {
  const bool allow_unknown = ReadHeader(root, kLqrConsensusKind);
  Object top(root, "", allow_unknown);
  const Common common = ReadCommon(top, expect.num_agents, expect.state_dim, expect.input_dim, false);
  const int n = common.n, m = common.m;
  LqrConsensusGains g;
  g.provenance = common.provenance;
  g.num_agents = common.num_agents;

  Object gains = top.Child("gains");
  g.K = gains.Matrix("K", m, n, "m×n");
  g.c = gains.Number("c");
  gains.Finish();

  Object cert = top.Child("certificate");
  const std::string condition = cert.String("condition");
  if (condition != "care_6_4_lemma_6_1")
    Refuse(GainsStatus::kWrongType, "/certificate/condition",
           "expects \"care_6_4_lemma_6_1\", got \"" + condition + "\"");
  g.riccati_status = cert.String("riccati_status");
  if (g.riccati_status != "solved")
    Refuse(GainsStatus::kCertificateFailed, "/certificate/riccati_status",
           "the CARE was not solved (\"" + g.riccati_status + "\"): no certificate");
  g.P = cert.Matrix("P", n, n, "n×n");
  Object plant = cert.Child("plant");
  g.A = plant.Matrix("A", n, n, "n×n");
  g.B = plant.Matrix("B", n, m, "n×m");
  plant.Finish();
  Object weights = cert.Child("weights");
  g.Q = weights.Matrix("Q", n, n, "n×n");
  g.R = weights.Matrix("R", m, m, "m×m");
  weights.Finish();
  const json& ev = cert.At("eigenvalues_L_plus_B");
  const std::string evp = "/certificate/eigenvalues_L_plus_B";
  if (!ev.is_array() || static_cast<int>(ev.size()) != g.num_agents)
    Refuse(ev.is_array() ? GainsStatus::kWrongSize : GainsStatus::kWrongType, evp,
           "expects num_agents = " + std::to_string(g.num_agents) + " entries {\"re\", \"im\"}, got " + Brief(ev));
  g.eigenvalues.resize(g.num_agents);
  for (int i = 0; i < g.num_agents; ++i) {
    Object e(ev[i], evp + "/" + std::to_string(i), allow_unknown);
    g.eigenvalues(i) = {e.Number("re"), e.Number("im")};
    e.Finish();
  }
  *margins = ReadMargins(cert.Child("margins"));
  cert.Finish();
  top.Finish();

  ExpectMatrix(expect.A, g.A, "/certificate/plant/A", "A");
  ExpectMatrix(expect.B, g.B, "/certificate/plant/B", "B");
  if (expect.eigenvalues.size() > 0) {
    bool same = expect.eigenvalues.size() == g.eigenvalues.size();
    std::vector<bool> used(g.eigenvalues.size(), false);
    for (Eigen::Index i = 0; same && i < expect.eigenvalues.size(); ++i) {
      bool found = false;
      for (Eigen::Index k = 0; k < g.eigenvalues.size() && !found; ++k) {
        if (used[k]) continue;
        const double scale = std::max(1.0, std::abs(expect.eigenvalues(i)));
        if (std::abs(expect.eigenvalues(i) - g.eigenvalues(k)) <= 1e-9 * scale) used[k] = found = true;
      }
      same = found;
    }
    if (!same)
      Refuse(GainsStatus::kMismatch, evp,
             "the certificate is for another graph: the eigenvalues of L + B differ from the caller's");
  }
  return g;
}

template <class Gains, class Expectation, class Read>
GainsReadResult<Gains> ParseWith(std::string_view text, const Expectation& expect, Read read) {
  try {
    const json root = ParseRoot(text);
    StoredMargins margins;
    GainsReadResult<Gains> out = WithCertificate(read(root, expect, &margins));
    if (out.status != GainsStatus::kOk) return out;
    CheckMarginsAgree(margins, out.certificate);
    CheckDigest(root);
    return out;
  } catch (const Refusal& r) {
    return Refused<Gains>(r);
  } catch (const std::exception& e) {  // e.g. std::bad_alloc on a huge file
    return Refused<Gains>(Refusal{GainsStatus::kNotJson, "", std::string("cannot read: ") + e.what()});
  }
}

template <class Gains>
bool ReadText(const std::string& path, std::string* text, GainsReadResult<Gains>* failure) {
  try {
    *text = io::ReadInputFile(path, "gains file");
    return true;
  } catch (const std::exception& e) {  // missing, a folder, unreadable, beyond the size limit
    failure->status = GainsStatus::kUnreadable;
    failure->message = e.what();
    return false;
  }
}

// The text with its digest last, computed from the text as the reader will parse it.
std::string WithDigest(ordered j) {
  j["digest"] = DigestOf(json::parse(Text(j)));
  return Text(j);
}

}  // namespace

std::string ContentDigest(std::string_view text) {
  try {
    return DigestOf(json::parse(text.begin(), text.end()));
  } catch (const std::exception&) {
    return "";
  }
}

const char* GainsStatusWord(GainsStatus s) {
  switch (s) {
    case GainsStatus::kOk:
      return "ok";
    case GainsStatus::kUnreadable:
      return "unreadable";
    case GainsStatus::kNotJson:
      return "not_json";
    case GainsStatus::kWrongSchema:
      return "wrong_schema";
    case GainsStatus::kUnsupportedVersion:
      return "unsupported_version";
    case GainsStatus::kWrongKind:
      return "wrong_kind";
    case GainsStatus::kMissingField:
      return "missing_field";
    case GainsStatus::kUnknownField:
      return "unknown_field";
    case GainsStatus::kWrongType:
      return "wrong_type";
    case GainsStatus::kWrongSize:
      return "wrong_size";
    case GainsStatus::kNonFinite:
      return "non_finite";
    case GainsStatus::kMismatch:
      return "mismatch";
    case GainsStatus::kCertificateFailed:
      return "certificate_failed";
    case GainsStatus::kDigestMismatch:
      return "digest_mismatch";
  }
  return "unknown";
}

GainsReadResult<IsmcGains> ParseIsmcGains(std::string_view text, const IsmcExpectation& expect) {
  return ParseWith<IsmcGains>(text, expect, ReadIsmc);
}

GainsReadResult<IsmcGains> ReadIsmcGainsFile(const std::string& path, const IsmcExpectation& expect) {
  std::string text;
  GainsReadResult<IsmcGains> failure;
  if (!ReadText(path, &text, &failure)) return failure;
  return ParseIsmcGains(text, expect);
}

GainsReadResult<LqrConsensusGains> ParseLqrConsensusGains(std::string_view text,
                                                          const LqrConsensusExpectation& expect) {
  return ParseWith<LqrConsensusGains>(text, expect, ReadLqr);
}

GainsReadResult<LqrConsensusGains> ReadLqrConsensusGainsFile(const std::string& path,
                                                             const LqrConsensusExpectation& expect) {
  std::string text;
  GainsReadResult<LqrConsensusGains> failure;
  if (!ReadText(path, &text, &failure)) return failure;
  return ParseLqrConsensusGains(text, expect);
}

std::string FormatGains(const IsmcGains& g) {
  ordered cert = {
      {"condition", ConditionName(g.condition)},
      {"solver_status", g.solver_status},
      {"plant", {{"A", MatrixJson(g.A)}, {"Ad", MatrixJson(g.Ad)}, {"B", MatrixJson(g.B)}, {"D", MatrixJson(g.D)}}},
      {"laplacian_eigenvalues", g.lambdas}};
  if (g.condition == Theorem21Condition::kLmi219) {
    cert["variables"] = {{"Pt", MatrixJson(g.lmi.Pt)}, {"Qt", MatrixJson(g.lmi.Qt)},     {"Rt", MatrixJson(g.lmi.Rt)},
                         {"Zt", MatrixJson(g.lmi.Zt)}, {"Psit", MatrixJson(g.lmi.Psit)}, {"F", MatrixJson(g.lmi.F)},
                         {"gamma2", g.lmi.gamma2}};
  } else {
    cert["variables"] = {{"P", MatrixJson(g.analysis.P)},     {"Q", MatrixJson(g.analysis.Q)},
                         {"R", MatrixJson(g.analysis.R)},     {"Z", MatrixJson(g.analysis.Z)},
                         {"Psi", MatrixJson(g.analysis.Psi)}, {"gamma2", g.analysis.gamma2}};
  }
  cert["margins"] = MarginsJson(CheckCertificate(g));
  const ordered j = {{"schema", kSchemaName},
                     {"schema_version", std::to_string(kSchemaMajor) + "." + std::to_string(kSchemaMinor)},
                     {"controller_kind", kIsmcKind},
                     {"provenance", ProvenanceJson(g.provenance)},
                     {"problem",
                      {{"num_agents", g.num_agents},
                       {"state_dim", g.n()},
                       {"input_dim", g.m()},
                       {"disturbance_dim", static_cast<int>(g.D.cols())}}},
                     {"gains",
                      {{"K", MatrixJson(g.K)},
                       {"Psi", MatrixJson(g.Psi)},
                       {"M", MatrixJson(g.M)},
                       {"epsilon", g.epsilon},
                       {"tau_max", g.tau_max},
                       {"gamma", g.gamma}}},
                     {"certificate", cert}};
  return WithDigest(j);
}

std::string FormatGains(const LqrConsensusGains& g) {
  ordered ev = ordered::array();
  for (Eigen::Index i = 0; i < g.eigenvalues.size(); ++i)
    ev.push_back({{"re", g.eigenvalues(i).real()}, {"im", g.eigenvalues(i).imag()}});
  const ordered cert = {{"condition", "care_6_4_lemma_6_1"},
                        {"riccati_status", g.riccati_status},
                        {"P", MatrixJson(g.P)},
                        {"plant", {{"A", MatrixJson(g.A)}, {"B", MatrixJson(g.B)}}},
                        {"weights", {{"Q", MatrixJson(g.Q)}, {"R", MatrixJson(g.R)}}},
                        {"eigenvalues_L_plus_B", ev},
                        {"margins", MarginsJson(CheckCertificate(g))}};
  const ordered j = {{"schema", kSchemaName},
                     {"schema_version", std::to_string(kSchemaMajor) + "." + std::to_string(kSchemaMinor)},
                     {"controller_kind", kLqrConsensusKind},
                     {"provenance", ProvenanceJson(g.provenance)},
                     {"problem", {{"num_agents", g.num_agents}, {"state_dim", g.n()}, {"input_dim", g.m()}}},
                     {"gains", {{"K", MatrixJson(g.K)}, {"c", g.c}}},
                     {"certificate", cert}};
  return WithDigest(j);
}

}  // namespace concord::gains
