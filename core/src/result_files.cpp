// Result files by extension: CSV and JSON (result.cpp), Parquet (the table writer), HDF5
// (hdf5_writer.cpp) and NumPy's .npz, written here without dependencies: binary formats for
// long runs (a 20-million-sample run is a 500 MB CSV, a 160 MB .npz per signal).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"
#include "blocksim/table.hpp"

namespace blocksim {
namespace {

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// --- .npz: a ZIP archive of .npy arrays, stored (no compression) ---

std::uint32_t crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xFFFF);
  put16(out, v >> 16);
}

// One .npy file (format 1.0): float64, little-endian, C order, shape (rows,) or (rows, width).
std::string npy(const double* data, std::size_t rows, int width) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + (width == 1 ? "," : ", " + std::to_string(width)) +
                       "), }";
  const std::size_t unpadded = 10 + header.size() + 1;  // magic, version, length, header, \n
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  put16(out, static_cast<std::uint32_t>(header.size()));
  out += header;
  const std::size_t n = rows * static_cast<std::size_t>(width);
  out.reserve(out.size() + n * 8);
  for (std::size_t i = 0; i < n; ++i) {  // little-endian whatever the host
    std::uint64_t bits;
    std::memcpy(&bits, data + i, 8);
    for (int k = 0; k < 8; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xFF);
  }
  return out;
}

class ZipWriter {
 public:
  explicit ZipWriter(const std::string& path) : path_(path), f_(path, std::ios::binary) {
    if (!f_) throw Error(path + ": cannot open for writing", "check that the folder exists");
  }
  void add(const std::string& name, const std::string& bytes) {
    if (bytes.size() >= 0xFFFFFFFFu || offset_ >= 0xFFFFFFFFu - bytes.size() - 100)
      throw Error(path_ + ": an array of more than 4 GiB does not fit a .npz without ZIP64",
                  "write .parquet instead, or log fewer samples");
    const std::uint32_t crc = crc32(bytes);
    std::string local;
    put32(local, 0x04034b50);
    put16(local, 20);    // version needed
    put16(local, 0);     // flags
    put16(local, 0);     // stored
    put16(local, 0);     // time
    put16(local, 0x21);  // date: 1980-01-01
    put32(local, crc);
    put32(local, static_cast<std::uint32_t>(bytes.size()));
    put32(local, static_cast<std::uint32_t>(bytes.size()));
    put16(local, static_cast<std::uint32_t>(name.size()));
    put16(local, 0);
    local += name;
    f_ << local << bytes;
    put32(central_, 0x02014b50);
    put16(central_, 20);            // made by
    central_.append(local, 4, 26);  // the local header's fields from "version needed" on
    put16(central_, 0);             // comment length
    put16(central_, 0);             // disk
    put16(central_, 0);             // internal attributes
    put32(central_, 0);             // external attributes
    put32(central_, static_cast<std::uint32_t>(offset_));
    central_ += name;
    offset_ += local.size() + bytes.size();
    ++entries_;
  }
  void finish() {
    std::string end;
    put32(end, 0x06054b50);
    put16(end, 0);
    put16(end, 0);
    put16(end, entries_);
    put16(end, entries_);
    put32(end, static_cast<std::uint32_t>(central_.size()));
    put32(end, static_cast<std::uint32_t>(offset_));
    put16(end, 0);
    f_ << central_ << end;
    f_.flush();
    if (!f_) throw Error(path_ + ": write failed", "is the disk full?");
  }

 private:
  std::string path_;
  std::ofstream f_;
  std::string central_;
  std::uint64_t offset_ = 0;
  std::uint32_t entries_ = 0;
};

}  // namespace

void check_result_path(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path + ": is a folder, not a file",
                "give a file name in it, e.g. " +
                    (path.empty() || path.back() == '/' ? path : path + "/") + "results.csv");
  const std::string ext = extension(path);
  if (ext != ".csv" && ext != ".json" && ext != ".parquet" && ext != ".npz" && ext != ".h5" &&
      ext != ".hdf5")
    throw ParamError("out", "unknown results format \"" + (ext.empty() ? path : ext) + "\"",
                     "the extension chooses it: .csv, .json, .parquet (binary, columns), .npz "
                     "(NumPy arrays) or .h5/.hdf5 (HDF5 datasets)");
  if ((ext == ".h5" || ext == ".hdf5") && !has_hdf5())
    throw ParamError("out", "this blocksim was built without HDF5 (as wheels are)",
                     "write .npz or .parquet (binary too), or .h5 from Python with h5py "
                     "installed: result.write(\"" +
                         path + "\")");
}

void Result::write(const std::string& path) const {
  check_result_path(path);
  const std::string ext = extension(path);
  if (ext == ".parquet") return write_parquet(path);
  if (ext == ".npz") return write_npz(path);
  if (ext == ".h5" || ext == ".hdf5") return write_hdf5(path);
  if (ext == ".csv") return write_csv(path);
  std::ofstream f(path);
  if (!f) throw Error(path + ": cannot open for writing", "check that the folder exists");
  write_json(f);
  if (!f) throw Error(path + ": write failed");
}

void Result::write_npz(const std::string& path) const {
  ZipWriter zip(path);
  zip.add("t.npy", npy(t.data(), t.size(), 1));
  for (const Series& s : series) zip.add(s.name + ".npy", npy(s.data.data(), t.size(), s.width));
  zip.finish();
}

void Result::write_parquet(const std::string& path) const {
  std::vector<TableColumn> columns;
  columns.push_back({"t", false, t, {}});
  for (const Series& s : series)
    for (int k = 0; k < s.width; ++k) {
      TableColumn c{s.width == 1 ? s.name : s.name + "[" + std::to_string(k) + "]", false, {}, {}};
      c.numbers.reserve(t.size());
      for (std::size_t i = 0; i < t.size(); ++i) c.numbers.push_back(s.data[i * s.width + k]);
      columns.push_back(std::move(c));
    }
  blocksim::write_parquet(path, columns);
}

}  // namespace blocksim
