#include "base/read_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace improv {
namespace {

std::string too_large(std::size_t max_bytes) {
  return fmt::format("it is larger than {} MiB", max_bytes >> 20);
}

// Why a file of this kind and size cannot be read, or "" when it can.
std::string check(const struct stat& info, std::size_t max_bytes) {
  if (S_ISDIR(info.st_mode)) return "it is a folder";
  if (!S_ISREG(info.st_mode)) return "it is not a regular file";
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) return too_large(max_bytes);
  return "";
}

std::string system_reason(int error) {
  return error == ENOENT || error == ENOTDIR ? "no such file" : std::strerror(error);
}

}  // namespace

std::optional<std::string> read_file(const std::string& path, SourcePos at,
                                     Diagnostics& diagnostics, std::size_t max_bytes) {
  auto fail = [&](const std::string& reason) {
    diagnostics.error(at, fmt::format("cannot read {}: {}", path, reason));
    return std::nullopt;
  };
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return fail(system_reason(errno));
  if (std::string reason = check(info, max_bytes); !reason.empty()) return fail(reason);
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(system_reason(errno));
  // The file may have changed since stat: check what was opened, and read at most one byte more
  // than the limit, whatever its size says.
  std::string reason;
  std::string text;
  if (::fstat(fd, &info) != 0) {
    reason = system_reason(errno);
  } else if (reason = check(info, max_bytes); reason.empty()) {
    text.resize(static_cast<std::size_t>(info.st_size) + 1);
    std::size_t size = 0;
    while (size <= max_bytes) {
      if (size == text.size()) text.resize(std::min(text.size() * 2, max_bytes + 1));
      ssize_t n = ::read(fd, text.data() + size, text.size() - size);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        reason = system_reason(errno);
        break;
      }
      if (n == 0) break;
      size += static_cast<std::size_t>(n);
    }
    if (reason.empty() && size > max_bytes) reason = too_large(max_bytes);
    text.resize(size);
  }
  ::close(fd);
  if (!reason.empty()) return fail(reason);
  return text;
}

}  // namespace improv
