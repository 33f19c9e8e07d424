// HDF5 result files (Result::write_hdf5, and Result::write by extension), read back with the
// HDF5 C API: shapes, values bit for bit, groups for subsystem paths, attributes, chunking and
// compression, an empty run, and failures as blocksim Errors with nothing on stderr.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("blocksim_hdf5_" + name)).string();
}

struct Read {
  std::vector<hsize_t> dims;
  std::vector<double> values;
  H5D_layout_t layout = H5D_LAYOUT_ERROR;
  std::vector<hsize_t> chunk;
  bool deflate = false, shuffle = false;
};

// One dataset of an HDF5 file, through the C API alone.
Read read_dataset(const std::string& path, const std::string& name) {
  Read r;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  if (d < 0) {
    H5Fclose(f);
    return r;
  }
  const hid_t type = H5Dget_type(d);
  EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0) << name << " is not float64";
  H5Tclose(type);
  const hid_t space = H5Dget_space(d);
  r.dims.resize(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, r.dims.data(), nullptr);
  r.values.resize(H5Sget_simple_extent_npoints(space));
  if (!r.values.empty()) {
    EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.values.data()), 0);
  }
  const hid_t create = H5Dget_create_plist(d);
  r.layout = H5Pget_layout(create);
  if (r.layout == H5D_CHUNKED) {
    r.chunk.resize(r.dims.size());
    H5Pget_chunk(create, static_cast<int>(r.chunk.size()), r.chunk.data());
  }
  for (int i = 0; i < H5Pget_nfilters(create); ++i) {
    unsigned flags = 0;
    std::size_t n = 0;
    const H5Z_filter_t filter =
        H5Pget_filter2(create, static_cast<unsigned>(i), &flags, &n, nullptr, 0, nullptr, nullptr);
    r.deflate |= filter == H5Z_FILTER_DEFLATE;
    r.shuffle |= filter == H5Z_FILTER_SHUFFLE;
  }
  H5Pclose(create);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return r;
}

// A root attribute: a string, or an integer printed as one.
std::string read_attribute(const std::string& path, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::string out = "(missing)";
  if (H5Aexists(f, name.c_str()) > 0) {
    const hid_t a = H5Aopen(f, name.c_str(), H5P_DEFAULT);
    const hid_t type = H5Aget_type(a);
    if (H5Tget_class(type) == H5T_STRING) {
      const hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5T_CSET_UTF8);
      char* text = nullptr;
      EXPECT_GE(H5Aread(a, mem, &text), 0);
      out = text;
      H5free_memory(text);
      H5Tclose(mem);
    } else {
      int v = -1;
      EXPECT_GE(H5Aread(a, H5T_NATIVE_INT, &v), 0);
      out = std::to_string(v);
    }
    H5Tclose(type);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

// t = 0, 0.1, ...; "a.y" = sin(t) (scalar), "sub/b.y" = [t^2, -1/(1+t)] (a subsystem's block).
Result sample_result(std::size_t rows) {
  Result r;
  r.series = {{"a.y", 1, {}}, {"sub/b.y", 2, {}}};
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    r.t.push_back(t);
    r.series[0].data.push_back(std::sin(t));
    r.series[1].data.push_back(t * t);
    r.series[1].data.push_back(-1.0 / (1.0 + t));
  }
  return r;
}

}  // namespace

TEST(Hdf5Result, DatasetsHoldTheSignalsBitForBitWithTheirShapes) {
  const Result r = sample_result(7);
  const std::string path = temp_path("shapes.h5");
  r.write(path);
  const Read t = read_dataset(path, "/t"), a = read_dataset(path, "/a.y"),
             b = read_dataset(path, "/sub/b.y");  // the subsystem is a group
  EXPECT_EQ(t.dims, (std::vector<hsize_t>{7}));
  EXPECT_EQ(a.dims, (std::vector<hsize_t>{7}));
  EXPECT_EQ(b.dims, (std::vector<hsize_t>{7, 2}));
  EXPECT_EQ(t.values, r.t);
  EXPECT_EQ(a.values, r.series[0].data);
  EXPECT_EQ(b.values, r.series[1].data);  // row-major: [t0^2, -1/(1+t0), t1^2, ...]
  EXPECT_EQ(b.layout, H5D_CHUNKED);
  EXPECT_EQ(b.chunk, (std::vector<hsize_t>{7, 2}));  // one chunk for a short run
  EXPECT_FALSE(b.deflate);                           // write() does not compress
  EXPECT_EQ(read_attribute(path, "created_by").rfind("blocksim ", 0), 0u);
  EXPECT_EQ(read_attribute(path, "ok"), "1");
  EXPECT_EQ(read_attribute(path, "error"), "(missing)");
  std::filesystem::remove(path);
}

TEST(Hdf5Result, LongRunsAreChunkedAndCompressedOnRequest) {
  const Result r = sample_result(200000);
  const std::string path = temp_path("long.hdf5");
  r.write_hdf5(path, 6);
  const Read a = read_dataset(path, "a.y"), b = read_dataset(path, "sub/b.y");
  EXPECT_EQ(a.values, r.series[0].data);
  EXPECT_EQ(b.values, r.series[1].data);
  // At most 512 KiB per chunk, split evenly: 4 chunks of 50,000 rows (65,536 at most), 7 of
  // 28,572 rows x 2 (32,768 at most).
  EXPECT_EQ(a.chunk, (std::vector<hsize_t>{50000}));
  EXPECT_EQ(b.chunk, (std::vector<hsize_t>{28572, 2}));
  EXPECT_TRUE(a.deflate && a.shuffle && b.deflate && b.shuffle);
  // t and t^2 are smooth: shuffled and deflated, the file is well under the raw 6.4 MB.
  EXPECT_LT(std::filesystem::file_size(path), 0.8 * 200000 * 4 * 8);
  std::filesystem::remove(path);
}

TEST(Hdf5Result, AFailedRunSaysSoAndAnEmptyOneHasEmptyDatasets) {
  Result r = sample_result(0);
  r.ok = false;
  r.error = "CVODE failed at t = 0: \u00e9chec";   // UTF-8 kept
  const std::string path = temp_path("empty.H5");  // extensions in any case
  r.write(path);
  EXPECT_EQ(read_dataset(path, "t").dims, (std::vector<hsize_t>{0}));
  EXPECT_EQ(read_dataset(path, "sub/b.y").dims, (std::vector<hsize_t>{0, 2}));
  EXPECT_EQ(read_attribute(path, "ok"), "0");
  EXPECT_EQ(read_attribute(path, "error"), r.error);
  std::filesystem::remove(path);
}

TEST(Hdf5Result, FailuresAreErrorsNamingTheFileWithNothingOnStderr) {
  const Result r = sample_result(3);
  const std::string path = temp_path("no_such_folder/r.h5");
  const std::string what = path + ": the folder";
  testing::internal::CaptureStderr();
  EXPECT_THROW_MSG(r.write(path), Error, what.c_str(), "does not exist");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_THROW_MSG(r.write_hdf5(temp_path("x.h5"), 10), ParamError, "gzip_level", "0 (no ");
  EXPECT_NO_THROW(check_result_path("r.h5"));
  EXPECT_NO_THROW(check_result_path("r.hdf5"));
  EXPECT_THROW_MSG(check_result_path("r.he5"), ParamError, ".h5/.hdf5");
}
