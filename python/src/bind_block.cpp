// Python-defined blocks (for prototyping): subclass blocksim.Block and override output(),
// derivatives(), ... Each call acquires the GIL and hands Python copies of the engine's values
// (NumPy arrays the callback may keep: they never point into the engine's buffers; what it writes
// into y, dx, g, x, xd is copied back after the call) and a Context that is valid during the
// call only. So such blocks cost microseconds per evaluation where C++ blocks cost nanoseconds,
// and nothing a Python block does can reach freed or neighbouring memory.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/trampoline_self_life_support.h>

#include <cstring>
#include <sstream>
#include <string>

#include "bindings.hpp"
#include "blocksim/block.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim::python {
namespace {

// A NumPy array holding a copy of n values.
py::array_t<double> copy_of(const double* p, int n, bool writeable) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  if (n > 0) std::memcpy(a.mutable_data(), p, sizeof(double) * static_cast<std::size_t>(n));
  if (!writeable)
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A buffer handed to Python to fill (y, dx, g, x, xd): a copy in, copied back after the call.
class Scratch {
 public:
  Scratch(double* p, int n) : p_(p), n_(n), a_(copy_of(p, n, true)) {}
  py::handle array() const { return a_; }
  // Copies what the callback wrote; `name` is the argument's name in messages. It may have
  // reshaped the array (same size); resizing it in place would lose the values: an Error.
  void copy_back(const char* name) const {
    const auto* raw = py::detail::array_proxy(a_.ptr());
    if (a_.size() != n_ || !(raw->flags & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_))
      throw Error(std::string(name) + " was resized to " + std::to_string(a_.size()) +
                      " values; it must keep its " + std::to_string(n_),
                  std::string("write into it (") + name + "[:] = ...), do not resize it");
    if (n_ > 0) std::memcpy(p_, a_.data(), sizeof(double) * static_cast<std::size_t>(n_));
  }

 private:
  double* p_;
  int n_;
  py::array_t<double> a_;
};

// A method that fills an array returns None; a value returned instead would be lost.
void returns_nothing(const char* method, const py::object& returned, const char* array) {
  if (returned.is_none()) return;
  throw Error(
      std::string(method) + "() returned a value (" +
          excerpt(py::str(py::type::of(returned).attr("__name__")).cast<std::string>(), 40) +
          "), which the engine does not read",
      std::string("write the values into ") + array + " (" + array +
          "[0] = ...) and "
          "return nothing");
}

// The block's view of its context, as handed to Python methods. `ctx` is cleared when the call
// returns, so a Context kept by Python raises instead of reading a finished run's memory.
struct PyContext {
  const Context* ctx;
  const Block* block;

  const Context& get() const {
    if (!ctx)
      throw std::runtime_error(
          "this Context belonged to a Python block call that has returned; it is valid only "
          "during that call (copy what you need: ctx.t, ctx.x.copy(), ctx.u(0))");
    return *ctx;
  }
  // Checks an input port index (no negative indexing: ports are numbers, not positions).
  const Context& input(int i) const {
    const Context& c = get();
    const int n = static_cast<int>(block->inputs().size());
    if (i < 0 || i >= n)
      throw py::index_error(
          "input port " + std::to_string(i) + " is out of range: the block has " +
          (n == 0 ? std::string("no inputs")
                  : std::to_string(n) +
                        (n == 1 ? " input (port 0)"
                                : " inputs (ports 0 to " + std::to_string(n - 1) + ")")));
    return c;
  }
};

// Owns the Python Context of one call and invalidates it afterwards.
class ScopedContext {
 public:
  ScopedContext(const Context& c, const Block* b) : obj_(py::cast(PyContext{&c, b})) {}
  ~ScopedContext() { py::cast<PyContext&>(obj_).ctx = nullptr; }
  ScopedContext(const ScopedContext&) = delete;
  ScopedContext& operator=(const ScopedContext&) = delete;
  py::handle get() const { return obj_; }

 private:
  py::object obj_;
};

// Public access to the protected declaration methods, and the trampoline.
class PyBlock : public Block, public py::trampoline_self_life_support {
 public:
  using Block::add_discrete_states;
  using Block::add_input;
  using Block::add_output;
  using Block::add_sample_time;
  using Block::add_states;
  using Block::add_zero_crossing;
  PyBlock() = default;

  void calc_output(const Context& ctx, int port, double* y) const override {
    py::gil_scoped_acquire gil;
    call("output", ctx.time(), [&] {
      py::function f = py::get_override(static_cast<const Block*>(this), "output");
      if (!f) throw Error("Python block: output(ctx, port, y) is not defined");
      ScopedContext pc(ctx, this);
      Scratch out(y, outputs()[port].width);
      returns_nothing("output", f(pc.get(), port, out.array()), "y");
      out.copy_back("y");
    });
  }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    py::gil_scoped_acquire gil;
    call("derivatives", ctx.time(), [&] {
      py::function f = py::get_override(static_cast<const Block*>(this), "derivatives");
      if (!f) throw Error("Python block with states: derivatives(ctx, dx) is not defined");
      ScopedContext pc(ctx, this);
      Scratch d(dx, num_states());
      returns_nothing("derivatives", f(pc.get(), d.array()), "dx");
      d.copy_back("dx");
    });
  }
  void calc_zero_crossings(const Context& ctx, double* g) const override {
    py::gil_scoped_acquire gil;
    call("zero_crossings", ctx.time(), [&] {
      py::function f = py::get_override(static_cast<const Block*>(this), "zero_crossings");
      if (!f) return;
      ScopedContext pc(ctx, this);
      Scratch gs(g, static_cast<int>(zero_crossings().size()));
      returns_nothing("zero_crossings", f(pc.get(), gs.array()), "g");
      gs.copy_back("g");
    });
  }
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override {
    py::gil_scoped_acquire gil;
    call("on_zero_crossing", ctx.time(), [&] {
      py::function f = py::get_override(static_cast<const Block*>(this), "on_zero_crossing");
      if (!f) return;
      ScopedContext pc(ctx, this);
      Scratch x(ctx.x_mut(), num_states()), xd(ctx.xd_mut(), num_discrete_states());
      f(index, rising, pc.get(), x.array(), xd.array());
      x.copy_back("x");
      xd.copy_back("xd");
    });
  }
  void on_sample_hit(int sample, EventContext& ctx) const override {
    py::gil_scoped_acquire gil;
    call("on_sample_hit", ctx.time(), [&] {
      py::function f = py::get_override(static_cast<const Block*>(this), "on_sample_hit");
      if (!f) return;
      ScopedContext pc(ctx, this);
      Scratch xd(ctx.xd_mut(), num_discrete_states());
      f(sample, pc.get(), xd.array());
      xd.copy_back("xd");
    });
  }

 private:
  // Runs one Python method (looked up, given copies, its writes copied back). A Python exception
  // becomes a blocksim Error (the engine adds the block's name); KeyboardInterrupt (Python ran
  // the SIGINT handler while the block's code ran) stops the run as Interrupted.
  template <class F>
  static void call(const char* method, double t, F&& f) {
    try {
      f();
    } catch (py::error_already_set& e) {
      std::ostringstream when;
      when.precision(10);
      when << t;
      if (e.matches(PyExc_KeyboardInterrupt))
        throw Interrupted("interrupted at t = " + when.str(), t);
      throw Error(std::string("Python exception in ") + method + "() at t = " + when.str() + ": " +
                  e.what());  // "ValueError: ...", then the traceback
    }
  }
};

}  // namespace

void bind_block(py::module_& m) {
  py::class_<PyContext>(m, "Context",
                        "What a block sees during one call: time, its states and its inputs. "
                        "Valid only during the call it is passed to; arrays are copies.")
      .def_property_readonly("t", [](const PyContext& c) { return c.get().time(); })
      .def_property_readonly(
          "x",
          [](const PyContext& c) { return copy_of(c.get().x(), c.block->num_states(), false); },
          "continuous states (a read-only copy)")
      .def_property_readonly(
          "xd",
          [](const PyContext& c) {
            return copy_of(c.get().xd(), c.block->num_discrete_states(), false);
          },
          "discrete states (a read-only copy)")
      .def_property_readonly(
          "num_inputs",
          [](const PyContext& c) { return static_cast<int>(c.block->inputs().size()); })
      .def(
          "u", [](const PyContext& c, int i) { return c.input(i).in(i); }, py::arg("port") = 0,
          "first element of input `port`; IndexError when there is no such port")
      .def(
          "input",
          [](const PyContext& c, int i) {
            const Context& ctx = c.input(i);
            return copy_of(ctx.input(i), ctx.input_width(i), false);
          },
          py::arg("port"), "input `port` (a read-only copy); IndexError when there is no such port")
      .def(
          "connected", [](const PyContext& c, int i) { return c.input(i).connected(i); },
          py::arg("port"));

  py::class_<Block, PyBlock, py::smart_holder>(m, "Block", R"doc(
Base class of Python-defined blocks (prototyping; much slower than C++ blocks).

Declare ports and states in __init__, then override:
  output(ctx, port, y)           fill y (a NumPy array) with output `port`
  derivatives(ctx, dx)           fill dx with dx/dt (blocks with states)
  zero_crossings(ctx, g)         fill g, one value per declared zero crossing
  on_zero_crossing(i, rising, ctx, x, xd)   change states x, xd (views) at an event
  on_sample_hit(i, ctx, xd)      update discrete states at a sample hit
The arrays are copies (what a method writes into y, dx, g, x, xd is copied back when it
returns); ctx is valid only during the call. An exception raised in a method stops the run with
a SolverError naming the block. Methods must not store anything on self while running: the
solver calls them at trial states.)doc")
      .def(py::init<>())
      .def(
          "add_input",
          [](PyBlock& b, const std::string& name, int width, bool optional) {
            return b.add_input(name, width, optional);
          },
          py::arg("name"), py::arg("width") = 1, py::arg("optional") = false)
      .def(
          "add_output",
          [](PyBlock& b, const std::string& name, int width, py::object feedthrough) {
            Feedthrough ft = Feedthrough::all();
            if (py::isinstance<py::bool_>(feedthrough))
              ft = feedthrough.cast<bool>() ? Feedthrough::all() : Feedthrough::none();
            else if (!feedthrough.is_none())
              ft = Feedthrough::inputs(feedthrough.cast<std::vector<int>>());
            return b.add_output(name, width, ft);
          },
          py::arg("name"), py::arg("width") = 1, py::arg("feedthrough") = true,
          "feedthrough: True (all inputs), False, or a list of input indices")
      .def("add_states", [](PyBlock& b, const std::vector<double>& x0) { return b.add_states(x0); })
      .def("add_discrete_states",
           [](PyBlock& b, const std::vector<double>& xd0) { return b.add_discrete_states(xd0); })
      .def(
          "add_zero_crossing",
          [](PyBlock& b, const std::string& name, int direction) {
            if (direction < -1 || direction > 1)
              throw ParamError("direction",
                               "must be +1 (rising), -1 (falling) or 0 (either), got " +
                                   std::to_string(direction));
            return b.add_zero_crossing(name, static_cast<Crossing>(direction));
          },
          py::arg("name"), py::arg("direction") = 0, "direction: +1 rising, -1 falling, 0 either")
      .def(
          "add_sample_time",
          [](PyBlock& b, double period, double offset) {
            return b.add_sample_time(period, offset);
          },
          py::arg("period"), py::arg("offset") = 0.0)
      .def_property_readonly("num_states", &Block::num_states);
}

}  // namespace blocksim::python
