#pragma once
// Reading an input file whole, with the checks every reader shares.

#include <string>
#include <string_view>

namespace concord::io {

// The bytes of the file at `path`. Throws InputError (field: the path) when
// it is missing, not a regular file, unreadable, or larger than
// kMaxInputFileBytes; `what` names it in the message ("problem file").
std::string ReadInputFile(const std::string& path, const std::string& what);

// Where `text` holds what no text reader accepts: NUL or another control
// byte (0x01–0x1F except tab, line feed and carriage return, and 0x7F), or a
// byte sequence that is not UTF-8.
struct TextProblem {
  bool found = false;
  bool control = false;    // a control byte; else invalid UTF-8
  std::size_t line = 0;    // 1-based
  std::size_t column = 0;  // 1-based, in bytes
  unsigned char byte = 0;
};
TextProblem FindTextProblem(std::string_view text);
// "column 12: control byte 0x00 (NUL) (…)", for a problem found.
std::string DescribeTextProblem(const TextProblem& problem);
// Throws InputError (field "SOURCE:LINE") naming the byte when there is one.
void CheckText(std::string_view text, const std::string& source);

// The deepest nesting of arrays and objects in JSON text (strings skipped),
// and the line where it first exceeds `limit` (0 when it does not). Linear,
// no recursion: safe on any input.
struct NestingScan {
  int depth = 0;
  std::size_t line_over_limit = 0;
};
NestingScan ScanJsonNesting(std::string_view text, int limit);

}  // namespace concord::io
