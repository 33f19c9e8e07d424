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
#include "blocksim/files.hpp"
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
// Each array is written from the result's own buffer: its CRC is computed first (slicing by 8,
// about 8 bytes per table step), so nothing is copied and the file is written in one pass.

bool little_endian_host() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// CRC-32 (ZIP's, reflected 0xEDB88320) by slicing by 8: table[k][b] is the CRC of byte b
// followed by k zero bytes.
class Crc32 {
 public:
  void update(const unsigned char* p, std::size_t n) {
    const auto& t = tables();
    std::uint32_t c = ~crc_;
    for (; n >= 8; p += 8, n -= 8) {
      const std::uint32_t lo = c ^ (std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 |
                                    std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24);
      c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
          t[3][p[4]] ^ t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
    }
    for (; n > 0; ++p, --n) c = t[0][(c ^ *p) & 0xFF] ^ (c >> 8);
    crc_ = ~c;
  }
  std::uint32_t value() const { return crc_; }

 private:
  using Tables = std::array<std::array<std::uint32_t, 256>, 8>;
  static const Tables& tables() {
    static const Tables t = [] {
      Tables r{};
      for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        r[0][i] = c;
      }
      for (int k = 1; k < 8; ++k)
        for (std::uint32_t i = 0; i < 256; ++i)
          r[k][i] = (r[k - 1][i] >> 8) ^ r[0][r[k - 1][i] & 0xFF];
      return r;
    }();
    return t;
  }
  std::uint32_t crc_ = 0;
};

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xFFFF);
  put16(out, v >> 16);
}

// The header of one .npy file (format 1.0): float64, little-endian, C order, shape (rows,) or
// (rows, width), padded so that the data starts at a multiple of 64 bytes.
std::string npy_header(std::size_t rows, int width) {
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
  return out + header;
}

// The doubles as little-endian bytes, in chunks of at most 64 KiB (the values themselves on a
// little-endian host): f(bytes, count) for each chunk.
template <class F>
void for_each_le_chunk(const double* data, std::size_t n, F&& f) {
  if (little_endian_host()) {
    f(reinterpret_cast<const unsigned char*>(data), n * 8);
    return;
  }
  std::array<unsigned char, 65536> buf{};
  for (std::size_t i = 0; i < n;) {
    std::size_t m = 0;
    for (; i < n && m + 8 <= buf.size(); ++i, m += 8) {
      std::uint64_t bits;
      std::memcpy(&bits, data + i, 8);
      for (int k = 0; k < 8; ++k) buf[m + k] = static_cast<unsigned char>((bits >> (8 * k)) & 0xFF);
    }
    f(buf.data(), m);
  }
}

class ZipWriter {
 public:
  explicit ZipWriter(const std::string& path) : path_(path), file_(path), f_(file_.stream()) {}
  // One stored entry `name`: the .npy header, then `n` doubles.
  void add_npy(const std::string& name, std::size_t rows, int width, const double* data) {
    const std::string header = npy_header(rows, width);
    const std::size_t n = rows * static_cast<std::size_t>(width);
    const std::uint64_t size = header.size() + 8 * static_cast<std::uint64_t>(n);
    if (entries_ >= 0xFFFFu)
      throw Error(path_ + ": more than 65534 signals do not fit a .npz without ZIP64",
                  "log fewer signals, or write .parquet or .h5");
    if (size >= 0xFFFFFFFFu || offset_ >= 0xFFFFFFFFu - size - 100)
      throw Error(path_ + ": an array of more than 4 GiB does not fit a .npz without ZIP64",
                  "write .parquet instead, or log fewer samples");
    Crc32 crc;
    crc.update(reinterpret_cast<const unsigned char*>(header.data()), header.size());
    for_each_le_chunk(data, n, [&](const unsigned char* p, std::size_t k) { crc.update(p, k); });
    std::string local;
    put32(local, 0x04034b50);
    put16(local, 20);    // version needed
    put16(local, 0);     // flags
    put16(local, 0);     // stored
    put16(local, 0);     // time
    put16(local, 0x21);  // date: 1980-01-01
    put32(local, crc.value());
    put32(local, static_cast<std::uint32_t>(size));
    put32(local, static_cast<std::uint32_t>(size));
    put16(local, static_cast<std::uint32_t>(name.size()));
    put16(local, 0);
    local += name;
    f_ << local << header;
    for_each_le_chunk(data, n, [&](const unsigned char* p, std::size_t k) {
      f_.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(k));
    });
    put32(central_, 0x02014b50);
    put16(central_, 20);            // made by
    central_.append(local, 4, 26);  // the local header's fields from "version needed" on
    put16(central_, 0);             // comment length
    put16(central_, 0);             // disk
    put16(central_, 0);             // internal attributes
    put32(central_, 0);             // external attributes
    put32(central_, static_cast<std::uint32_t>(offset_));
    central_ += name;
    offset_ += local.size() + size;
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
    file_.commit();  // whole or not at all
  }

 private:
  std::string path_;
  OutputFile file_;
  std::ostream& f_;
  std::string central_;
  std::uint64_t offset_ = 0;
  std::uint32_t entries_ = 0;
};

}  // namespace

bool is_hdf5_path(const std::string& path) {
  const std::string ext = extension(path);
  return ext == ".h5" || ext == ".hdf5";
}

void check_result_path(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && path.find('\0') == std::string::npos &&
      std::filesystem::is_directory(path, ec))
    throw Error(
        path + ": is a folder, not a file",
        "give a file name in it, e.g. " + (path.back() == '/' ? path : path + "/") + "results.csv");
  check_output_path(path);  // empty, NUL, FIFO, device, missing or unwritable folder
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
  if (is_hdf5_path(path)) return write_hdf5(path);
  if (ext == ".csv") return write_csv(path);
  OutputFile f(path);  // whole or not at all
  write_json(f.stream());
  f.commit();
}

void Result::write_npz(const std::string& path) const {
  ZipWriter zip(path);
  zip.add_npy("t.npy", t.size(), 1, t.data());
  for (const Series& s : series) {
    if (s.data.size() != t.size() * static_cast<std::size_t>(s.width))
      throw Error(path + ": signal " + s.name + " holds " + std::to_string(s.data.size()) +
                  " values for " + std::to_string(t.size()) + " rows of width " +
                  std::to_string(s.width));
    zip.add_npy(s.name + ".npy", t.size(), s.width, s.data.data());
  }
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
