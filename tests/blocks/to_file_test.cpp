// ToFile: the header and one row per accepted point (values read back exactly), a jump as two
// rows at one time, concurrent runs writing their own files through "{run}", one path refused
// to a second writer, nothing written without a run; the trust model: names relative to the
// run's output folder, no way out of it, no existing file replaced without consent, no half
// file after a failed write, checks before the run; parameter errors.
#include "blocksim/blocks/to_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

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

SimOptions in_folder(const fs::path& dir, double t_end = 2.0) {
  SimOptions o;
  o.t_end = t_end;
  o.out_dir = dir.string();
  return o;
}

// The folder's entries (names), to check that nothing else was written.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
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
  const fs::path dir = fresh_dir("rows");
  simulate(sine_to("sine.csv"), in_folder(dir));
  std::string header;
  const auto rows = read_rows(dir / "sine.csv", &header);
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
  EXPECT_EQ(entries(dir), std::vector<std::string>{"sine.csv"});  // no temporary file left
}

TEST(ToFile, AJumpIsTwoRowsAtOneTime) {
  const fs::path dir = fresh_dir("jump");
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.add("Constant", "c", {{"value", {-3.0}}});
  d.add("ToFile", "out", {{"file", "step.csv"}, {"width", 2}});
  d.connect("s.y", "m.u1");
  d.connect("c.y", "m.u2");
  d.connect("m.y", "out.u");
  simulate(d, in_folder(dir));
  std::string header;
  const auto rows = read_rows(dir / "step.csv", &header);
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

TEST(ToFile, RunsNumberedByRunIndexWriteTheirOwnFiles) {
  const fs::path dir = fresh_dir("runs");
  const Model m(sine_to("out_{run}.csv"));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      SimOptions o = in_folder(dir, 3.0);
      o.run_index = 10 + k;
      simulate(m, o);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(entries(dir),
            (std::vector<std::string>{"out_10.csv", "out_11.csv", "out_12.csv", "out_13.csv"}));
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto rows = read_rows(e.path());
    ASSERT_FALSE(rows.empty()) << e.path();
    EXPECT_EQ(rows.back()[0], 3.0) << e.path();
    for (const auto& r : rows) EXPECT_EQ(r[1], std::sin(r[0])) << e.path();
  }
}

TEST(ToFile, TwoBlocksWritingOneNameAreRefusedWhenCompiled) {
  Diagram d = sine_to("same.csv");
  d.add("ToFile", "again", {{"file", "./same.csv"}});
  d.connect("s.y", "again.u");
  EXPECT_THROW_MSG(Model{d}, DiagramError, "block \"again\" (type ToFile)",
                   "block \"out\" (type ToFile)", "both write \"./same.csv\"");
}

TEST(ToFile, TwoRunsWritingOneFileAtOnceAreRefusedAndBuildingWritesNothing) {
  const fs::path dir = fresh_dir("clash");
  const Model m(sine_to("same.csv"));  // compiling opens nothing
  EXPECT_TRUE(entries(dir).empty());
  // A run that holds the file (it blocks in its step hook until released) and a second run.
  std::atomic<int> stage{0};
  SimOptions o = in_folder(dir, 1.0);
  o.progress = [&](double) {
    if (stage == 0) stage = 1;
    while (stage == 1) std::this_thread::yield();
  };
  std::thread first([&] { simulate(m, o); });
  while (stage == 0) std::this_thread::yield();
  EXPECT_THROW_MSG(simulate(m, in_folder(dir, 1.0)), Error, "is being written by another run",
                   "{run}");
  stage = 2;
  first.join();
  EXPECT_EQ(entries(dir), std::vector<std::string>{"same.csv"});
}

TEST(ToFile, NamesStayInTheOutputFolder) {
  Diagram d;
  for (const std::string bad : {"/tmp/x.csv", "../x.csv", "a/../../x.csv", "sub/", ""}) {
    EXPECT_THROW(d.add("ToFile", "f" + std::to_string(bad.size()), {{"file", bad}}), ParamError)
        << bad;
  }
  EXPECT_THROW_MSG(d.add("ToFile", "abs", {{"file", "/etc/passwd"}}), ParamError,
                   "parameter \"file\"", "is an absolute path", "output folder");
  EXPECT_THROW_MSG(d.add("ToFile", "up", {{"file", "../x.csv"}}), ParamError, "goes up a folder");
  EXPECT_THROW_MSG(d.add("ToFile", "nul", {{"file", std::string("x\0.csv", 6)}}), ParamError,
                   "NUL");
  // A symbolic link inside the folder that leads out of it is refused before the run.
  const fs::path dir = fresh_dir("link"), outside = fresh_dir("link_target");
  fs::create_directory_symlink(outside, dir / "sub");
  EXPECT_THROW_MSG(simulate(sine_to("sub/x.csv"), in_folder(dir)), ParamError,
                   "block \"out\" (type ToFile)", "is a symbolic link");
  fs::create_symlink(outside / "victim.csv", dir / "x.csv");
  EXPECT_THROW_MSG(simulate(sine_to("x.csv"), in_folder(dir)), ParamError, "is a symbolic link");
  EXPECT_TRUE(entries(outside).empty());
}

TEST(ToFile, AnExistingFileIsReplacedOnlyWithConsent) {
  const fs::path dir = fresh_dir("exists");
  { std::ofstream(dir / "mine.csv") << "the user's data\n"; }
  EXPECT_THROW_MSG(simulate(sine_to("mine.csv"), in_folder(dir)), ParamError, "exists",
                   "--overwrite");
  std::ifstream in(dir / "mine.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "the user's data");
  SimOptions o = in_folder(dir);
  o.overwrite = true;
  simulate(sine_to("mine.csv"), o);
  EXPECT_EQ(read_rows(dir / "mine.csv").back()[0], 2.0);
}

TEST(ToFile, ProblemsWithTheFolderAreFoundBeforeTheRun) {
  const fs::path dir = fresh_dir("before");
  EXPECT_THROW_MSG(simulate(sine_to("missing/x.csv"), in_folder(dir)), ParamError,
                   "no such folder");
  fs::create_directory(dir / "x.csv");
  EXPECT_THROW_MSG(simulate(sine_to("x.csv"), in_folder(dir)), ParamError, "is a folder");
  EXPECT_THROW_MSG(simulate(sine_to("y.csv"), in_folder(dir / "nowhere")), ParamError,
                   "the output folder", "does not exist");
}

TEST(ToFile, AFailedWriteFailsTheRunAndLeavesNoFile) {
  // A file size limit of 4 KiB (SIGXFSZ ignored, so the write fails with EFBIG): the run
  // fails naming the block and the path, and neither the file nor a temporary one is left.
  const fs::path dir = fresh_dir("full");
  struct rlimit before {};
  getrlimit(RLIMIT_FSIZE, &before);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  SimOptions o = in_folder(dir, 100.0);
  o.max_step = 0.01;  // many rows
  try {
    simulate(sine_to("big.csv"), o);
    ADD_FAILURE() << "the run should fail";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("block \"out\" (type ToFile)"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("big.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("File too large"), std::string::npos) << e.what();
  }
  setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(entries(dir).empty());
}

TEST(ToFile, AFailedRunKeepsTheRowsUpToTheFailure) {
  const fs::path dir = fresh_dir("failed");
  Diagram d = sine_to("part.csv");
  d.add("Fcn", "boom", {{"expr", "t < 1 ? u : sqrt(-1)"}});
  d.add("Integrator", "j");
  d.connect("s.y", "boom.u");
  d.connect("boom.y", "j.u");
  EXPECT_THROW(simulate(d, in_folder(dir)), SolverError);
  const auto rows = read_rows(dir / "part.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_LE(rows.back()[0], 1.0 + 1e-9);
}

TEST(ToFile, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("ToFile", "f", Json::object()), ParamError, "block \"f\" (type ToFile)",
                   "parameter \"file\": missing required parameter");
  EXPECT_THROW_MSG(d.add("ToFile", "f", {{"file", ""}}), ParamError, "is empty");
}
