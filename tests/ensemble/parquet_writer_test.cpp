// write_parquet: the file's framing, the errors for bad input, and (when BLOCKSIM_TEST_PYTHON
// names an interpreter with pyarrow) the values as pyarrow reads them back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "blocksim/errors.hpp"
#include "blocksim/table.hpp"
#include "test_support.hpp"

using namespace blocksim;
namespace fs = std::filesystem;

namespace {

std::string temp_path(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (fs::temp_directory_path() /
          (std::string("blocksim_") + info->test_suite_name() + "_" + info->name() + suffix))
      .string();
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TableColumn numbers(const std::string& name, std::vector<double> v) {
  TableColumn c;
  c.name = name;
  c.numbers = std::move(v);
  return c;
}

TableColumn texts(const std::string& name, std::vector<std::string> v) {
  TableColumn c;
  c.name = name;
  c.is_text = true;
  c.texts = std::move(v);
  return c;
}

// "PAR1" ... footer ... 4-byte little-endian footer length, "PAR1"; returns the footer.
std::string expect_framed(const std::string& bytes) {
  EXPECT_GE(bytes.size(), 12u);
  if (bytes.size() < 12) return "";
  EXPECT_EQ(bytes.substr(0, 4), "PAR1");
  EXPECT_EQ(bytes.substr(bytes.size() - 4), "PAR1");
  std::uint32_t len = 0;
  for (int i = 0; i < 4; ++i)
    len |= std::uint32_t(static_cast<unsigned char>(bytes[bytes.size() - 8 + i])) << (8 * i);
  EXPECT_LE(std::size_t(len) + 12, bytes.size());
  if (std::size_t(len) + 12 > bytes.size()) return "";
  const std::string footer = bytes.substr(bytes.size() - 8 - len, len);
  EXPECT_EQ(footer.back(), '\0');                         // the FileMetaData struct's stop field
  EXPECT_NE(footer.find("blocksim"), std::string::npos);  // created_by
  return footer;
}

}  // namespace

TEST(ParquetWriter, FileIsFramedByMagicAndFooterLength) {
  const std::string path = temp_path(".parquet");
  write_parquet(path, {numbers("t", {0.0, 0.5, NAN, 1.5}), texts("label", {"a", "b", "", "d"})});
  const std::string bytes = read_all(path);
  const std::string footer = expect_framed(bytes);
  EXPECT_NE(footer.find("label"), std::string::npos);
  // The first page header follows the magic: field 1 (type, i32) = DATA_PAGE (0).
  ASSERT_GT(bytes.size(), 6u);
  EXPECT_EQ(bytes[4], '\x15');
  EXPECT_EQ(bytes[5], '\x00');
  fs::remove(path);
}

TEST(ParquetWriter, EmptyTableIsAValidFile) {
  const std::string path = temp_path(".parquet");
  write_parquet(path, {numbers("t", {}), texts("label", {})});
  expect_framed(read_all(path));
  fs::remove(path);
}

TEST(ParquetWriter, NanIsStoredAsNull) {
  // Nulls take no space in the values: an all-NaN column is much smaller than a full one.
  const std::string full = temp_path("_full.parquet"), nan = temp_path("_nan.parquet");
  write_parquet(full, {numbers("x", std::vector<double>(1000, 1.0))});
  write_parquet(nan, {numbers("x", std::vector<double>(1000, NAN))});
  EXPECT_GT(fs::file_size(full), fs::file_size(nan) + 7000);
  fs::remove(full);
  fs::remove(nan);
}

TEST(ParquetWriter, BadInputIsAnError) {
  const std::string path = temp_path(".parquet");
  const auto dir = fs::temp_directory_path().string();
  EXPECT_THROW_MSG(write_parquet(dir, {numbers("x", {1})}), Error, dir, std::string("is a folder"));
  EXPECT_THROW_MSG(write_parquet(path, {}), ParamError, std::string("no columns"), path);
  EXPECT_THROW_MSG(write_parquet(path, {numbers("x", {1, 2}), texts("y", {"a"})}), ParamError,
                   "column \"y\" has 1 rows but column \"x\" has 2");
  EXPECT_THROW_MSG(write_parquet(path, {numbers("x", {1}), texts("x", {"a"})}), ParamError,
                   "two columns are named \"x\"");
  EXPECT_THROW_MSG(write_parquet(path, {numbers("", {1})}), ParamError, "empty name");
  EXPECT_FALSE(fs::exists(path));  // input is checked before the file is created
  // A device is refused before anything is written (a full disk: tests/core/files_test.cpp).
  if (fs::exists("/dev/full"))
    EXPECT_THROW_MSG(write_parquet("/dev/full", {numbers("x", {1})}), Error,
                     std::string("/dev/full: is a device"));
}

TEST(ParquetWriter, PyarrowReadsTheValues) {
  const char* python = std::getenv("BLOCKSIM_TEST_PYTHON");
  if (!python || !*python) {
    std::printf("skipped: set BLOCKSIM_TEST_PYTHON to a Python with pyarrow to check the file\n");
    GTEST_SKIP();
  }
  // Values chosen to cover nulls, infinities, signed zero, UTF-8 and CSV-hostile text.
  const std::size_t n = 100000;
  TableColumn x = numbers("x", {}), y = numbers("y, \"z\" é", {}), s = texts("name", {});
  for (std::size_t i = 0; i < n; ++i) {
    x.numbers.push_back(i % 7 == 3 ? NAN : 0.25 * double(i) - 1000.0);
    y.numbers.push_back(i % 3 == 0 ? INFINITY : (i % 3 == 1 ? -0.0 : -1.0 / double(i + 1)));
    s.texts.push_back(i % 4 == 0 ? "h\xC3\xA9llo, \"w\xC3\xB6rld\"\n" + std::to_string(i)
                                 : (i % 4 == 1 ? "" : "t" + std::to_string(i)));
  }
  const std::string path = temp_path(".parquet"), script = temp_path(".py");
  write_parquet(path, {x, s, y});
  std::ofstream(script) << R"(import math, sys
import pyarrow.parquet as pq
n = 100000
t = pq.read_table(sys.argv[1])
assert t.schema.names == ["x", "name", 'y, "z" \u00e9'], t.schema.names
assert [str(f.type) for f in t.schema] == ["double", "string", "double"], t.schema
x = [None if i % 7 == 3 else 0.25 * i - 1000.0 for i in range(n)]
s = ['h\u00e9llo, "w\u00f6rld"\n%d' % i if i % 4 == 0 else "" if i % 4 == 1 else "t%d" % i
     for i in range(n)]
y = [math.inf if i % 3 == 0 else -0.0 if i % 3 == 1 else -1.0 / (i + 1) for i in range(n)]
assert t.column(0).to_pylist() == x
assert t.column(1).to_pylist() == s
got = t.column(2).to_pylist()
assert got == y and all(math.copysign(1, a) == math.copysign(1, b) for a, b in zip(got, y))
md = pq.ParquetFile(sys.argv[1]).metadata
assert (md.num_rows, md.num_row_groups, md.num_columns, md.created_by) == (n, 1, 3, "blocksim")
df = t.to_pandas()
assert math.isnan(df["x"][3]) and df["x"].isna().sum() == sum(v is None for v in x)
)";
  const std::string cmd = "\"" + std::string(python) + "\" \"" + script + "\" \"" + path + "\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  fs::remove(path);
  fs::remove(script);
}
