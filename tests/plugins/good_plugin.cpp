// A well-formed test plugin: TestDoubler, y = 2 u.
#include "blocksim/plugin.hpp"

namespace {
class TestDoubler : public blocksim::Block {
 public:
  static constexpr const char* kType = "TestDoubler";
  static constexpr const char* kDoc = "y = 2 u (test plugin)";
  struct Params {};
  static const blocksim::ParamTable<Params>& param_table() {
    static const blocksim::ParamTable<Params> t;
    return t;
  }
  explicit TestDoubler(const Params&) {
    add_input("u");
    add_output("y");
  }
  void calc_output(const blocksim::Context& ctx, int, double* y) const override {
    y[0] = 2 * ctx.in(0);
  }
};
}  // namespace

BLOCKSIM_PLUGIN(registry) { registry.add<TestDoubler>(); }
