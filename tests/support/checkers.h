#pragma once
// One checker per property, reused by every suite (docs/style.md item 16).
// Each returns ::testing::AssertionResult with the numbers that failed.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace concord::testing {

// Path of a file in the public suites (tests/data); fails the test with
// a clear message when the folder is absent instead of passing silently.
std::string DataPath(const std::string& relative);
// Path of a file in the source tree.
std::string SourcePath(const std::string& relative);
// A file's whole contents (empty when it cannot be read).
std::string ReadText(const std::filesystem::path& path);
// An empty folder for a test's files: TempDir()/concord_<suite>_<pid>/<name>.
std::filesystem::path ScratchFolder(const std::string& suite, const std::string& name);

// ‖a − b‖_max ≤ tol.
::testing::AssertionResult MatricesNear(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                        const Eigen::Ref<const Eigen::MatrixXd>& b, double tol);

// Laplacian properties: L·1 = 0 (to tol), off-diagonals ≤ 0, and for a
// symmetric L: positive semidefinite.
::testing::AssertionResult IsLaplacian(const Eigen::Ref<const Eigen::MatrixXd>& L, double tol);

// Runs a command line, capturing stdout and stderr; returns the exit status.
struct CommandOutput {
  int exit_code = -1;
  std::string out;
  std::string err;
};
CommandOutput RunCommand(const std::string& command_line);
// Runs the built `concord` tool with the given arguments.
CommandOutput RunConcord(const std::string& arguments);

// The command line's answer to bad input (docs/architecture.md): exit status
// 2, one line on stderr and, under --json (`json`), exactly one JSON object on
// stdout with "status": "invalid_input", a "message", and a "field" that
// contains `field` (when not empty); without --json, nothing on stdout.
::testing::AssertionResult IsBadInputAnswer(const CommandOutput& r, const std::string& field = "", bool json = true);
// A run-time fault (exit status 1) under --json: one line on stderr and one
// JSON object with "status": "error" and a "message" containing `message`.
::testing::AssertionResult IsRunTimeFaultAnswer(const CommandOutput& r, const std::string& message = "");

}  // namespace concord::testing
