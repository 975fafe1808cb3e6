#pragma once
// The gains file (docs/gains_format.md): JSON written by `concord design -o`
// and read by every user of offline gains — the command line, the scenario
// runners, the examples, an embedding program. This is its one reader, and
// the one formatter the design side's writer uses.
//
// The reader refuses, with a status and a message naming the field as a
// JSON pointer ("/gains/K/0/1"):
//   * a file that cannot be read, or is not one JSON object;
//   * "schema" other than "concord.gains";
//   * "schema_version" of another major version (a newer one: "written by a
//     newer Concord"); unknown fields, unless the file's minor version is
//     newer than this reader's (then they are ignored);
//   * "controller_kind" other than the caller's;
//   * a missing field, a field of the wrong type, a matrix of the wrong size
//     (against the file's own dimensions and the caller's), a non-finite number;
//   * gains for another system than the caller's (plant, graph);
//   * a certificate that does not certify the stored gains, re-checked here
//     without a solver (gains.h: CheckCertificate).
//   * margins stated in the file that are not the ones the re-check computes
//     (a file that contradicts itself);
//   * content that is not what was written: "digest" is a hash of the rest
//     (ContentDigest), so an edit anywhere, provenance included, is refused
//     unless the digest is computed again — and then the re-check stands.
// So `certified()` is true only when every check passed. Nothing here
// throws; nothing here runs inside a control step.

#include <string>
#include <string_view>

#include "concord/gains/gains.h"

namespace concord::gains {

inline constexpr const char* kSchemaName = "concord.gains";
inline constexpr int kSchemaMajor = 3;
inline constexpr int kSchemaMinor = 0;
inline constexpr const char* kIsmcKind = "ismc_event_triggered";  // Chapter 2
inline constexpr const char* kLqrConsensusKind = "lqr_zbf_qp";    // Chapter 6

enum class GainsStatus {
  kOk,
  kUnreadable,          // the file cannot be opened or read
  kNotJson,             // not one JSON object
  kWrongSchema,         // "schema" is not "concord.gains"
  kUnsupportedVersion,  // another major schema_version
  kWrongKind,           // controller_kind is not the caller's
  kMissingField,
  kUnknownField,
  kWrongType,
  kWrongSize,
  kNonFinite,
  kMismatch,           // the gains are for another system than the caller's
  kCertificateFailed,  // the stored certificate does not certify the stored gains, or contradicts them
  kDigestMismatch,     // the content is not what was written (the digest differs)
};
const char* GainsStatusWord(GainsStatus s);  // "ok", "unreadable", "not_json", …

template <class Gains>
struct GainsReadResult {
  GainsStatus status = GainsStatus::kUnreadable;
  std::string field;    // JSON pointer of the offending field ("" = the whole file)
  std::string message;  // one line, naming the field, the value and the rule
  Gains gains;          // complete when status is kOk (or kCertificateFailed)
  CertificateCheck certificate;
  bool certified() const { return status == GainsStatus::kOk && certificate.passed; }
};

GainsReadResult<IsmcGains> ReadIsmcGainsFile(const std::string& path, const IsmcExpectation& expect = {});
GainsReadResult<IsmcGains> ParseIsmcGains(std::string_view text, const IsmcExpectation& expect = {});
GainsReadResult<LqrConsensusGains> ReadLqrConsensusGainsFile(const std::string& path,
                                                             const LqrConsensusExpectation& expect = {});
GainsReadResult<LqrConsensusGains> ParseLqrConsensusGains(std::string_view text,
                                                          const LqrConsensusExpectation& expect = {});

// The digest a file with this text must carry ("fnv1a64:…" of the canonical
// JSON of everything but "digest"; docs/gains_format.md); "" when the text is
// not JSON.
std::string ContentDigest(std::string_view text);

// The file's text (JSON, 2-space indent, numbers to full precision, so that
// reading it back gives the same doubles).
std::string FormatGains(const IsmcGains& g);
std::string FormatGains(const LqrConsensusGains& g);

}  // namespace concord::gains
