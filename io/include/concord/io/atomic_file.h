#pragma once
// Writing an output file so that it is either complete or absent: the text
// goes to a temporary file beside it, which is flushed to disk and then
// renamed over `path`. A write that fails (a read-only folder, a full disk,
// a file-size limit: EACCES, ENOSPC, EFBIG) removes the temporary file and
// throws std::runtime_error naming the path and the reason; whatever was at
// `path` before is left as it was.

#include <filesystem>
#include <string>
#include <string_view>

namespace concord::io {

void WriteFileAtomically(const std::filesystem::path& path, std::string_view text);

// The same protocol in two halves, for a writer that must let a library
// open the file by name (the MAT writer, concord/mat/mat_file.h):
//
// CreateTemporaryBeside creates an empty file beside `path` (same folder,
// so the rename is atomic; hidden, ".NAME.tmp.PID.N", unique per process
// and call) and returns its path; it throws std::runtime_error like
// WriteFileAtomically ("cannot write 'PATH' (create): Permission denied").
std::filesystem::path CreateTemporaryBeside(const std::filesystem::path& path);
// CommitTemporary flushes `tmp` to disk and renames it over `path`; on
// failure it removes `tmp` and throws std::runtime_error naming `path`.
void CommitTemporary(const std::filesystem::path& tmp, const std::filesystem::path& path);
// Fail throws that std::runtime_error: "cannot write 'PATH' (STEP): REASON".
[[noreturn]] void FailWrite(const std::filesystem::path& path, const std::string& step, const std::string& reason);

}  // namespace concord::io
