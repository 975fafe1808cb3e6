#include "support/checkers.h"

#include <sys/wait.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace concord::testing {

std::string DataPath(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(CONCORD_DATA_DIR) / relative;
  if (!std::filesystem::exists(p)) {
    ADD_FAILURE() << "public test data missing: " << p
                  << " (the suites ship in tests/data; -DCONCORD_DATA_DIR=<folder> points elsewhere)";
  }
  return p.string();
}

std::string SourcePath(const std::string& relative) {
  return (std::filesystem::path(CONCORD_SOURCE_DIR) / relative).string();
}

::testing::AssertionResult MatricesNear(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                        const Eigen::Ref<const Eigen::MatrixXd>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x"
                                         << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a-b| = " << err << " > " << tol << "\na =\n" << a << "\nb =\n" << b;
}

::testing::AssertionResult IsLaplacian(const Eigen::Ref<const Eigen::MatrixXd>& L, double tol) {
  const Eigen::VectorXd row_sums = L * Eigen::VectorXd::Ones(L.cols());
  if (row_sums.cwiseAbs().maxCoeff() > tol) {
    return ::testing::AssertionFailure() << "L*1 != 0: max |L*1| = " << row_sums.cwiseAbs().maxCoeff();
  }
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < L.cols(); ++j) {
      if (i != j && L(i, j) > 0.0) {
        return ::testing::AssertionFailure() << "off-diagonal L(" << i << "," << j << ") = " << L(i, j) << " > 0";
      }
    }
  }
  if (L.isApprox(L.transpose(), 0.0) && L.rows() > 0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L).eigenvalues().minCoeff();
    if (lmin < -tol) return ::testing::AssertionFailure() << "symmetric L not PSD: lambda_min = " << lmin;
  }
  return ::testing::AssertionSuccess();
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path ScratchFolder(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::path(::testing::TempDir()) / ("concord_" + suite + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

CommandOutput RunCommand(const std::string& command_line) {
  static int counter = 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string stem = "concord_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string out_path = (dir / (stem + ".out")).string();
  const std::string err_path = (dir / (stem + ".err")).string();
  const std::string full = command_line + " >" + out_path + " 2>" + err_path + " </dev/null";
  const int raw = std::system(full.c_str());
  CommandOutput result;
  result.exit_code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

CommandOutput RunConcord(const std::string& arguments) {
  return RunCommand(std::string("'") + CONCORD_TOOL + "' " + arguments);
}

namespace {

// stderr is one line; stdout is one JSON object (and a newline), parsed into *j.
::testing::AssertionResult OneLineAndOneObject(const CommandOutput& r, nlohmann::json* j) {
  if (r.err.empty() || r.err.find('\n') != r.err.size() - 1)
    return ::testing::AssertionFailure() << "stderr is not one line: [" << r.err << "]";
  try {
    *j = nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "stdout is not one JSON object (" << e.what() << "): [" << r.out << "]";
  }
  if (!j->is_object() || r.out.find('\n') != r.out.size() - 1)
    return ::testing::AssertionFailure() << "stdout is not one JSON object on one line: [" << r.out << "]";
  if (!j->contains("message") || !(*j)["message"].is_string())
    return ::testing::AssertionFailure() << "no message: " << r.out;
  return ::testing::AssertionSuccess();
}

}  // namespace

::testing::AssertionResult IsBadInputAnswer(const CommandOutput& r, const std::string& field, bool json) {
  if (r.exit_code != 2) return ::testing::AssertionFailure() << "exit " << r.exit_code << ", not 2: " << r.err << r.out;
  if (!json) {
    if (!r.out.empty()) return ::testing::AssertionFailure() << "stdout without --json: " << r.out;
    if (r.err.empty() || r.err.find('\n') != r.err.size() - 1)
      return ::testing::AssertionFailure() << "stderr is not one line: [" << r.err << "]";
    return ::testing::AssertionSuccess();
  }
  nlohmann::json j;
  if (auto ok = OneLineAndOneObject(r, &j); !ok) return ok;
  if (j.value("status", "") != "invalid_input") return ::testing::AssertionFailure() << "status: " << r.out;
  if (!j.contains("field") || !j["field"].is_string()) return ::testing::AssertionFailure() << "no field: " << r.out;
  if (!field.empty() && j["field"].get<std::string>().find(field) == std::string::npos)
    return ::testing::AssertionFailure() << "field " << j["field"] << " does not name " << field << ": " << r.out;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult IsRunTimeFaultAnswer(const CommandOutput& r, const std::string& message) {
  if (r.exit_code != 1) return ::testing::AssertionFailure() << "exit " << r.exit_code << ", not 1: " << r.err << r.out;
  nlohmann::json j;
  if (auto ok = OneLineAndOneObject(r, &j); !ok) return ok;
  if (j.value("status", "") != "error") return ::testing::AssertionFailure() << "status: " << r.out;
  if (!message.empty() && j["message"].get<std::string>().find(message) == std::string::npos)
    return ::testing::AssertionFailure() << "message does not say " << message << ": " << r.out;
  return ::testing::AssertionSuccess();
}

}  // namespace concord::testing
