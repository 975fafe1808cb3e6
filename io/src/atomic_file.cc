#include "concord/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace concord::io {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& step, int error) {
  FailWrite(path, step, std::strerror(error));
}

// Beside the target (same folder, so the rename is atomic), hidden, unique per process and call.
std::filesystem::path TemporaryPath(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string name = ".";
  name.append(path.filename().string()).append(".tmp.").append(std::to_string(::getpid()));
  name.append(".").append(std::to_string(counter++));
  return dir / name;
}

int CreateExclusive(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, "create", errno);
  return fd;
}

// Flushes and closes `fd` (open on `tmp`), then renames `tmp` over `path`.
void FlushAndRename(int fd, const std::filesystem::path& tmp, const std::filesystem::path& path) {
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(path, "flush", error);
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(path, "close", error);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(path, "rename", error);
  }
}

}  // namespace

void FailWrite(const std::filesystem::path& path, const std::string& step, const std::string& reason) {
  throw std::runtime_error("cannot write '" + path.string() + "' (" + step + "): " + reason);
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path tmp = TemporaryPath(path);
  const int fd = CreateExclusive(tmp, path);
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      Fail(path, "write", error);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  FlushAndRename(fd, tmp, path);
}

std::filesystem::path CreateTemporaryBeside(const std::filesystem::path& path) {
  const std::filesystem::path tmp = TemporaryPath(path);
  ::close(CreateExclusive(tmp, path));
  return tmp;
}

void CommitTemporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(path, "flush", error);
  }
  FlushAndRename(fd, tmp, path);
}

}  // namespace concord::io
