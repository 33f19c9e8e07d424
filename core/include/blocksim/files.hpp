// The one way blocksim opens files for users (docs/diagram-format.md, "Security"): every input
// and output path of the CLI, Python, blocks and the ensemble goes through these.
//
// Reading: regular files only, opened without blocking (a FIFO cannot hang it), size checked
// before reading. Writing: checked before the run, written to a temporary file beside the
// target and renamed over it only when every byte is written, flushed and closed (no half
// files); each failure names the path and the system's reason. Files a diagram writes (ToFile)
// are named relative to the output folder the user chose and stay inside it.
#pragma once

#include <cstddef>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace blocksim {

// Reads a whole regular file into `text`, refusing anything else before blocking on it or
// reading more than `limit` bytes. Returns "" on success, else the reason.
std::string read_regular_file(const std::string& path, std::size_t limit, std::string& text);

// Why `path` is not an existing, non-empty regular file, or "" when it is; looks without
// opening (for libraries handed to dlopen, which would block on a FIFO).
std::string regular_file_problem(const std::string& path);

// Why `path` cannot be written, or "" when it can: empty, a NUL byte, a folder, a FIFO, device
// or socket, a missing or unwritable folder, or an existing file when `overwrite` is false.
// Opens nothing (a FIFO is only looked at).
std::string output_path_problem(const std::string& path, bool overwrite = true);
// Throws Error("PATH: problem", hint) when output_path_problem() finds one.
void check_output_path(const std::string& path, bool overwrite = true);

// A file that appears whole or not at all. Bytes go to a temporary file in the target's folder
// (so that the final rename is atomic); commit() flushes, syncs, closes and renames it over the
// target. Destroyed without commit() (an error, an exception), the temporary file is removed
// and the target is left as it was.
class OutputFile {
 public:
  // Checks the target (check_output_path) and creates the temporary file; throws Error.
  explicit OutputFile(std::string path, bool overwrite = true);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // A buffered stream into the temporary file; a failed write (a full disk) sets badbit, and
  // commit() reports the system's reason.
  std::ostream& stream();
  // Writes through stream(), throwing Error(path: reason) at the first failure.
  void write(std::string_view bytes);
  // For libraries that open files by name (HDF5): the temporary file, created empty. Write it
  // through the library, close it there, then commit().
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  // Makes the file appear at path(); throws Error (and removes the temporary file) on failure.
  void commit();
  // Removes the temporary file; path() is left as it was.
  void discard();

 private:
  class Buffer;
  void fail(const std::string& what, int error);
  std::string path_, temp_;
  bool overwrite_;
  int fd_ = -1;
  int error_ = 0;  // the first failed write's errno
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

// Writes `text` as the whole file at `path` through an OutputFile; throws Error.
void write_text_file(const std::string& path, std::string_view text, bool overwrite = true);

// The components of a slash-separated name, without empty and "." ones ("./a//b" -> a, b): how
// names of diagram-written files are compared and walked.
std::vector<std::string> name_parts(const std::string& name);

// Files a diagram writes are named relative to the run's output folder. Why `name` is not such
// a name, or "": empty, a NUL byte, an absolute path, a ".." component, or a trailing "/".
std::string relative_name_problem(const std::string& name);
// The path of diagram-written file `name` for one run: out_dir/name, "{run}" in it replaced by
// `run_index`. Throws Error (a problem with what the user controls: the name, the folders
// under out_dir) when it would leave out_dir (a symbolic link on the way), a folder on the way
// is missing or not a folder, the file exists and `overwrite` is false, or it is not a regular
// file.
std::string resolve_output_name(const std::string& out_dir, const std::string& name, long run_index,
                                bool overwrite);

// At most `max` characters of `text` for a message, each byte outside printable ASCII as '?',
// "..." when cut: what a message may quote of a file it did not write.
std::string excerpt(std::string_view text, std::size_t max = 24);

}  // namespace blocksim
