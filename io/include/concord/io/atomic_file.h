#pragma once
// Writing an output file so that it is either complete or absent: the text
// goes to a temporary file beside it, which is flushed to disk and then
// renamed over `path`. A write that fails (a read-only folder, a full disk,
// a file-size limit: EACCES, ENOSPC, EFBIG) removes the temporary file and
// throws std::runtime_error naming the path and the reason; whatever was at
// `path` before is left as it was.

#include <filesystem>
#include <string_view>

namespace concord::io {

void WriteFileAtomically(const std::filesystem::path& path, std::string_view text);

}  // namespace concord::io
