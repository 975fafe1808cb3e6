#include "concord/io/output_folder.h"

#include <stdexcept>
#include <string>
#include <system_error>

namespace concord::io {

void CreateOutputFolder(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (!ec && std::filesystem::is_directory(path, ec)) return;
  const std::string reason = ec ? ec.message() : "a file of that name is in the way";
  throw std::runtime_error("cannot create the " + std::string(what) + " '" + path.string() + "': " + reason);
}

}  // namespace concord::io
