// Python-defined blocks (for prototyping): subclass blocksim.Block and override output(),
// derivatives(), ... Each call acquires the GIL and wraps the engine's buffers as NumPy views,
// so such blocks cost microseconds per evaluation where C++ blocks cost nanoseconds.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/trampoline_self_life_support.h>

#include "bindings.hpp"
#include "blocksim/block.hpp"

namespace blocksim::python {
namespace {

py::array_t<double> mutable_view(double* p, int n) {
  return py::array_t<double>({n}, {sizeof(double)}, p, py::capsule(p, [](void*) {}));
}
py::array_t<double> const_view(const double* p, int n) {
  auto a = py::array_t<double>({n}, {sizeof(double)}, p, py::capsule(p, [](void*) {}));
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// The block's view of its context, as handed to Python methods.
struct PyContext {
  const Context* ctx;
  const Block* block;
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
    py::function f = py::get_override(static_cast<const Block*>(this), "output");
    if (!f) throw Error("Python block: output(ctx, port, y) is not defined");
    f(PyContext{&ctx, this}, port, mutable_view(y, outputs()[port].width));
  }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Block*>(this), "derivatives");
    if (!f) throw Error("Python block with states: derivatives(ctx, dx) is not defined");
    f(PyContext{&ctx, this}, mutable_view(dx, num_states()));
  }
  void calc_zero_crossings(const Context& ctx, double* g) const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Block*>(this), "zero_crossings");
    if (f) f(PyContext{&ctx, this}, mutable_view(g, static_cast<int>(zero_crossings().size())));
  }
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Block*>(this), "on_zero_crossing");
    if (!f) return;
    f(index, rising, PyContext{&ctx, this}, mutable_view(ctx.x_mut(), num_states()),
      mutable_view(ctx.xd_mut(), num_discrete_states()));
  }
  void on_sample_hit(int sample, EventContext& ctx) const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Block*>(this), "on_sample_hit");
    if (!f) return;
    f(sample, PyContext{&ctx, this}, mutable_view(ctx.xd_mut(), num_discrete_states()));
  }
};

}  // namespace

void bind_block(py::module_& m) {
  py::class_<PyContext>(m, "Context", "What a block sees: time, its states and its inputs.")
      .def_property_readonly("t", [](const PyContext& c) { return c.ctx->time(); })
      .def_property_readonly(
          "x", [](const PyContext& c) { return const_view(c.ctx->x(), c.block->num_states()); })
      .def_property_readonly("xd",
                             [](const PyContext& c) {
                               return const_view(c.ctx->xd(), c.block->num_discrete_states());
                             })
      .def(
          "u", [](const PyContext& c, int i) { return c.ctx->in(i); }, py::arg("port") = 0,
          "first element of input `port`")
      .def(
          "input",
          [](const PyContext& c, int i) {
            return const_view(c.ctx->input(i), c.ctx->input_width(i));
          },
          py::arg("port"))
      .def("connected", [](const PyContext& c, int i) { return c.ctx->connected(i); });

  py::class_<Block, PyBlock, py::smart_holder>(m, "Block", R"doc(
Base class of Python-defined blocks (prototyping; much slower than C++ blocks).

Declare ports and states in __init__, then override:
  output(ctx, port, y)           fill y (a NumPy view) with output `port`
  derivatives(ctx, dx)           fill dx with dx/dt (blocks with states)
  zero_crossings(ctx, g)         fill g, one value per declared zero crossing
  on_zero_crossing(i, rising, ctx, x, xd)   change states x, xd (views) at an event
  on_sample_hit(i, ctx, xd)      update discrete states at a sample hit
Methods must not store anything on self while running: the solver calls them at trial states.)doc")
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
