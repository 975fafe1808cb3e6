// Issue 24: every cause the hostile-input campaign found, through the built
// tool, one case per cause. Each asserts the exit status, the one JSON object
// under --json (status, message, field), the field it names and the rule in
// the message, and stderr on one line (concord::testing::IsBadInputAnswer).
// The gains-file causes are in tests/gains/gains_file_test.cc (GainsAttack)
// and tests/problems/gains_cli_test.cc; output faults and SIGINT in
// output_faults_test.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>

#include "support/checkers.h"

namespace concord {
namespace {

namespace fs = std::filesystem;
using testing::RunConcord;
using testing::SourcePath;

// This process's own folder: ctest runs the cases of this suite as parallel
// processes, and a shared folder removed by one of them would vanish under
// another's feet.
fs::path Dir() {
  static const fs::path d = concord::testing::ScratchFolder("hardened_inputs", "cases");
  return d;
}

std::string Ch(const char* name) { return SourcePath(std::string("problems/data/") + name + ".yaml"); }

// An alias bomb under an unknown key: 10 levels of 10 aliases, 10¹⁰ nodes expanded.
std::string AliasBomb() {
  std::string s = "name: bomb\nunknown_a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 10; ++i) {
    s += "unknown_a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ", *a" : "*a") + std::to_string(i - 1);
    s += "]\n";
  }
  return s;
}

std::string ManyAgents(int n) {
  std::string s =
      "name: crowd\ntime: {step_s: 0.1, steps: 10}\nmodel: {kind: double_integrator, max_acceleration: 1, "
      "max_speed: 1}\nagents:\n";
  for (int i = 0; i < n; ++i) s += "  - x0: [" + std::to_string(i) + ", 0, 0, 0]\n";
  return s + "graph: {directed: false, generator: path, b: [1]}\ncontroller: {kind: lqr_zbf_qp}\n";
}

std::string Deep(char open, char close, int depth) { return std::string(depth, open) + std::string(depth, close); }

struct Case {
  const char* name;
  std::map<std::string, std::string> files;  // written to Dir()/<name>/
  std::string args;                          // "{d}" is that folder
  int exit_code;
  std::string field;    // the JSON answer's field contains this
  std::string message;  // the message contains this
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class HardenedInput : public ::testing::TestWithParam<Case> {};

TEST_P(HardenedInput, ExitStatusOneJsonObjectAndTheField) {
  const Case& c = GetParam();
  const fs::path d = Dir() / c.name;
  fs::create_directories(d);
  for (const auto& [name, text] : c.files) std::ofstream(d / name, std::ios::binary) << text;
  std::string args = c.args;
  for (size_t at; (at = args.find("{d}")) != std::string::npos;) args.replace(at, 3, d.string());
  const auto r = RunConcord(args + " --json");
  if (c.exit_code == 2) {
    EXPECT_TRUE(testing::IsBadInputAnswer(r, c.field)) << args;
  } else {
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    EXPECT_NO_THROW(nlohmann::json::parse(r.out)) << r.out;
  }
  EXPECT_NE((r.out + r.err).find(c.message), std::string::npos) << c.message << " not in: " << r.err << r.out;
}

const std::string kR = R"({"kind": "care", "A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})";
const std::string kSdpHead = "1\n1\n2\n1.0\n";

const Case kCases[] = {
    // ---- crashes
    {"riccati_deep_nesting",
     {{"deep.json", R"({"kind": "care", "A": )" + Deep('[', ']', 100000) + "}"}},
     "riccati {d}/deep.json",
     2,
     "deep.json:1",
     "nested more than 64 deep (the limit io::kMaxNestingDepth)"},
    // ---- hangs and runaway memory
    {"sdpa_huge_block",
     {{"big.dat-s", "1\n1\n100000\n1.0\n1 1 1 1 1\n0 1 2 2 1\n"}},
     "sdp {d}/big.dat-s",
     2,
     "big.dat-s:3",
     "io::kMaxSdpDenseBytes"},
    {"sdpa_block_larger_than_its_entries",
     {{"sparse.dat-s", "1\n1\n5000\n1.0\n1 1 1 1 1\n0 1 2 2 1\n"}},
     "sdp {d}/sparse.dat-s",
     2,
     "sparse.dat-s:3",
     "the size does not fit the entries given"},
    {"tiny_step_overflows_the_step_count",
     {},
     "inspect " + Ch("thesis_ch2") + " --set time.step_s=1e-300 --set time.horizon_s=10",
     2,
     "time.horizon_s",
     "the limit io::kMaxSteps"},
    {"steps_beyond_the_maximum",
     {},
     "simulate " + Ch("thesis_ch3") + " --out {d}/run --set time.steps=200000000",
     2,
     "time.steps",
     "must be in [1, 1e+08]"},
    {"steps_overflowing_int",
     {},
     "inspect " + Ch("thesis_ch2") + " --set time.steps=99999999999",
     2,
     "time.steps",
     "must be an integer in [-2147483648, 2147483647]"},
    {"yaml_alias_bomb_under_unknown_keys",
     {{"bomb.yaml", AliasBomb()}},
     "inspect {d}/bomb.yaml",
     2,
     "bomb.yaml:",
     "the limit io::kMaxYamlNodes"},
    {"yaml_alias_inside_itself",
     {},
     "inspect " + Ch("thesis_ch2") + " --set 'design=&a [*a]'",
     2,
     "design",
     "an alias inside the node it names"},
    {"yaml_deep_nesting",
     {{"deep.yaml", "name: x\nx: " + Deep('[', ']', 5000) + "\n"}},
     "inspect {d}/deep.yaml",
     2,
     "deep.yaml:2",
     "the limit io::kMaxNestingDepth"},
    {"agents_beyond_the_maximum",
     {{"crowd.yaml", ManyAgents(2001)}},
     "inspect {d}/crowd.yaml",
     2,
     "agents",
     "the limit io::kMaxAgents"},
    // ---- the contract
    {"json_on_a_run_time_fault",
     {},
     "design " + Ch("thesis_ch6") + " -o {d}/missing_folder/gains.json",
     1,
     "",
     "\"status\":\"error\""},
    {"set_index_of_twenty_digits",
     {},
     "inspect " + Ch("thesis_ch2") + " --set 'agents[99999999999999999999].x0=1'",
     2,
     "agents[99999999999999999999].x0",
     "is too large"},
    {"raw_value_with_newlines_on_one_line",
     {{"nl.yaml", "name: \"a\\nb\"\nchapter: \"two\\nlines\"\n"}},
     "inspect {d}/nl.yaml",
     2,
     "chapter",
     "two\\nlines"},
    {"missing_problem_file", {}, "inspect {d}/none.yaml", 2, "none.yaml", "cannot read the problem file"},
    {"missing_problem_file_design", {}, "design {d}/none.yaml", 2, "none.yaml", "cannot read the problem file"},
    {"missing_problem_file_simulate",
     {},
     "simulate {d}/none.yaml --out {d}/run",
     2,
     "none.yaml",
     "cannot read the problem file"},
    {"missing_gains_file",
     {},
     "simulate " + Ch("thesis_ch6") + " --gains {d}/none.json --out {d}/run",
     2,
     "none.json",
     "cannot read the gains file"},
    {"missing_sdpa_file", {}, "sdp {d}/none.dat-s", 2, "none.dat-s", "cannot read the SDPA file"},
    {"missing_riccati_file", {}, "riccati {d}/none.json", 2, "none.json", "cannot read the Riccati file"},
    {"missing_record", {}, "identify hysteresis {d}/none.csv", 2, "none.csv", "cannot read the identification record"},
    {"missing_problems_folder",
     {},
     "reproduce --problems {d}/none --out {d}/report",
     2,
     "none",
     "cannot read the problems folder"},
    {"set_on_sdp",
     {},
     "sdp " + SourcePath("tests/data/sdplib/control1.dat-s") + " --set x=1",
     2,
     "--set",
     "an SDPA file has no settable fields"},
    {"set_on_identify",
     {{"r.csv", "0,0,0\n"}},
     "identify hysteresis {d}/r.csv --set x=1",
     2,
     "--set",
     "a CSV record has no settable fields"},
    // ---- bad input that was accepted
    {"riccati_set_checked_like_the_file",
     {{"r.json", kR}},
     "riccati {d}/r.json --set kind=lyap",
     2,
     "kind",
     "expects \"care\" or \"dare\""},
    {"riccati_set_unknown_field", {{"r.json", kR}}, "riccati {d}/r.json --set X=1", 2, "X", "unknown field 'X'"},
    {"riccati_set_entry_not_a_number",
     {{"r.json", kR}},
     "riccati {d}/r.json --set 'A[0][1]=\"x\"'",
     2,
     "A[0][1]",
     "expects a number"},
    {"riccati_set_applies",
     {{"r.json", kR}},
     "riccati {d}/r.json --set kind=dare --set 'A[0][1]=0.5'",
     0,
     "",
     "\"kind\":\"dare\""},
    {"sdpa_nul_inside_a_number",
     {{"nul.dat-s", kSdpHead + "1 1 1 1 1\n1 1 2 2 1\n0 1 1 1 2.5" + std::string(1, '\0') + "7\n"}},
     "sdp {d}/nul.dat-s",
     2,
     "nul.dat-s:7",
     "control byte 0x00 (NUL)"},
    {"inspect_refuses_what_simulate_refuses",
     {},
     "inspect " + Ch("thesis_ch6") + " --set 'agents[0].x0=[0.47, 0.05, 0, 0]'",
     2,
     "agents[*].x0",
     "inside the unsafe set"},
    {"inspect_refuses_wrong_sizes",
     {},
     "inspect " + Ch("thesis_ch3") + " --set 'controller.k=[1, 2, 3]'",
     2,
     "controller.k",
     "one gain per state"},
    {"missing_design_section",
     {},
     "design " + Ch("thesis_ch6") + " --set 'design=~'",
     2,
     "design.Q",
     "missing required field"},
    {"yaml_tag_str_on_a_number",
     {},
     "inspect " + Ch("thesis_ch2") + " --set 'design.epsilon=!!str 0.5'",
     2,
     "design.epsilon",
     "no YAML tag"},
    {"yaml_tag_null_on_a_number",
     {{"tag.yaml", "name: t\nchapter: !!null 1\n"}},
     "inspect {d}/tag.yaml",
     2,
     "chapter",
     "the tag !!null"},
    {"csv_unknown_column",
     {{"r.csv", "t,w,u\n0,0,0\n"}},
     "identify hysteresis {d}/r.csv",
     2,
     "r.csv:1",
     "unknown column 'w'"},
    // ---- unclear messages
    {"csv_non_finite_names_its_line",
     {{"r.csv", "t,omega,u\n0,0,0\n0.1,nan,0\n"}},
     "identify hysteresis {d}/r.csv",
     2,
     "r.csv:3",
     "column omega: must be finite"},
    {"object_in_place_of_a_matrix",
     {{"o.json", R"({"kind": "care", "A": {"rows": 2}, "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})"}},
     "riccati {d}/o.json",
     2,
     "A",
     "expects a non-empty list of rows"},
    {"complex_matrix_still_named",
     {},
     "riccati " + SourcePath("tests/data/riccati/scipy_dare_case00.json"),
     2,
     "A",
     "complex matrices are not supported"},
    {"subnormal_is_a_number",
     {},
     "inspect " + Ch("thesis_ch2") + " --set design.epsilon=1e-310",
     0,
     "",
     "\"agents\":6"},
    {"overflow_is_named",
     {},
     "inspect " + Ch("thesis_ch2") + " --set design.epsilon=1e310",
     2,
     "design.epsilon",
     "too large for a double"},
};

INSTANTIATE_TEST_SUITE_P(Causes, HardenedInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace concord
