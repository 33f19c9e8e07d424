// Results tables (ensemble/include/blocksim/ensemble/results_table.hpp): the columns of an
// ensemble's results, CSV quoting and NaN, the JSON layout, and the refused paths.
#include "blocksim/ensemble/results_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "blocksim/errors.hpp"
#include "blocksim/params.hpp"

using namespace blocksim;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

EnsembleResult two_cases() {
  EnsembleResult r;
  r.cases.names = {"Kp", "motor.den"};
  r.cases.rows = {{12, Json::array({1, 2, 1})}, {14.5, "2*Ki"}};
  r.status = {CaseStatus::Ok, CaseStatus::Failed};
  r.message = {"", "bad, \"really\""};
  r.t_fail = {kNaN, 0.25};
  r.recompiled = {0, 1};
  r.steps = {100, 7};
  r.final_columns = {"motor.y"};
  r.finals = {0.1, kNaN};
  return r;
}

}  // namespace

TEST(ResultsTable, ColumnsAndCsv) {
  const auto t = results_table(two_cases());
  std::vector<std::string> names;
  for (const auto& c : t) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"case", "Kp", "motor.den", "status", "message",
                                             "t_fail", "recompiled", "steps", "motor.y"}));
  EXPECT_FALSE(t[1].is_text);
  EXPECT_TRUE(t[2].is_text);  // arrays and expressions as JSON text
  std::ostringstream os;
  write_table_csv(os, t);
  EXPECT_EQ(os.str(),
            "case,Kp,motor.den,status,message,t_fail,recompiled,steps,motor.y\n"
            "0,12,\"[1,2,1]\",ok,,,0,100,0.10000000000000001\n"
            "1,14.5,\"\"\"2*Ki\"\"\",failed,\"bad, \"\"really\"\"\",0.25,1,7,\n");
}

TEST(ResultsTable, JsonFile) {
  const auto path = std::filesystem::temp_directory_path() / "blocksim_results_table_test.json";
  write_table(path.string(), results_table(two_cases()));
  std::ifstream is(path);
  const Json doc = Json::parse(is);
  EXPECT_EQ(doc["columns"].size(), 9u);
  EXPECT_EQ(doc["columns"][0], "case");
  EXPECT_EQ(doc["data"]["t_fail"], Json::parse("[null, 0.25]"));
  EXPECT_EQ(doc["data"]["status"], Json::parse(R"(["ok", "failed"])"));
  std::filesystem::remove(path);
}

TEST(ResultsTable, RefusedPaths) {
  EXPECT_THROW(check_table_path("r.xlsx"), ParamError);
  EXPECT_THROW(check_table_path("r"), ParamError);
  EXPECT_THROW(check_table_path(std::filesystem::temp_directory_path().string()), Error);
  EXPECT_NO_THROW(check_table_path("r.CSV"));
  std::vector<TableColumn> uneven(2);
  uneven[0].numbers = {1, 2};
  uneven[1].numbers = {1};
  std::ostringstream os;
  EXPECT_THROW(write_table_csv(os, uneven), Error);
}
