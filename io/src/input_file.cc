#include "concord/io/input_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "concord/io/input_error.h"
#include "concord/io/input_limits.h"

namespace concord::io {

std::string ReadInputFile(const std::string& path, const std::string& what) {
  const std::string head = "cannot read the " + what + " '" + path + "'";
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw InputError::At(path, head + ": " + (ec ? ec.message() : std::string("no such file")));
  if (std::filesystem::is_directory(st)) throw InputError::At(path, head + ": it is a folder");
  // Read at most one byte past the limit: a device that never ends (/dev/zero)
  // or a pipe is read as far as the limit, never further.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError::At(path, head + ": " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  bool failed = false;
  while (text.size() <= kMaxInputFileBytes) {
    const std::size_t got = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, got);
    if (got < sizeof buf) {
      failed = std::ferror(f) != 0;
      break;
    }
  }
  const int saved = errno;
  std::fclose(f);
  if (failed) throw InputError::At(path, head + ": " + std::strerror(saved));
  if (text.size() > kMaxInputFileBytes)
    throw InputError::At(path, head + ": larger than the limit of " + std::to_string(kMaxInputFileBytes >> 20) +
                                   " MiB for an input file (io::kMaxInputFileBytes)");
  return text;
}

namespace {

// Bytes of the UTF-8 sequence that `lead` starts (0: not a lead byte), and
// the smallest code point it may encode (no overlong forms).
int SequenceLength(unsigned char lead, unsigned* min_code) {
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return *min_code = 0x80, 2;
  if (lead >= 0xE0 && lead <= 0xEF) return *min_code = 0x800, 3;
  if (lead >= 0xF0 && lead <= 0xF4) return *min_code = 0x10000, 4;
  return 0;
}

}  // namespace

TextProblem FindTextProblem(std::string_view text) {
  TextProblem out;
  std::size_t line = 1, column = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      continue;
    }
    bool bad = false, control = false;
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
      bad = control = true;
    } else if (c >= 0x80) {
      unsigned min_code = 0;
      const int len = SequenceLength(c, &min_code);
      unsigned code = len == 2 ? c & 0x1F : len == 3 ? c & 0x0F : c & 0x07;
      bad = len == 0 || i + len > text.size();
      for (int k = 1; !bad && k < len; ++k) {
        const auto cont = static_cast<unsigned char>(text[i + k]);
        bad = (cont & 0xC0) != 0x80;
        code = (code << 6) | (cont & 0x3F);
      }
      bad = bad || code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF);
      if (!bad) i += len - 1;
    }
    if (bad) {
      out.found = true;
      out.control = control;
      out.line = line;
      out.column = column;
      out.byte = c;
      return out;
    }
  }
  return out;
}

std::string DescribeTextProblem(const TextProblem& b) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", b.byte);
  const std::string what = b.control ? std::string("control byte ") + hex + (b.byte == 0 ? " (NUL)" : "") +
                                           " (a text input holds no control bytes but tab, line feed and carriage "
                                           "return)"
                                     : std::string("byte ") + hex + " is not UTF-8 (a text input is UTF-8)";
  return "column " + std::to_string(b.column) + ": " + what;
}

void CheckText(std::string_view text, const std::string& source) {
  const TextProblem b = FindTextProblem(text);
  if (!b.found) return;
  const std::string where = source + ":" + std::to_string(b.line);
  throw InputError::At(where, where + ": " + DescribeTextProblem(b));
}

NestingScan ScanJsonNesting(std::string_view text, int limit) {
  NestingScan out;
  int depth = 0;
  std::size_t line = 1;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      ++depth;
      if (depth > out.depth) out.depth = depth;
      if (depth > limit && out.line_over_limit == 0) out.line_over_limit = line;
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    }
  }
  return out;
}

}  // namespace concord::io
