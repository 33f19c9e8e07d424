// ToFile: the header and one row per accepted point (values read back exactly), a jump as two
// rows at one time, concurrent runs writing their own files through "{run}", one path refused
// to a second writer, nothing written without a run, parameter errors.
#include "blocksim/blocks/to_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("blocksim_to_file_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The rows of a CSV file written by ToFile (the header apart).
std::vector<std::vector<double>> read_rows(const fs::path& path, std::string* header = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) row.push_back(std::strtod(f.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

Diagram sine_to(const std::string& path) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Integrator", "i");  // a state, so that the solver takes steps
  d.add("ToFile", "out", {{"file", path}});
  d.connect("s.y", "i.u");
  d.connect("s.y", "out.u");
  return d;
}

}  // namespace

TEST(ToFile, OneRowPerAcceptedPointReadBackExactly) {
  const fs::path path = fresh_dir("rows") / "sine.csv";
  SimOptions o;
  o.t_end = 2.0;
  simulate(sine_to(path.string()), o);
  std::string header;
  const auto rows = read_rows(path, &header);
  EXPECT_EQ(header, "t,u");
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows.front()[0], 0.0);
  EXPECT_EQ(rows.back()[0], 2.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 2u);
    EXPECT_EQ(rows[i][1], std::sin(rows[i][0])) << "row " << i;  // 17 digits: exact
    if (i > 0) {
      EXPECT_GE(rows[i][0], rows[i - 1][0]);
    }
  }
}

TEST(ToFile, AJumpIsTwoRowsAtOneTime) {
  const fs::path path = fresh_dir("jump") / "step.csv";
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.add("Constant", "c", {{"value", {-3.0}}});
  d.add("ToFile", "out", {{"file", path.string()}, {"width", 2}});
  d.connect("s.y", "m.u1");
  d.connect("c.y", "m.u2");
  d.connect("m.y", "out.u");
  SimOptions o;
  o.t_end = 2.0;
  simulate(d, o);
  std::string header;
  const auto rows = read_rows(path, &header);
  EXPECT_EQ(header, "t,u[0],u[1]");
  int at_one = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][2], -3.0);
    if (rows[i][0] == 1.0) {
      EXPECT_EQ(rows[i][1], at_one == 0 ? 0.0 : 1.0) << "left, then right value";
      ++at_one;
    }
  }
  EXPECT_EQ(at_one, 2);
}

TEST(ToFile, ConcurrentRunsWriteTheirOwnFiles) {
  const fs::path dir = fresh_dir("runs");
  const Model m(sine_to((dir / "out_{run}.csv").string()));
  SimOptions o;
  o.t_end = 3.0;
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([&] { simulate(m, o); });
  for (auto& t : threads) t.join();
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    const auto rows = read_rows(e.path());
    ASSERT_FALSE(rows.empty()) << e.path();
    EXPECT_EQ(rows.back()[0], 3.0) << e.path();
    for (const auto& r : rows) EXPECT_EQ(r[1], std::sin(r[0])) << e.path();
  }
  EXPECT_EQ(files, 4);
}

TEST(ToFile, ASecondWriterOfOnePathIsRefusedAndBuildingWritesNothing) {
  const fs::path dir = fresh_dir("clash");
  const std::string path = (dir / "same.csv").string();
  Diagram d = sine_to(path);
  d.add("ToFile", "again", {{"file", path}});
  d.connect("s.y", "again.u");
  const Model m(d);  // compiling opens nothing
  EXPECT_FALSE(fs::exists(path));
  SimOptions o;
  o.t_end = 1.0;
  EXPECT_THROW_MSG(simulate(m, o), Error, "is already being written by another run", "{run}");
  // The refused writer did not release the path of the one that holds it; after the run both
  // are released, so a run with one writer succeeds.
  EXPECT_NO_THROW(simulate(sine_to(path), o));
}

TEST(ToFile, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("ToFile", "f", Json::object()), ParamError, "block \"f\" (type ToFile)",
                   "parameter \"file\": missing required parameter");
  EXPECT_THROW_MSG(d.add("ToFile", "f", {{"file", ""}}), ParamError, "must not be empty");
  const std::string bad = "/nonexistent_dir_blocksim/x.csv";
  SimOptions o;
  o.t_end = 1.0;
  EXPECT_THROW_MSG(simulate(sine_to(bad), o), Error, "cannot write \"" + bad + "\"");
}
