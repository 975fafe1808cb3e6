#pragma once
// Making the folder an output goes into. A folder that cannot be made (a
// read-only parent, a full disk, a file of that name in the way) throws
// std::runtime_error naming what the folder is for, its path and the reason,
// so a run-time fault says why ("cannot create the results folder 'out':
// Permission denied"), not only that it happened.

#include <filesystem>
#include <string_view>

namespace concord::io {

// Creates `path` and its missing parents; `what` names the folder in the
// message ("results folder", "sweep folder", …).
void CreateOutputFolder(const std::filesystem::path& path, std::string_view what);

}  // namespace concord::io
