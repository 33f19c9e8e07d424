#include "blocksim/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <streambuf>
#include <vector>

#include "blocksim/errors.hpp"

namespace blocksim {
namespace {

std::string reason(int error) { return std::strerror(error); }

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// What a file of this type is, for messages.
std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

std::atomic<unsigned long> temp_counter{0};

}  // namespace

std::string read_regular_file(const std::string& path, std::size_t limit, std::string& text) {
  if (path.empty()) return "the path is empty";
  if (path.find('\0') != std::string::npos) return "the path contains a NUL byte";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the open file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return reason(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return "cannot read it: " + reason(errno);
  if (!S_ISREG(st.st_mode)) return "it is " + kind_of(st.st_mode) + ", not a regular file";
  if (static_cast<std::size_t>(st.st_size) > limit)
    return "the file has " + std::to_string(st.st_size) + " bytes, more than the limit of " +
           std::to_string(limit);
  text.clear();
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "cannot read it: " + reason(errno);
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > limit)  // grew while we read
      return "the file has more than the limit of " + std::to_string(limit) + " bytes";
    text.append(buf, static_cast<std::size_t>(n));
  }
  return "";
}

std::string regular_file_problem(const std::string& path) {
  if (path.empty()) return "the path is empty";
  if (path.find('\0') != std::string::npos) return "the path contains a NUL byte";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return reason(errno);
  if (!S_ISREG(st.st_mode)) return "it is " + kind_of(st.st_mode) + ", not a regular file";
  if (st.st_size == 0) return "the file is empty";
  return "";
}

std::string output_path_problem(const std::string& path, bool overwrite) {
  if (path.empty()) return "the path is empty";
  if (path.find('\0') != std::string::npos) return "the path contains a NUL byte";
  if (path.back() == '/') return "names a folder, not a file";
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    // A symbolic link the user named is replaced, like any file, by the rename; what it points
    // to is left alone. Anything else but a regular file would take or block the bytes.
    if (S_ISLNK(st.st_mode)) {
      if (!overwrite) return "exists (a symbolic link)";
    } else if (!S_ISREG(st.st_mode)) {
      return "is " + kind_of(st.st_mode) + ", not a regular file";
    } else if (!overwrite) {
      return "exists";
    }
  } else if (errno != ENOENT && errno != ENOTDIR) {  // ENOTDIR: said below, about the folder
    return reason(errno);
  }
  const std::string folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0)
    return errno == ENOENT ? "the folder \"" + excerpt(folder, 200) + "\" does not exist"
                           : "the folder: " + reason(errno);
  if (!S_ISDIR(st.st_mode)) return "\"" + excerpt(folder, 200) + "\" is not a folder";
  if (::access(folder.c_str(), W_OK) != 0)
    return "the folder \"" + excerpt(folder, 200) + "\" is not writable: " + reason(errno);
  return "";
}

void check_output_path(const std::string& path, bool overwrite) {
  const std::string why = output_path_problem(path, overwrite);
  if (why.empty()) return;
  throw Error(excerpt(path, 200) + ": " + why,
              why.rfind("exists", 0) == 0 ? "choose another name, or allow overwriting it" : "");
}

// The stream's buffer: 64 KiB, written to the file descriptor with every write checked.
class OutputFile::Buffer : public std::streambuf {
 public:
  Buffer(int fd, int& error) : fd_(fd), error_(error) { setp(buf_, buf_ + sizeof buf_); }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (error_ == 0) error_ = n < 0 ? errno : ENOSPC;
        setp(buf_, buf_ + sizeof buf_);  // dropped: the file is failed anyway
        return false;
      }
      p += n;
    }
    setp(buf_, buf_ + sizeof buf_);
    return error_ == 0;
  }
  int fd_;
  int& error_;
  char buf_[1 << 16];
};

OutputFile::OutputFile(std::string path, bool overwrite)
    : path_(std::move(path)), overwrite_(overwrite) {
  check_output_path(path_, overwrite_);
  const std::string folder = folder_of(path_);
  const std::string base = path_.substr(path_.find_last_of('/') + 1);
  // O_EXCL + O_NOFOLLOW: a name someone placed there in advance is never followed or reused.
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temp_ = (folder == "." && path_.find('/') == std::string::npos ? "" : folder + "/") + "." +
            base + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter++);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) {
    const int e = errno;
    temp_.clear();
    throw Error(excerpt(path_, 200) + ": cannot create a file in its folder: " + reason(e), "");
  }
  buffer_ = std::make_unique<Buffer>(fd_, error_);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

OutputFile::~OutputFile() { discard(); }

std::ostream& OutputFile::stream() { return *stream_; }

void OutputFile::write(std::string_view bytes) {
  stream_->write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!*stream_) fail("cannot write", error_ ? error_ : EIO);
}

void OutputFile::fail(const std::string& what, int error) {
  discard();
  throw Error(excerpt(path_, 200) + ": " + what + ": " + reason(error),
              error == ENOSPC || error == EFBIG || error == EDQUOT
                  ? "free some space (or raise the file size limit); nothing was written"
                  : "nothing was written");
}

void OutputFile::commit() {
  if (temp_.empty()) throw Error(excerpt(path_, 200) + ": already closed", "");
  stream_->flush();
  if (error_ != 0 || !*stream_) fail("cannot write", error_ ? error_ : EIO);
  // Synced before the rename: after a crash the target is the old file or the whole new one.
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("cannot write", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("cannot close", errno);
  if (overwrite_) {
    if (::rename(temp_.c_str(), path_.c_str()) != 0) fail("cannot rename into place", errno);
  } else {
    // link() fails with EEXIST where rename() would replace a file made in the meantime.
    if (::link(temp_.c_str(), path_.c_str()) != 0) {
      const int e = errno;
      fail(e == EEXIST ? "exists (made while this file was written)" : "cannot create", e);
    }
    ::unlink(temp_.c_str());
  }
  temp_.clear();
}

void OutputFile::discard() {
  stream_.reset();
  buffer_.reset();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
}

void write_text_file(const std::string& path, std::string_view text, bool overwrite) {
  OutputFile f(path, overwrite);
  f.write(text);
  f.commit();
}

std::vector<std::string> name_parts(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto slash = name.find('/', start);
    std::string part = name.substr(start, slash == std::string::npos ? slash : slash - start);
    if (!part.empty() && part != ".") parts.push_back(std::move(part));
    if (slash == std::string::npos) return parts;
    start = slash + 1;
  }
}

std::string relative_name_problem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.find('\0') != std::string::npos) return "contains a NUL byte";
  if (name[0] == '/') return "is an absolute path";
  if (name.back() == '/') return "names a folder, not a file";
  const auto parts = name_parts(name);
  if (parts.empty()) return "names no file";
  for (const std::string& part : parts)
    if (part == "..") return "goes up a folder (\"..\")";
  return "";
}

std::string resolve_output_name(const std::string& out_dir, const std::string& name, long run_index,
                                bool overwrite) {
  const std::string why = relative_name_problem(name);
  const std::string shown = "\"" + excerpt(name, 200) + "\"";
  if (!why.empty())
    throw Error(shown + " " + why,
                "files a diagram writes are named relative to the output folder (--out-dir, "
                "out_dir=), without \"..\"");
  std::string rel = name;
  for (auto at = rel.find("{run}"); at != std::string::npos; at = rel.find("{run}", at))
    rel.replace(at, 5, std::to_string(run_index));
  const std::string root = out_dir.empty() ? "." : out_dir;
  struct stat st {};
  const bool exists = ::stat(root.c_str(), &st) == 0;
  if (!exists || !S_ISDIR(st.st_mode))
    throw Error("the output folder \"" + excerpt(root, 200) + "\" " +
                    (exists            ? "is not a folder"
                     : errno == ENOENT ? "does not exist"
                                       : reason(errno)),
                "create it first");
  // Every folder below out_dir, and the file, must be what it says: no symbolic link may lead
  // the write elsewhere.
  std::string path = root;
  const auto parts = name_parts(rel);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    path += "/" + parts[i];
    const bool last = i + 1 == parts.size();
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno == ENOENT && last) break;  // a new file
      throw Error(shown + ": \"" + excerpt(path, 200) +
                      "\": " + (errno == ENOENT ? "no such folder" : reason(errno)),
                  "create the folder in the output folder first");
    }
    if (S_ISLNK(st.st_mode))
      throw Error(shown + ": \"" + excerpt(path, 200) + "\" is a symbolic link",
                  "files a diagram writes stay in the output folder; links could lead elsewhere");
    if (!last && !S_ISDIR(st.st_mode))
      throw Error(shown + ": \"" + excerpt(path, 200) + "\" is not a folder", "");
    if (last) {
      if (!S_ISREG(st.st_mode))
        throw Error(shown + ": \"" + excerpt(path, 200) + "\" is " + kind_of(st.st_mode) +
                        ", not a regular file",
                    "");
      if (!overwrite)
        throw Error(shown + ": \"" + excerpt(path, 200) + "\" exists",
                    "allow replacing files the diagram writes (--overwrite, overwrite=True), or "
                    "choose another output folder");
    }
  }
  return path;
}

std::string excerpt(std::string_view text, std::size_t max) {
  const bool cut = text.size() > max;
  std::string out(text.substr(0, cut ? (max > 3 ? max - 3 : max) : text.size()));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return cut ? out + "..." : out;
}

}  // namespace blocksim
