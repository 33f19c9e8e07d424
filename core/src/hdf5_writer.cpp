// Result files in HDF5 (.h5, .hdf5), through the HDF5 C library: the layout of the .npz (a
// float64 array "t" and one per signal, (rows,) or (rows, width)), chunked so that long runs
// read back in slices, optionally gzip-compressed, with the writer and the run's outcome as
// attributes of the root group. HDF5's own error printing is off while writing: its failures
// become blocksim Errors naming the file and HDF5's innermost reason.
#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <string>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/result.hpp"

#ifndef BLOCKSIM_VERSION
#define BLOCKSIM_VERSION "unknown"
#endif

namespace blocksim {
namespace {

// Elements per chunk: 512 KiB of float64, within HDF5's default 1 MiB chunk cache.
constexpr hsize_t kChunkElements = 65536;

// Rows per chunk: at most kChunkElements elements, split evenly (a last chunk is stored whole,
// so 1,000,001 rows are 16 chunks of 62,501, not 15 of 65,536 and one mostly empty).
hsize_t chunk_rows(hsize_t rows, hsize_t width) {
  const hsize_t most = std::max<hsize_t>(1, kChunkElements / width);
  const hsize_t chunks = (rows + most - 1) / most;
  return (rows + chunks - 1) / chunks;
}

// Turns off HDF5's automatic error printing for this thread, and restores it.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The most specific message on HDF5's error stack (e.g. the system's reason for a failed
// open), or "".
std::string innermost_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &reason);
  return reason;
}

// An HDF5 identifier closed by its own close function.
class Id {
 public:
  Id(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now; false when closing failed (for a file: the final flush).
  bool close() {
    const herr_t status = close_(id_);
    id_ = -1;
    return status >= 0;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// An HDF5 file built in memory (the core driver, no backing store), then written whole
// through an OutputFile: HDF5 itself never touches the disk, so a full disk or a file size
// limit is a failed write of ours (nothing left behind), not a failure inside HDF5's cached
// state that its shutdown at exit would trip over.
class Hdf5File {
 public:
  Hdf5File(const std::string& path, std::size_t expected_bytes)
      : path_(path), file_(create(expected_bytes), H5Fclose) {
    if (!file_.ok()) fail("cannot create the file in memory", "");
  }

  // A float64 dataset of shape (rows,) or (rows, width) from row-major `data`; a name with '/'
  // ("sub/block.port") is a dataset inside groups, created as needed.
  void dataset(const std::string& name, const double* data, std::size_t rows, int width,
               int gzip_level) {
    const hsize_t dims[2] = {rows, static_cast<hsize_t>(width)};
    const int rank = width == 1 ? 1 : 2;
    Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    Id create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    Id link(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    check(space.ok() && create.ok() && link.ok() &&
              H5Pset_create_intermediate_group(link.get(), 1) >= 0,
          "cannot describe dataset \"" + name + "\"");
    if (rows > 0) {  // a chunk may not exceed a fixed dimension: an empty dataset is contiguous
      const hsize_t chunk[2] = {chunk_rows(rows, dims[1]), dims[1]};
      check(H5Pset_chunk(create.get(), rank, chunk) >= 0 &&
                (gzip_level == 0 || (H5Pset_shuffle(create.get()) >= 0 &&
                                     H5Pset_deflate(create.get(), gzip_level) >= 0)),
            "cannot set up the chunks of dataset \"" + name + "\"");
    }
    Id set(H5Dcreate2(file_.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), link.get(),
                      create.get(), H5P_DEFAULT),
           H5Dclose);
    check(set.ok(), "cannot create dataset \"" + name + "\"");
    if (rows > 0)
      check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0,
            "cannot write dataset \"" + name + "\"", "out of memory?");
    check(set.close(), "cannot write dataset \"" + name + "\"", "");
  }

  // A UTF-8 string attribute of the root group.
  void attribute(const std::string& name, const std::string& value) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(type.ok() && H5Tset_size(type.get(), H5T_VARIABLE) >= 0 &&
              H5Tset_cset(type.get(), H5T_CSET_UTF8) >= 0,
          "cannot describe attribute \"" + name + "\"");
    const char* text = value.c_str();
    write_attribute(name, type.get(), type.get(), &text);
  }
  void attribute(const std::string& name, int value) {
    write_attribute(name, H5T_STD_I32LE, H5T_NATIVE_INT, &value);
  }

  // Writes the file's image to path() and closes it in HDF5.
  void close() {
    check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL) >= 0, "cannot finish the file");
    const ssize_t size = H5Fget_file_image(file_.get(), nullptr, 0);
    check(size > 0, "cannot finish the file");
    std::string image(static_cast<std::size_t>(size), '\0');
    check(H5Fget_file_image(file_.get(), image.data(), image.size()) == size,
          "cannot finish the file");
    check(file_.close(), "cannot finish the file");
    OutputFile out(path_);
    out.write(image);
    out.commit();
  }

 private:
  void write_attribute(const std::string& name, hid_t file_type, hid_t memory_type,
                       const void* value) {
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id attr(H5Acreate2(file_.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose);
    check(attr.ok() && H5Awrite(attr.get(), memory_type, value) >= 0,
          "cannot write attribute \"" + name + "\"");
  }
  void check(bool ok, const std::string& what, const std::string& hint = "") const {
    if (!ok) fail(what, hint);
  }
  static hid_t create(std::size_t expected_bytes) {
    Id access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // The image grows in steps of `increment`: about the expected size, within [64 KiB, 64 MiB].
    const std::size_t increment =
        std::clamp<std::size_t>(expected_bytes + (64u << 10), 64u << 10, 64u << 20);
    if (!access.ok() || H5Pset_fapl_core(access.get(), increment, 0) < 0) return -1;
    // Names only tell HDF5's open files apart: no file of that name is made.
    static std::atomic<unsigned long> counter{0};
    const std::string name = "blocksim-memory-" + std::to_string(counter++) + ".h5";
    return H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
  }
  [[noreturn]] void fail(const std::string& what, const std::string& hint) const {
    const std::string reason = innermost_reason();
    throw Error(path_ + ": " + what + (reason.empty() ? "" : " (HDF5: " + reason + ")"), hint);
  }

  QuietErrors quiet_;  // first: HDF5 stays quiet until the file is closed
  std::string path_;
  Id file_;
};

}  // namespace

bool has_hdf5() { return true; }

void Result::write_hdf5(const std::string& path, int gzip_level) const {
  if (gzip_level < 0 || gzip_level > 9)
    throw ParamError("gzip_level",
                     "must be 0 (no compression) to 9, got " + std::to_string(gzip_level));
  check_output_path(path);  // before the work
  std::size_t values = t.size();
  for (const Series& s : series) values += s.data.size();
  Hdf5File f(path, 8 * values);
  f.attribute("created_by", std::string("blocksim ") + BLOCKSIM_VERSION);
  f.attribute("ok", ok ? 1 : 0);
  if (!ok) f.attribute("error", error);
  f.dataset("t", t.data(), t.size(), 1, gzip_level);
  for (const Series& s : series) f.dataset(s.name, s.data.data(), t.size(), s.width, gzip_level);
  f.close();
}

}  // namespace blocksim
