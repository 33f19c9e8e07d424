// What a block declares in its constructor: Feedthrough::all() covers inputs declared later too.
#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// y = u, with the output declared before the input.
class OutputFirst : public Block {
 public:
  OutputFirst() {
    add_output("y");
    add_input("u");
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.input(0)[0]; }
};

TEST(Feedthrough, AllCoversInputsDeclaredAfterTheOutput) {
  const OutputFirst b;
  EXPECT_EQ(b.outputs()[0].feedthrough, std::vector<int>{0});
  Diagram d;  // a loop through it is algebraic, so it must be found
  d.add_block("a", std::make_shared<OutputFirst>());
  d.add_block("b", std::make_shared<OutputFirst>());
  d.connect("a.y", "b.u");
  d.connect("b.y", "a.u");
  EXPECT_THROW_MSG(Model{d}, DiagramError, "algebraic loop");
}

}  // namespace
}  // namespace blocksim
