// A minimal Parquet writer, with no dependency: the few Thrift structures Parquet needs are
// written by hand in the Thrift Compact Protocol.
//
// Layout written (see parquet.thrift of apache/parquet-format for the field ids):
//   "PAR1"
//   per column, one chunk holding one data page (v1):
//     PageHeader{DATA_PAGE, sizes, DataPageHeader{num_values, PLAIN, RLE, RLE}}
//     4-byte length + definition levels (RLE/bit-packed hybrid, bit width 1: 1 = present)
//     the present values, PLAIN: 8-byte little-endian doubles, or 4-byte length + UTF-8 bytes
//   FileMetaData{version 2, schema [root, one leaf per column], num_rows,
//                one RowGroup{ColumnChunk{ColumnMetaData}...}, created_by "blocksim"}
//   4-byte little-endian length of FileMetaData, "PAR1"
//
// Why so little: result tables are small to moderate (one row per case), so one row group and
// one uncompressed page per column are enough; every reader (pyarrow, DuckDB, Spark...) must
// support PLAIN, UNCOMPRESSED and v1 pages, so nothing here depends on optional features.
// Columns are OPTIONAL so that a NaN number can be stored as null; texts are never null.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/table.hpp"

namespace blocksim {
namespace {

// Parquet enums (parquet.thrift).
constexpr int kDouble = 5, kByteArray = 6;  // Type
constexpr int kOptional = 1;                // FieldRepetitionType
constexpr int kUtf8 = 0;                    // ConvertedType
constexpr int kPlain = 0, kRle = 3;         // Encoding
constexpr int kUncompressed = 0;            // CompressionCodec
constexpr int kDataPage = 0;                // PageType
constexpr std::int64_t kMaxI32 = std::numeric_limits<std::int32_t>::max();

void put_u32le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7F) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

// Thrift Compact Protocol: just the writing side of the types Parquet's metadata uses. A field
// header carries the id as a delta from the previous field of the same struct, so nested
// structs keep a stack of last ids.
class Compact {
 public:
  enum Type : int { kI32 = 5, kI64 = 6, kBinary = 8, kList = 9, kStruct = 12 };

  std::string out;

  void field(int id, Type type) {
    const int delta = id - last_.back();
    if (delta > 0 && delta <= 15) {
      out.push_back(static_cast<char>((delta << 4) | type));
    } else {
      out.push_back(static_cast<char>(type));
      put_varint(out, zigzag(id));
    }
    last_.back() = id;
  }
  void i32(int id, std::int64_t v) {
    field(id, kI32);
    element_int(v);
  }
  void i64(int id, std::int64_t v) {
    field(id, kI64);
    element_int(v);
  }
  void binary(int id, const std::string& s) {
    field(id, kBinary);
    str(s);
  }
  void begin_struct(int id) {
    field(id, kStruct);
    begin_struct();
  }
  void begin_list(int id, Type element, std::size_t size) {
    field(id, kList);
    list(element, size);
  }

  // The elements of a list are written without field headers.
  void begin_struct() { last_.push_back(0); }
  void end_struct() {
    out.push_back(0);  // stop field
    last_.pop_back();
  }
  void list(Type element, std::size_t size) {
    if (size < 15) {
      out.push_back(static_cast<char>((size << 4) | element));
    } else {
      out.push_back(static_cast<char>(0xF0 | element));
      put_varint(out, size);
    }
  }
  void str(const std::string& s) {
    put_varint(out, s.size());
    out += s;
  }
  void element_int(std::int64_t v) { put_varint(out, zigzag(v)); }

 private:
  static std::uint64_t zigzag(std::int64_t v) {
    return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
  }
  std::vector<int> last_{0};
};

bool is_present(const TableColumn& c, std::size_t row) {
  return c.is_text || !std::isnan(c.numbers[row]);
}

// Definition levels in the RLE/bit-packed hybrid, bit width 1. All present (the usual case):
// one RLE run. Otherwise bit-packed runs of 8-value groups (LSB first; the last group padded),
// each run kept well below the 32-bit run header readers decode.
void put_levels(std::string& out, const TableColumn& c, std::size_t rows) {
  std::string levels;
  bool all_present = true;
  for (std::size_t r = 0; r < rows && all_present; ++r) all_present = is_present(c, r);
  if (rows > 0 && all_present) {
    put_varint(levels, static_cast<std::uint64_t>(rows) << 1);
    levels.push_back(1);
  } else if (rows > 0) {
    constexpr std::size_t kGroupsPerRun = 1 << 16;
    const std::size_t groups = (rows + 7) / 8;
    for (std::size_t g0 = 0; g0 < groups; g0 += kGroupsPerRun) {
      const std::size_t n = std::min(kGroupsPerRun, groups - g0);
      put_varint(levels, (static_cast<std::uint64_t>(n) << 1) | 1);
      for (std::size_t g = g0; g < g0 + n; ++g) {
        unsigned byte = 0;
        for (std::size_t b = 0; b < 8 && 8 * g + b < rows; ++b)
          if (is_present(c, 8 * g + b)) byte |= 1u << b;
        levels.push_back(static_cast<char>(byte));
      }
    }
  }
  put_u32le(out, static_cast<std::uint32_t>(levels.size()));
  out += levels;
}

// An upper bound of a page body's size: the levels take at most about rows / 8 bytes.
std::size_t page_bound(const TableColumn& c, std::size_t rows) {
  std::size_t bytes = 4 + rows / 4 + 16;
  if (c.is_text) {
    for (const auto& s : c.texts) bytes += 4 + s.size();
  } else {
    for (double x : c.numbers) bytes += std::isnan(x) ? 0 : 8;
  }
  return bytes;
}

// The page body: levels then the present values.
std::string page_body(const TableColumn& c, std::size_t rows) {
  std::string body;
  body.reserve(page_bound(c, rows));
  put_levels(body, c, rows);
  if (c.is_text) {
    for (const auto& s : c.texts) {
      put_u32le(body, static_cast<std::uint32_t>(s.size()));
      body += s;
    }
  } else {
    for (double x : c.numbers) {
      if (std::isnan(x)) continue;
      std::uint64_t u;
      std::memcpy(&u, &x, sizeof u);
      put_u32le(body, static_cast<std::uint32_t>(u));
      put_u32le(body, static_cast<std::uint32_t>(u >> 32));
    }
  }
  return body;
}

std::string page_header(std::size_t rows, std::size_t body_size) {
  Compact t;
  t.begin_struct();
  t.i32(1, kDataPage);
  t.i32(2, static_cast<std::int64_t>(body_size));  // uncompressed_page_size
  t.i32(3, static_cast<std::int64_t>(body_size));  // compressed_page_size
  t.begin_struct(5);                               // data_page_header
  t.i32(1, static_cast<std::int64_t>(rows));       // num_values, nulls included
  t.i32(2, kPlain);
  t.i32(3, kRle);  // definition levels
  t.i32(4, kRle);  // repetition levels (none: the schema is flat)
  t.end_struct();
  t.end_struct();
  return t.out;
}

struct Chunk {
  std::int64_t offset, size;
};

std::string file_metadata(const std::vector<TableColumn>& columns, std::size_t rows,
                          const std::vector<Chunk>& chunks) {
  Compact t;
  t.begin_struct();
  t.i32(1, 2);  // version
  t.begin_list(2, Compact::kStruct, columns.size() + 1);
  t.begin_struct();
  t.binary(4, "schema");
  t.i32(5, static_cast<std::int64_t>(columns.size()));  // num_children
  t.end_struct();
  for (const auto& c : columns) {
    t.begin_struct();
    t.i32(1, c.is_text ? kByteArray : kDouble);
    t.i32(3, kOptional);
    t.binary(4, c.name);
    if (c.is_text) {
      t.i32(6, kUtf8);
      t.begin_struct(10);  // logicalType, a union: STRING (field 1), an empty struct
      t.begin_struct(1);
      t.end_struct();
      t.end_struct();
    }
    t.end_struct();
  }
  t.i64(3, static_cast<std::int64_t>(rows));
  t.begin_list(4, Compact::kStruct, 1);  // row_groups
  t.begin_struct();
  t.begin_list(1, Compact::kStruct, columns.size());
  std::int64_t total = 0;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    t.begin_struct();
    t.i64(2, chunks[i].offset);  // file_offset (deprecated; readers use data_page_offset)
    t.begin_struct(3);           // meta_data
    t.i32(1, columns[i].is_text ? kByteArray : kDouble);
    t.begin_list(2, Compact::kI32, 2);
    t.element_int(kPlain);
    t.element_int(kRle);
    t.begin_list(3, Compact::kBinary, 1);
    t.str(columns[i].name);
    t.i32(4, kUncompressed);
    t.i64(5, static_cast<std::int64_t>(rows));  // num_values, nulls included
    t.i64(6, chunks[i].size);                   // sizes include the page header
    t.i64(7, chunks[i].size);
    t.i64(9, chunks[i].offset);  // data_page_offset
    t.end_struct();
    t.end_struct();
    total += chunks[i].size;
  }
  t.i64(2, total);  // total_byte_size
  t.i64(3, static_cast<std::int64_t>(rows));
  t.end_struct();
  t.binary(6, "blocksim");  // created_by
  t.end_struct();
  return t.out;
}

void check(const std::string& path, const std::vector<TableColumn>& columns) {
  const std::string where = "Parquet file \"" + path + "\": ";
  if (columns.empty()) throw ParamError("", where + "no columns to write");
  std::set<std::string> names;
  for (const auto& c : columns) {
    if (c.name.empty()) throw ParamError("", where + "a column has an empty name");
    if (!names.insert(c.name).second)
      throw ParamError("", where + "two columns are named \"" + c.name + "\"");
    if (c.size() != columns[0].size())
      throw ParamError("", where + "column \"" + c.name + "\" has " + std::to_string(c.size()) +
                               " rows but column \"" + columns[0].name + "\" has " +
                               std::to_string(columns[0].size()));
  }
  // The page header's sizes and value count are 32-bit.
  const std::size_t rows = columns[0].size();
  if (static_cast<std::uint64_t>(rows) > static_cast<std::uint64_t>(kMaxI32))
    throw ParamError("", where + "more than 2^31-1 rows");
  for (const auto& c : columns) {
    const std::size_t bytes = page_bound(c, rows);
    if (bytes > static_cast<std::size_t>(kMaxI32))
      throw Error(where + "column \"" + c.name + "\" is too large for one Parquet page (" +
                      std::to_string(bytes) + " bytes, at most 2^31-1)",
                  "write fewer rows per file");
  }
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void write_parquet(const std::string& path, const std::vector<TableColumn>& columns) {
  check(path, columns);
  const std::size_t rows = columns[0].size();
  OutputFile file(path);  // whole or not at all
  std::int64_t offset = 0;
  auto write = [&](const std::string& bytes) {
    file.write(bytes);
    offset += static_cast<std::int64_t>(bytes.size());
  };

  write("PAR1");
  std::vector<Chunk> chunks;
  for (const auto& c : columns) {
    const std::string body = page_body(c, rows);
    const std::string header = page_header(rows, body.size());
    chunks.push_back({offset, static_cast<std::int64_t>(header.size() + body.size())});
    write(header);
    write(body);
  }
  const std::string meta = file_metadata(columns, rows, chunks);
  std::string tail;
  put_u32le(tail, static_cast<std::uint32_t>(meta.size()));
  tail += "PAR1";
  write(meta);
  write(tail);
  file.commit();
}

}  // namespace blocksim
