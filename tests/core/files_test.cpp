// blocksim/files.hpp: reading only regular files without blocking, output paths checked before
// the work, files that appear whole or not at all (a failed write leaves the target as it was
// and no temporary file), names of diagram-written files kept inside the output folder, and
// short printable excerpts for messages.
#include "blocksim/files.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blocksim/errors.hpp"
#include "test_support.hpp"

using namespace blocksim;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("blocksim_files_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A file size limit for the scope (SIGXFSZ ignored, so that writes fail with EFBIG).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) : handler_(std::signal(SIGXFSZ, SIG_IGN)) {
    getrlimit(RLIMIT_FSIZE, &before_);
    struct rlimit small = before_;
    small.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &small);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &before_);
    std::signal(SIGXFSZ, handler_);
  }

 private:
  struct rlimit before_ {};
  void (*handler_)(int);
};

}  // namespace

TEST(ReadRegularFile, RefusesWhatIsNotARegularFileWithoutBlocking) {
  const fs::path dir = fresh_dir("read");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string text;
  EXPECT_EQ(read_regular_file(fifo, 100, text), "it is a FIFO, not a regular file");
  EXPECT_EQ(read_regular_file("/dev/zero", 100, text), "it is a device, not a regular file");
  EXPECT_EQ(read_regular_file(dir.string(), 100, text), "it is a folder, not a regular file");
  EXPECT_EQ(read_regular_file("", 100, text), "the path is empty");
  EXPECT_EQ(read_regular_file(std::string("a\0b", 3), 100, text), "the path contains a NUL byte");
  { std::ofstream(dir / "big") << std::string(101, 'x'); }
  EXPECT_EQ(read_regular_file((dir / "big").string(), 100, text),
            "the file has 101 bytes, more than the limit of 100");
  EXPECT_EQ(read_regular_file((dir / "big").string(), 101, text), "");
  EXPECT_EQ(text.size(), 101u);
}

TEST(OutputPath, ProblemsAreFoundWithoutOpeningAnything) {
  const fs::path dir = fresh_dir("check");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(output_path_problem(fifo), "is a FIFO, not a regular file");
  EXPECT_EQ(output_path_problem("/dev/full"), "is a device, not a regular file");
  EXPECT_EQ(output_path_problem(dir.string()), "is a folder, not a regular file");
  EXPECT_EQ(output_path_problem(""), "the path is empty");
  EXPECT_EQ(output_path_problem("x/"), "names a folder, not a file");
  EXPECT_EQ(output_path_problem((dir / "none" / "r.csv").string()),
            "the folder \"" + (dir / "none").string() + "\" does not exist");
  { std::ofstream(dir / "file") << "x"; }
  EXPECT_EQ(output_path_problem((dir / "file" / "r.csv").string()),
            "\"" + (dir / "file").string() + "\" is not a folder");
  EXPECT_EQ(output_path_problem((dir / "file").string(), false), "exists");
  EXPECT_EQ(output_path_problem((dir / "file").string(), true), "");
  if (geteuid() != 0) {  // root writes anywhere
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_NE(output_path_problem((dir / "ro" / "r.csv").string()).find("is not writable"),
              std::string::npos);
  }
  EXPECT_THROW_MSG(check_output_path(fifo), Error, fifo + ": is a FIFO");  // one fragment
}

TEST(OutputFile, AppearsOnlyWhenCommitted) {
  const fs::path dir = fresh_dir("commit");
  const std::string path = (dir / "r.csv").string();
  {
    OutputFile f(path);
    f.write("hello\n");
    EXPECT_FALSE(fs::exists(path));  // only the temporary file so far
    EXPECT_EQ(entries(dir).size(), 1u);
    f.commit();
  }
  EXPECT_EQ(contents(path), "hello\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"r.csv"});
  {
    OutputFile f(path);  // replaces, but only when committed
    f.stream() << "new";
  }  // destroyed without commit: discarded
  EXPECT_EQ(contents(path), "hello\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"r.csv"});
  EXPECT_THROW_MSG(OutputFile(path, false), Error, "r.csv: exists");
  // A file made while ours was written is not replaced when overwriting is not allowed.
  const std::string late = (dir / "late.csv").string();
  OutputFile f(late, false);
  f.write("ours");
  { std::ofstream(late) << "theirs"; }
  EXPECT_THROW_MSG(f.commit(), Error, "made while this file was written");
  EXPECT_EQ(contents(late), "theirs");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"late.csv", "r.csv"}));
}

TEST(OutputFile, AFailedWriteLeavesTheTargetAsItWas) {
  const fs::path dir = fresh_dir("full");
  const std::string path = (dir / "r.csv").string();
  { std::ofstream(path) << "old"; }
  {
    const FileSizeLimit limit(1000);
    OutputFile f(path);
    // Buffered: the failure shows at a later write or at commit, with the system's reason.
    EXPECT_THROW_MSG(
        {
          for (int i = 0; i < 1000; ++i) f.write(std::string(100, 'x'));
          f.commit();
        },
        Error, path + ": cannot write: File too large", std::string("nothing was written"));
  }
  EXPECT_EQ(contents(path), "old");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"r.csv"});
  {
    const FileSizeLimit limit(1000);
    EXPECT_THROW_MSG(write_text_file(path, std::string(5000, 'y')), Error, "File too large");
  }
  EXPECT_EQ(contents(path), "old");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"r.csv"});
}

TEST(OutputName, StaysInsideTheOutputFolder) {
  EXPECT_EQ(relative_name_problem("a/b.csv"), "");
  EXPECT_EQ(relative_name_problem("/etc/passwd"), "is an absolute path");
  EXPECT_EQ(relative_name_problem("../x"), "goes up a folder (\"..\")");
  EXPECT_EQ(relative_name_problem("a/../../x"), "goes up a folder (\"..\")");
  EXPECT_EQ(relative_name_problem("a..b/x..csv"), "");  // dots in names are fine
  EXPECT_EQ(relative_name_problem(""), "is empty");
  EXPECT_EQ(relative_name_problem("."), "names no file");
  EXPECT_EQ(name_parts("./a//b/."), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(relative_name_problem(std::string("x\0.csv", 6)), "contains a NUL byte");
  const fs::path dir = fresh_dir("names"), outside = fresh_dir("names_outside");
  fs::create_directory(dir / "sub");
  EXPECT_EQ(resolve_output_name(dir.string(), "sub/r_{run}.csv", 7, false),
            (dir / "sub" / "r_7.csv").string());
  EXPECT_EQ(resolve_output_name(dir.string(), "./r.csv", 0, false), (dir / "r.csv").string());
  fs::create_directory_symlink(outside, dir / "link");
  EXPECT_THROW_MSG(resolve_output_name(dir.string(), "link/r.csv", 0, true), Error,
                   "is a symbolic link");
  EXPECT_THROW_MSG(resolve_output_name(dir.string(), "none/r.csv", 0, true), Error,
                   "no such folder");
  { std::ofstream(dir / "r.csv") << "x"; }
  EXPECT_THROW_MSG(resolve_output_name(dir.string(), "r.csv", 0, false), Error, "exists",
                   "--overwrite");
  EXPECT_NO_THROW(resolve_output_name(dir.string(), "r.csv", 0, true));
  EXPECT_THROW_MSG(resolve_output_name(dir.string(), "sub/.", 0, true), Error,
                   "is a folder, not a regular file");
  EXPECT_THROW_MSG(resolve_output_name((dir / "nowhere").string(), "r.csv", 0, true), Error,
                   "the output folder", "does not exist");
  EXPECT_TRUE(entries(outside).empty());
}

TEST(Excerpt, ShortAndPrintable) {
  EXPECT_EQ(excerpt("root:x:0:0:root:/root:/bin/bash"), "root:x:0:0:root:/root...");
  EXPECT_EQ(excerpt("a\tb\x01\xff"), "a?b??");
  EXPECT_EQ(excerpt("short"), "short");
  EXPECT_EQ(excerpt(std::string(1 << 20, 'x'), 10).size(), 10u);
}
