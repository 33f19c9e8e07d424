// Plugin loading: a good plugin's blocks work like built-ins; every failure is a clear error.
#include "blocksim/plugin.hpp"

#include <gtest/gtest.h>

#include "blocksim/describe.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Plugin, GoodPluginBlocksWorkLikeBuiltIns) {
  load_plugin(TEST_GOOD_PLUGIN);
  load_plugin(TEST_GOOD_PLUGIN);  // a second load is a no-op
  EXPECT_TRUE(default_registry().contains("TestDoubler"));
  EXPECT_NE(describe_text(default_registry(), "TestDoubler").find("y = 2 u"), std::string::npos);
  Diagram d;
  d.add("Constant", "c", {{"value", {3.0}}});
  d.add("TestDoubler", "x2");
  d.connect("c.y", "x2.u");
  SimOptions opt;
  opt.t_end = 1.0;
  EXPECT_EQ(simulate(d, opt).column("x2.y").back(), 6.0);
}

TEST(Plugin, DiagramPluginsListLoadsRelativeToTheFile) {
  const Json doc = {
      {"version", 1},
      {"plugins", {TEST_GOOD_PLUGIN}},
      {"blocks", {{{"name", "c"}, {"type", "Constant"}}, {{"name", "x"}, {"type", "TestDoubler"}}}},
      {"connections", Json::array({Json::array({"c.y", "x.u"})})}};
  LoadOptions allow;
  allow.plugins = PluginPolicy::Allow;
  EXPECT_NO_THROW(load_diagram_json(doc, "inline", ".", allow));
  const Json bad = {
      {"version", 1}, {"plugins", {"missing/libnothing.so"}}, {"blocks", Json::array()}};
  EXPECT_THROW_MSG(load_diagram_json(bad, "inline.json", "/some/dir", allow), DiagramError,
                   "inline.json:/plugins/0",
                   "plugin \"/some/dir/missing/libnothing.so\": No such file");
}

TEST(Plugin, MissingFile) {
  EXPECT_THROW_MSG(load_plugin("/nonexistent/libfoo.so"), Error,
                   "plugin \"/nonexistent/libfoo.so\": no such file");
}

TEST(Plugin, NotASharedLibrary) {
  EXPECT_THROW_MSG(load_plugin(BLOCKSIM_SOURCE_DIR "/README.md"), Error, "cannot be loaded",
                   "is it a shared library");
}

TEST(Plugin, MissingEntryPoint) {
  EXPECT_THROW_MSG(load_plugin(TEST_NO_ENTRY_PLUGIN), Error,
                   "no blocksim entry point (blocksim_plugin_register_v1)",
                   "BLOCKSIM_PLUGIN(registry)");
}

TEST(Plugin, AbiMismatch) {
  EXPECT_THROW_MSG(load_plugin(TEST_ABI_PLUGIN), Error, "built for blocksim plugin ABI 999",
                   "this blocksim has ABI 4", "rebuild the plugin");
}

TEST(Plugin, TypeNameClash) {
  EXPECT_THROW_MSG(load_plugin(TEST_CLASH_PLUGIN), Error,
                   "block type \"Gain\" is already registered", "rename the plugin's block type");
}
