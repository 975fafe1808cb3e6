// The one gains reader (concord/gains/gains_file.h) on two files written by
// `concord design -o` and committed beside this test:
//   data/thesis_ch2_gains.json: concord design problems/data/thesis_ch2.yaml -o …
//     (Theorem 2.1, the analysis condition at ε_max, 60-evaluation searches)
//   data/thesis_ch6_gains.json: concord design problems/data/thesis_ch6.yaml -o …
//     (CARE (6.4), Lemma 6.1)
// Each file must read back certified and format back to the same numbers;
// every tampering below must be refused with its status and the JSON pointer
// of the field, never certified.

#include "concord/gains/gains_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "support/checkers.h"

namespace {

using concord::gains::GainsStatus;
using nlohmann::json;

std::string Text(const std::string& relative) {
  std::ifstream in(concord::testing::SourcePath(relative));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::string& Ch2() {
  static const std::string t = Text("tests/gains/data/thesis_ch2_gains.json");
  return t;
}
const std::string& Ch6() {
  static const std::string t = Text("tests/gains/data/thesis_ch6_gains.json");
  return t;
}

TEST(GainsFile, ChapterTwoFileReadsCertified) {
  const auto r = concord::gains::ParseIsmcGains(Ch2());
  ASSERT_TRUE(r.certified()) << r.message;
  const auto& g = r.gains;
  EXPECT_EQ(g.condition, concord::gains::Theorem21Condition::kAnalysis);
  EXPECT_EQ(g.num_agents, 6);
  EXPECT_EQ(g.K.rows(), 1);
  EXPECT_EQ(g.K.cols(), 2);
  // M = (BᵀB)⁻¹Bᵀ for B = [0; 0.12] (analysis): [0, 1/0.12].
  EXPECT_NEAR(g.M(0, 1), 1.0 / 0.12, 1e-12);
  EXPECT_EQ(g.M(0, 0), 0.0);
  EXPECT_NEAR(g.gamma * g.gamma, g.analysis.gamma2, 1e-12 * g.analysis.gamma2);
  // The recomputed margins: one block per λ_i and one per variable, all > 0.
  EXPECT_EQ(r.certificate.names.size(), g.lambdas.size() + 5);
  EXPECT_GT(r.certificate.worst, 0.0);
}

TEST(GainsFile, ChapterSixFileReadsCertified) {
  const auto r = concord::gains::ParseLqrConsensusGains(Ch6());
  ASSERT_TRUE(r.certified()) << r.message;
  // (6.27) by analysis: per axis K = [√0.05, √(1 + 2√0.05)] (docs/thesis_notes.md).
  EXPECT_NEAR(r.gains.K(0, 0), std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(r.gains.K(1, 3), std::sqrt(1.0 + 2.0 * std::sqrt(0.05)), 1e-12);
  // c = c_min = 1/(2 min Re λ(L + B)); λ(L + B) = {1, 3} for the shipped two-robot graph.
  EXPECT_NEAR(r.gains.c, 0.5, 1e-12);
}

TEST(GainsFile, FormatThenParseGivesTheSameNumbers) {
  const auto a = concord::gains::ParseIsmcGains(Ch2());
  ASSERT_TRUE(a.certified());
  const auto b = concord::gains::ParseIsmcGains(concord::gains::FormatGains(a.gains));
  ASSERT_TRUE(b.certified()) << b.message;
  EXPECT_EQ(a.gains.K, b.gains.K);
  EXPECT_EQ(a.gains.Psi, b.gains.Psi);
  EXPECT_EQ(a.gains.analysis.P, b.gains.analysis.P);
  EXPECT_EQ(a.gains.epsilon, b.gains.epsilon);
  const auto c = concord::gains::ParseLqrConsensusGains(Ch6());
  const auto d = concord::gains::ParseLqrConsensusGains(concord::gains::FormatGains(c.gains));
  ASSERT_TRUE(d.certified()) << d.message;
  EXPECT_EQ(c.gains.K, d.gains.K);
  EXPECT_EQ(c.gains.P, d.gains.P);
  EXPECT_EQ(c.gains.eigenvalues, d.gains.eigenvalues);
}

struct Tamper {
  const char* name;
  bool chapter6;
  std::function<void(json&)> edit;  // or null with `raw`
  const char* raw;                  // replaces the whole text when not null
  GainsStatus status;
  const char* field;
};

void Scale(json& m, double f) {
  for (auto& row : m)
    for (auto& x : row) x = x.get<double>() * f;
}

// gtest prints parameters in test names and logs: the case name, not its bytes.
void PrintTo(const Tamper& c, std::ostream* os) { *os << c.name; }

class GainsTamper : public ::testing::TestWithParam<Tamper> {};

TEST_P(GainsTamper, RefusedWithItsFieldAndNeverCertified) {
  const Tamper& t = GetParam();
  std::string text;
  if (t.raw != nullptr) {
    text = t.raw;
  } else {
    json j = json::parse(t.chapter6 ? Ch6() : Ch2());
    t.edit(j);
    text = j.dump();
  }
  if (!t.chapter6) {
    const auto r = concord::gains::ParseIsmcGains(text);
    EXPECT_FALSE(r.certified());
    EXPECT_EQ(concord::gains::GainsStatusWord(r.status), std::string(concord::gains::GainsStatusWord(t.status)))
        << r.message;
    EXPECT_EQ(r.field, t.field) << r.message;
    EXPECT_NE(r.message.find(t.field), std::string::npos) << r.message;
  } else {
    const auto r = concord::gains::ParseLqrConsensusGains(text);
    EXPECT_FALSE(r.certified());
    EXPECT_EQ(concord::gains::GainsStatusWord(r.status), std::string(concord::gains::GainsStatusWord(t.status)))
        << r.message;
    EXPECT_EQ(r.field, t.field) << r.message;
    EXPECT_NE(r.message.find(t.field), std::string::npos) << r.message;
  }
}

const Tamper kTampers[] = {
    {"ch2_wrong_schema", false, [](json& j) { j["schema"] = "concord.gain"; }, nullptr, GainsStatus::kWrongSchema,
     "/schema"},
    {"ch2_newer_major", false, [](json& j) { j["schema_version"] = "4.0"; }, nullptr, GainsStatus::kUnsupportedVersion,
     "/schema_version"},
    {"ch2_version_2_without_digest", false,
     [](json& j) {
       j["schema_version"] = "2.0";
       j.erase("digest");
     },
     nullptr, GainsStatus::kUnsupportedVersion, "/schema_version"},
    {"ch2_version_1", false, [](json& j) { j["schema_version"] = 1; }, nullptr, GainsStatus::kUnsupportedVersion,
     "/schema_version"},
    {"ch2_wrong_kind", false, [](json& j) { j["controller_kind"] = "lqr_zbf_qp"; }, nullptr, GainsStatus::kWrongKind,
     "/controller_kind"},
    {"ch2_wrong_size", false,
     [](json& j) {
       j["gains"]["K"] = json::array({json::array({1.0, 2.0, 3.0})});
     },
     nullptr, GainsStatus::kWrongSize, "/gains/K"},
    {"ch2_ragged_matrix", false, [](json& j) { j["gains"]["Psi"][1] = json::array({1.0}); }, nullptr,
     GainsStatus::kWrongSize, "/gains/Psi/1"},
    {"ch2_missing_field", false, [](json& j) { j["gains"].erase("Psi"); }, nullptr, GainsStatus::kMissingField,
     "/gains/Psi"},
    {"ch2_unknown_field", false, [](json& j) { j["gains"]["Kx"] = 1; }, nullptr, GainsStatus::kUnknownField,
     "/gains/Kx"},
    {"ch2_string_in_K", false, [](json& j) { j["gains"]["K"][0][1] = "-3.8"; }, nullptr, GainsStatus::kWrongType,
     "/gains/K/0/1"},
    {"ch2_K_scaled", false, [](json& j) { Scale(j["gains"]["K"], 1.01); }, nullptr, GainsStatus::kCertificateFailed,
     "/gains"},
    {"ch2_K_sign_flipped", false, [](json& j) { Scale(j["gains"]["K"], -1.0); }, nullptr,
     GainsStatus::kCertificateFailed, "/gains"},
    {"ch2_K_zeroed", false, [](json& j) { Scale(j["gains"]["K"], 0.0); }, nullptr, GainsStatus::kCertificateFailed,
     "/gains"},
    {"ch2_epsilon_raised", false, [](json& j) { j["gains"]["epsilon"] = 0.5; }, nullptr,
     GainsStatus::kCertificateFailed, "/gains"},
    {"ch2_Psi_changed", false, [](json& j) { Scale(j["gains"]["Psi"], 2.0); }, nullptr, GainsStatus::kCertificateFailed,
     "/gains/Psi"},
    {"ch2_own_certificate_failed", false, [](json& j) { j["certificate"]["margins"]["passed"] = false; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/margins/passed"},
    {"ch2_solver_not_optimal", false, [](json& j) { j["certificate"]["solver_status"] = "inaccurate"; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/solver_status"},
    {"ch2_M_changed", false, [](json& j) { Scale(j["gains"]["M"], 1.1); }, nullptr, GainsStatus::kCertificateFailed,
     "/gains/M"},
    {"ch2_string_in_Psi", false, [](json& j) { j["gains"]["Psi"][0][0] = "1"; }, nullptr, GainsStatus::kWrongType,
     "/gains/Psi/0/0"},
    {"ch2_more_eigenvalues_than_agents", false,
     [](json& j) {
       j["problem"]["num_agents"] = 2;
       j["certificate"]["laplacian_eigenvalues"] = json::array({1.0, 4.0});
     },
     nullptr, GainsStatus::kWrongSize, "/certificate/laplacian_eigenvalues"},
    {"ch2_margin_contradicts", false, [](json& j) { j["certificate"]["margins"]["worst"] = 1.0; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/margins/worst"},
    {"ch2_margin_missing", false,
     [](json& j) { j["certificate"]["margins"]["blocks"].erase(j["certificate"]["margins"]["blocks"].begin()); },
     nullptr, GainsStatus::kCertificateFailed, "/certificate/margins/blocks/-Phi_a(lambda=1)"},
    {"ch2_provenance_time_not_utc", false, [](json& j) { j["provenance"]["created_utc"] = "yesterday"; }, nullptr,
     GainsStatus::kWrongType, "/provenance/created_utc"},
    {"ch2_provenance_edited", false, [](json& j) { j["provenance"]["problem"] = "another_problem"; }, nullptr,
     GainsStatus::kDigestMismatch, "/digest"},
    {"ch2_digest_missing", false, [](json& j) { j.erase("digest"); }, nullptr, GainsStatus::kMissingField, "/digest"},
    {"ch2_too_deep", false, nullptr,
     "{\"schema\": "
     "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]"
     "]]]]]]]]]]]]]]]]]]]]]]]]]]]]}",
     GainsStatus::kNotJson, ""},
    {"ch2_not_json", false, nullptr, "{\"schema\": \"concord.gains\", ", GainsStatus::kNotJson, ""},
    {"ch2_not_an_object", false, nullptr, "[1, 2, 3]", GainsStatus::kNotJson, ""},
    {"ch2_number_too_large", false, nullptr,
     "{\"schema\": \"concord.gains\", \"schema_version\": \"2.0\", \"x\": 1e999}", GainsStatus::kNonFinite, ""},
    {"ch6_wrong_schema", true, [](json& j) { j.erase("schema"); }, nullptr, GainsStatus::kMissingField, "/schema"},
    {"ch6_newer_major", true, [](json& j) { j["schema_version"] = "10.1"; }, nullptr, GainsStatus::kUnsupportedVersion,
     "/schema_version"},
    {"ch6_string_in_K", true, [](json& j) { j["gains"]["K"][0][1] = "0.0"; }, nullptr, GainsStatus::kWrongType,
     "/gains/K/0/1"},
    {"ch6_riccati_not_solved", true, [](json& j) { j["certificate"]["riccati_status"] = "inaccurate"; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/riccati_status"},
    {"ch6_own_certificate_failed", true, [](json& j) { j["certificate"]["margins"]["passed"] = false; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/margins/passed"},
    {"ch6_c_raised_margins_kept", true, [](json& j) { j["gains"]["c"] = 0.9; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/margins/blocks/c - c_min"},
    {"ch6_Q_changed", true, [](json& j) { j["certificate"]["weights"]["Q"][0][0] = 0.06; }, nullptr,
     GainsStatus::kCertificateFailed, "/certificate/P"},
    {"ch6_wrong_kind", true, [](json& j) { j["controller_kind"] = "ismc_event_triggered"; }, nullptr,
     GainsStatus::kWrongKind, "/controller_kind"},
    {"ch6_wrong_size", true, [](json& j) { j["certificate"]["P"].erase(0); }, nullptr, GainsStatus::kWrongSize,
     "/certificate/P"},
    {"ch6_missing_c", true, [](json& j) { j["gains"].erase("c"); }, nullptr, GainsStatus::kMissingField, "/gains/c"},
    {"ch6_null_c", true, [](json& j) { j["gains"]["c"] = nullptr; }, nullptr, GainsStatus::kWrongType, "/gains/c"},
    {"ch6_K_scaled", true, [](json& j) { Scale(j["gains"]["K"], 2.0); }, nullptr, GainsStatus::kCertificateFailed,
     "/gains/K"},
    {"ch6_K_sign_flipped", true, [](json& j) { Scale(j["gains"]["K"], -1.0); }, nullptr,
     GainsStatus::kCertificateFailed, "/gains/K"},
    {"ch6_c_below_c_min", true, [](json& j) { j["gains"]["c"] = 0.4; }, nullptr, GainsStatus::kCertificateFailed,
     "/gains/c"},
    {"ch6_P_not_a_solution", true,
     [](json& j) {
       Scale(j["certificate"]["P"], 1.1);
       Scale(j["gains"]["K"], 1.1);
     },
     nullptr, GainsStatus::kCertificateFailed, "/certificate/P"},
    {"ch6_eigenvalue_not_finite", true, [](json& j) { j["certificate"]["eigenvalues_L_plus_B"][0]["re"] = "inf"; },
     nullptr, GainsStatus::kWrongType, "/certificate/eigenvalues_L_plus_B/0/re"},
};

INSTANTIATE_TEST_SUITE_P(Tampered, GainsTamper, ::testing::ValuesIn(kTampers),
                         [](const ::testing::TestParamInfo<Tamper>& info) { return std::string(info.param.name); });

TEST(GainsFile, NewerMinorVersionMayAddFields) {
  json j = json::parse(Ch6());
  j["schema_version"] = "3.7";
  j["a_field_from_the_future"] = {{"x", 1}};
  j["gains"]["also_new"] = true;
  j["digest"] = concord::gains::ContentDigest(j.dump());  // a newer writer's file covers its new fields
  const auto r = concord::gains::ParseLqrConsensusGains(j.dump());
  EXPECT_TRUE(r.certified()) << r.message;
}

// ---- The attack: every part of both files tampered with ---------------------
//
// Each leaf of the file (every number, string and boolean, by its JSON
// pointer) is changed in turn. With the digest left as written, every change
// is refused. With the digest computed again (anyone can: it is no
// signature), every change is still refused by the re-check, read with what
// the caller knows about its system (as `concord simulate` reads it),
// except the provenance strings, which certify nothing: such a file is a
// new file whose gains the re-check certifies.

// Every leaf's pointer, "/gains/K/0/1" …, but the digest.
void Leaves(const json& j, const std::string& at, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (const auto& item : j.items())
      if (!(at.empty() && item.key() == "digest")) Leaves(item.value(), at + "/" + item.key(), out);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) Leaves(j[i], at + "/" + std::to_string(i), out);
  } else {
    out.push_back(at);
  }
}

// A change of the leaf that keeps its type where it can.
void Change(json& leaf) {
  if (leaf.is_boolean()) {
    leaf = !leaf.get<bool>();
  } else if (leaf.is_number_integer()) {
    leaf = leaf.get<long long>() + 1;
  } else if (leaf.is_number()) {
    const double x = leaf.get<double>();
    leaf = x == 0.0 ? 0.1 : x * 1.5;
  } else if (leaf.is_string()) {
    leaf = leaf.get<std::string>() + "x";
  } else {
    leaf = 0.5;  // null: a number where none was
  }
}

concord::gains::IsmcExpectation Ch2Caller() {
  const json j = json::parse(Ch2());
  concord::gains::IsmcExpectation e;
  e.num_agents = 6;
  e.state_dim = 2;
  e.input_dim = 1;
  auto matrix = [](const json& m) {
    Eigen::MatrixXd M(m.size(), m[0].size());
    for (size_t i = 0; i < m.size(); ++i)
      for (size_t k = 0; k < m[0].size(); ++k) M(i, k) = m[i][k].get<double>();
    return M;
  };
  const json& plant = j["certificate"]["plant"];
  e.A = matrix(plant["A"]);
  e.Ad = matrix(plant["Ad"]);
  e.B = matrix(plant["B"]);
  e.D = matrix(plant["D"]);
  e.laplacian_eigenvalues = {1.0, 1.0, 3.0, 3.0, 4.0};  // the ring of six of thesis_ch2
  return e;
}

concord::gains::LqrConsensusExpectation Ch6Caller() {
  concord::gains::LqrConsensusExpectation e;
  e.num_agents = 2;
  e.state_dim = 4;
  e.input_dim = 2;
  e.A = Eigen::MatrixXd::Zero(4, 4);
  e.A(0, 2) = e.A(1, 3) = 1.0;
  e.B = Eigen::MatrixXd::Zero(4, 2);
  e.B(2, 0) = e.B(3, 1) = 1.0;
  e.eigenvalues = Eigen::VectorXcd(2);
  e.eigenvalues << 1.0, 3.0;  // λ(L + B) of thesis_ch6's two robots
  return e;
}

bool Certified(bool chapter6, const std::string& text, bool with_caller, std::string* why) {
  if (chapter6) {
    const auto r = concord::gains::ParseLqrConsensusGains(
        text, with_caller ? Ch6Caller() : concord::gains::LqrConsensusExpectation{});
    *why = r.message;
    return r.certified();
  }
  const auto r = concord::gains::ParseIsmcGains(text, with_caller ? Ch2Caller() : concord::gains::IsmcExpectation{});
  *why = r.message;
  return r.certified();
}

TEST(GainsAttack, EveryPartTamperedIsNeverCertified) {
  int changed = 0, redigested_refused = 0;
  for (const bool chapter6 : {false, true}) {
    const json original = json::parse(chapter6 ? Ch6() : Ch2());
    std::string why;
    ASSERT_TRUE(Certified(chapter6, original.dump(), true, &why)) << why;
    std::vector<std::string> leaves;
    Leaves(original, "", leaves);
    for (const std::string& pointer : leaves) {
      json j = original;
      Change(j[json::json_pointer(pointer)]);
      ++changed;
      EXPECT_FALSE(Certified(chapter6, j.dump(), false, &why)) << pointer << ": certified with the old digest";
      EXPECT_FALSE(Certified(chapter6, j.dump(), true, &why)) << pointer << ": certified with the old digest";
      j["digest"] = concord::gains::ContentDigest(j.dump());
      const bool provenance = pointer.rfind("/provenance/", 0) == 0 && pointer != "/provenance/created_utc";
      if (provenance) {
        EXPECT_TRUE(Certified(chapter6, j.dump(), true, &why)) << pointer << ": " << why;
      } else {
        EXPECT_FALSE(Certified(chapter6, j.dump(), true, &why)) << pointer << ": certified with the digest recomputed";
        ++redigested_refused;
      }
    }
  }
  // Both files have dozens of leaves; all but the three provenance strings of each refused with a fresh digest.
  EXPECT_GT(changed, 100);
  EXPECT_EQ(redigested_refused, changed - 6);
}

// A file that contradicts itself is refused, whatever the re-check says of
// its gains: a certificate that says failed, or margins that are not the
// ones its own variables give.
TEST(GainsAttack, SelfContradictingFileIsRefused) {
  for (const bool chapter6 : {false, true}) {
    json j = json::parse(chapter6 ? Ch6() : Ch2());
    j["certificate"]["margins"]["passed"] = false;
    j["digest"] = concord::gains::ContentDigest(j.dump());
    std::string why;
    EXPECT_FALSE(Certified(chapter6, j.dump(), true, &why));
    EXPECT_NE(why.find("the file's own certificate says it failed"), std::string::npos) << why;

    j = json::parse(chapter6 ? Ch6() : Ch2());
    auto& blocks = j["certificate"]["margins"]["blocks"];
    blocks.begin().value() = blocks.begin().value().get<double>() + 0.25;
    j["digest"] = concord::gains::ContentDigest(j.dump());
    EXPECT_FALSE(Certified(chapter6, j.dump(), true, &why));
    EXPECT_NE(why.find("the file contradicts itself"), std::string::npos) << why;
  }
}

TEST(GainsFile, ExpectationsOfTheCallerAreChecked) {
  concord::gains::IsmcExpectation e;
  e.num_agents = 4;  // the file is for 6 agents
  auto r = concord::gains::ParseIsmcGains(Ch2(), e);
  EXPECT_EQ(r.status, GainsStatus::kMismatch);
  EXPECT_EQ(r.field, "/problem/num_agents");
  e = {};
  e.A = Eigen::MatrixXd(2, 2);
  e.A << -0.91, 0.7, 0.0, -0.725;  // the discretised reactor, not the printed (2.31)
  r = concord::gains::ParseIsmcGains(Ch2(), e);
  EXPECT_EQ(r.status, GainsStatus::kMismatch);
  EXPECT_EQ(r.field, "/certificate/plant/A");
  e = {};
  e.laplacian_eigenvalues = {1.0, 3.0, 5.0};  // a graph whose largest eigenvalue the certificate does not cover
  r = concord::gains::ParseIsmcGains(Ch2(), e);
  EXPECT_EQ(r.status, GainsStatus::kMismatch);
  EXPECT_EQ(r.field, "/certificate/laplacian_eigenvalues");
  e.laplacian_eigenvalues = {1.0, 1.0, 3.0, 3.0, 4.0};  // the ring of six: covered by {1, 4}
  r = concord::gains::ParseIsmcGains(Ch2(), e);
  EXPECT_TRUE(r.certified()) << r.message;

  concord::gains::LqrConsensusExpectation l;
  l.eigenvalues = Eigen::VectorXcd(2);
  l.eigenvalues << 1.0, 2.0;
  const auto q = concord::gains::ParseLqrConsensusGains(Ch6(), l);
  EXPECT_EQ(q.status, GainsStatus::kMismatch);
  EXPECT_EQ(q.field, "/certificate/eigenvalues_L_plus_B");
}

TEST(GainsFile, UnreadableFileIsAStatus) {
  const auto r = concord::gains::ReadIsmcGainsFile("/nonexistent/gains.json");
  EXPECT_EQ(r.status, GainsStatus::kUnreadable);
  EXPECT_NE(r.message.find("/nonexistent/gains.json"), std::string::npos);
  const auto d = concord::gains::ReadIsmcGainsFile(concord::testing::SourcePath("tests/gains"));
  EXPECT_EQ(d.status, GainsStatus::kUnreadable);
}

}  // namespace
