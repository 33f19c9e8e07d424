// LookupModes: the base of the lookup tables (Lookup1D, Lookup2D): the modes, zero crossings,
// initialisation and mode refresh of their inputs, one axis per watched input element.
//
// Each watched element (an input port and element, on one axis) has a mode, the interval of
// the axis's switching points it lies in, as a discrete state (in the order watched, the
// block's only discrete states), and two zero crossings, its lower and upper switching point
// (see blocks/src/lookup_axis.hpp). initialize() sets the modes from the inputs; when an input
// jumps at another block's event, a mode refresh (a time event at that instant, see
// blocks/src/support.hpp) corrects them. A derived block evaluates its table from the modes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "blocksim/block.hpp"

namespace blocksim {
namespace support {
class LookupAxis;
}

class LookupModes : public Block {
 public:
  ~LookupModes() override;
  void calc_zero_crossings(const Context& ctx, double* g) const final;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const final;
  void initialize(EventContext& ctx) const final;
  double next_time_event(const Context& ctx) const final;
  void on_time_event(EventContext& ctx) const final;

 protected:
  LookupModes();
  // Adds an axis; returns its index.
  int add_axis(std::unique_ptr<support::LookupAxis> axis);
  // Watches element `index` of input `port` (added before) on axis `axis`: a mode and the zero
  // crossings "<name>lower" and "<name>upper".
  void watch(int axis, int port, int index, const std::string& name);
  const support::LookupAxis& axis(int a) const { return *axes_[a]; }

 private:
  struct Watch {
    int axis, port, index;
  };
  double input_of(const Context& ctx, const Watch& w) const { return ctx.input(w.port)[w.index]; }
  std::vector<std::unique_ptr<support::LookupAxis>> axes_;
  std::vector<Watch> watches_;
};

}  // namespace blocksim
