// The design tools' options tables (StepSpec, IdentifyOptions, DeovershootOptions) are the one
// source of their CLI flags, Python keyword arguments and documentation: docs/design-tools.md
// must contain each table's generated Markdown list verbatim (regenerate it with the test's
// output when a row changes), and the tables parse and print their defaults.
#include "blocksim/design/options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "blocksim/design/deovershoot.hpp"
#include "blocksim/design/second_order.hpp"
#include "blocksim/design/step_metrics.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

std::string read_docs() {
  std::ifstream in(std::string(BLOCKSIM_SOURCE_DIR) + "/docs/design-tools.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class P>
std::string markdown(const ParamTable<P>& t) {
  return options_markdown(t.specs(), t.to_json(P{}));
}

}  // namespace

TEST(DesignOptions, DocsListEveryTableVerbatim) {
  const std::string docs = read_docs();
  ASSERT_FALSE(docs.empty());
  for (const auto& [name, md] :
       {std::pair<const char*, std::string>{"stepinfo", markdown(StepSpec::table())},
        {"identify", markdown(IdentifyOptions::table())},
        {"deovershoot", markdown(DeovershootOptions::table())}})
    EXPECT_NE(docs.find(md), std::string::npos)
        << "docs/design-tools.md lacks the " << name << " options table; it should read:\n"
        << md;
}

TEST(DesignOptions, TablesParseAndDefault) {
  const StepSpec s = StepSpec::table().parse({{"final", 2.0}, {"t_step", 0.5}});
  EXPECT_EQ(s.final_value, 2.0);
  EXPECT_EQ(s.t_step, 0.5);
  EXPECT_EQ(s.band_2, 0.02);
  EXPECT_THROW_MSG(StepSpec::table().parse(Json::object()), ParamError, "\"final\"");
  EXPECT_THROW_MSG(StepSpec::table().parse({{"final", 1.0}, {"band_2", 1.5}}), ParamError,
                   "\"band_2\"");
  const DeovershootOptions o = DeovershootOptions::table().parse({{"boundary", 0.01}});
  EXPECT_EQ(o.boundary, 0.01);
  EXPECT_EQ(DeovershootOptions{}.boundary, kAutomatic);  // unset: automatic
  EXPECT_EQ(DeovershootOptions::table().parse({{"boundary", "auto"}}).boundary, kAutomatic);
  EXPECT_THROW_MSG(DeovershootOptions::table().parse({{"boundary", -0.1}}), ParamError,
                   "\"boundary\"", "must be >= 0");
  // Values set from C++ are checked by the same rows: deovershoot() refuses them by name.
  DeovershootOptions bad;
  bad.boundary_fraction = 0.0;
  EXPECT_THROW_MSG(DeovershootOptions::table().check(bad), ParamError, "\"boundary_fraction\"",
                   "must be > 0, got 0");
  bad = DeovershootOptions{};
  bad.disturbance_fraction = std::nan("");
  EXPECT_THROW_MSG(DeovershootOptions::table().check(bad), ParamError, "\"disturbance_fraction\"");
  EXPECT_TRUE(IdentifyOptions::table().parse({{"fit_delay", true}}).fit_delay);
  // Flags: underscores become dashes; a boolean that defaults to true is a --no- flag.
  const Json d = DeovershootOptions::table().to_json(DeovershootOptions{});
  for (const auto& spec : DeovershootOptions::table().specs()) {
    if (spec.name == "fit") {
      EXPECT_EQ(option_flag(spec, d), "--no-fit");
    }
    if (spec.name == "settling_ratio") {
      EXPECT_EQ(option_flag(spec, d), "--settling-ratio");
    }
  }
}
