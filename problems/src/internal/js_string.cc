#include "internal/js_string.h"

namespace concord::problems::internal {

std::string JsString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '<') {  // never "</script>" inside a script
      out += "\\u003c";
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

}  // namespace concord::problems::internal
