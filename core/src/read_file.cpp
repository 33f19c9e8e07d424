#include "read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace blocksim {

// Reads a whole regular file, refusing anything else before blocking on it or reading more
// than `limit` bytes. Returns "" on success, else the reason.
std::string read_regular_file(const std::string& path, std::size_t limit, std::string& text) {
  if (path.find('\0') != std::string::npos) return "the path contains a NUL byte";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the open file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::string("cannot read it: ") + std::strerror(errno);
  if (S_ISDIR(st.st_mode)) return "it is a directory, not a file";
  if (!S_ISREG(st.st_mode)) return "it is not a regular file (a FIFO, device or socket)";
  if (static_cast<std::size_t>(st.st_size) > limit)
    return "the file has " + std::to_string(st.st_size) + " bytes, more than the limit of " +
           std::to_string(limit);
  text.clear();
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::string("cannot read it: ") + std::strerror(errno);
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > limit)  // grew while we read
      return "the file has more than the limit of " + std::to_string(limit) + " bytes";
    text.append(buf, static_cast<std::size_t>(n));
  }
  return "";
}

}  // namespace blocksim
