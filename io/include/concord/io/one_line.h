#pragma once
// Messages on one line: every control byte of `text` escaped (\n, \r, \t,
// others as \xNN), so a raw value echoed in a message never breaks the
// command line's one-line stderr contract.

#include <string>
#include <string_view>

namespace concord::io {

std::string OneLine(std::string_view text);

}  // namespace concord::io
