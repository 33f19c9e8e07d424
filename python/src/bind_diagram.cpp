// Diagrams, loading/saving, compiled models and simulate(). simulate() releases the GIL, so
// threads run simulations concurrently; on the main thread it still notices Ctrl-C (every ~5 ms
// it takes the GIL and runs Python's signal handlers) and stops with blocksim.Interrupted.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <optional>

#include "bindings.hpp"
#include "blocksim/describe.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "blocksim/snapshot.hpp"

namespace blocksim::python {
namespace {

// Every setting (Python's Diagram.options shows them all, not only those that differ).
Json options_json(const SimOptions& o) { return sim_option_table().to_json(o); }

std::vector<Override> overrides_from(const py::dict& d) {
  std::vector<Override> out;
  for (auto item : d)
    out.push_back({py::str(item.first).cast<std::string>(), to_json(item.second)});
  return out;
}

// A diagram's plugins are code: loaded only with allow_plugins=True (or when the user loaded
// them with load_plugin() already).
// `override_syntax`: how messages name an override, as the Python caller passed it.
LoadOptions load_options(const py::dict& overrides, bool allow_plugins,
                         const std::string& override_syntax) {
  LoadOptions o;
  o.overrides = overrides_from(overrides);
  o.override_syntax = override_syntax;
  if (allow_plugins) o.plugins = PluginPolicy::Allow;
  return o;
}

py::tuple file_tuple(DiagramFile f) {
  py::dict info;
  info["description"] = f.description;
  info["parameters"] = from_json(f.parameters);
  info["metadata"] = from_json(f.metadata);
  info["plugins"] = f.plugins;
  info["path"] = f.path;
  info["source"] = from_json(*f.source);
  info["notes"] = f.notes;
  return py::make_tuple(std::move(f.diagram), from_json(options_json(f.options)), info);
}

bool on_main_thread() {
  py::module_ threading = py::module_::import("threading");
  const py::object main_ident = threading.attr("main_thread")().attr("ident");
  return main_ident.equal(threading.attr("get_ident")());
}

// Python's signal handlers run on the main thread only, and only when something calls them
// while simulate() holds no GIL: the engine polls this about every millisecond, and every 5 ms
// it takes the GIL and runs them. The exception a handler raised (KeyboardInterrupt) is kept.
struct SignalWatch {
  std::chrono::steady_clock::time_point next{};
  std::optional<py::error_already_set> raised;
};

}  // namespace

// Simulation settings from keyword arguments: every value that cannot be a setting is a
// ParamError naming it (a ValueError), like the values the settings parser rejects.
// x0={"motor": [0, 1], "lag": 0.5}: each block's whole initial state vector.
std::vector<std::pair<std::string, std::vector<double>>> x0_from(py::handle value) {
  if (!py::isinstance<py::dict>(value))
    throw ParamError("x0", "expected a dict {block: value or sequence of values}");
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (auto item : py::reinterpret_borrow<py::dict>(value)) {
    const std::string name = py::str(item.first).cast<std::string>();
    const Json v = to_json(item.second);
    std::vector<double> values;
    for (const Json& e : v.is_array() ? v : Json::array({v})) {
      if (!e.is_number())
        throw ParamError("x0", "block \"" + name + "\": expected numbers, got " + e.dump());
      values.push_back(e.get<double>());
    }
    out.emplace_back(name, std::move(values));
  }
  return out;
}

namespace {

SimOptions unchecked_sim_options(const py::dict& options) {
  Json j = Json::object();
  std::shared_ptr<const Snapshot> initial_state;
  std::vector<std::pair<std::string, std::vector<double>>> x0;
  std::string out_dir;
  bool overwrite = false;
  for (auto item : options) {
    const std::string key = py::str(item.first).cast<std::string>();
    // The user's own choices, never a diagram's: where files the diagram writes go.
    if (key == "out_dir") {
      if (!item.second.is_none()) {
        out_dir = path_from(item.second, "out_dir");
        if (out_dir.empty() || out_dir.find('\0') != std::string::npos)
          throw ParamError(key, "must be a folder path, not empty and without NUL bytes");
      }
      continue;
    }
    if (key == "overwrite") {
      if (!py::isinstance<py::bool_>(item.second)) throw ParamError(key, "expected True or False");
      overwrite = item.second.cast<bool>();
      continue;
    }
    if (key == "initial_state") {
      if (!item.second.is_none()) {
        if (!py::isinstance<Snapshot>(item.second))
          throw ParamError(key,
                           "expected a blocksim.Snapshot (Result.final_state, "
                           "Snapshot.load(path))");
        initial_state = item.second.cast<std::shared_ptr<Snapshot>>();
      }
      continue;
    }
    if (key == "x0") {
      if (!item.second.is_none()) x0 = x0_from(item.second);
      continue;
    }
    try {
      j[key] = to_json(item.second);
    } catch (py::error_already_set& e) {
      ParamError pe(key, "cannot use this value as a setting (" + std::string(e.what()) + ")");
      pe.add_context("simulation");
      throw pe;
    } catch (const std::exception& e) {
      ParamError pe(key, e.what());
      pe.add_context("simulation");
      throw pe;
    }
  }
  SimOptions o = sim_options_from_json(j);
  o.initial_state = std::move(initial_state);
  o.x0 = std::move(x0);
  o.out_dir = std::move(out_dir);
  o.overwrite = overwrite;
  return o;
}

void check_for(const Model* model, const SimOptions& o) {
  if (model && o.initial_state) check_snapshot_fits(*o.initial_state, *model);
  check_sim_options(o);
}

}  // namespace

SimOptions sim_options_from(const py::dict& options, const Model* model) {
  SimOptions o = unchecked_sim_options(options);
  check_for(model, o);
  return o;
}

CompiledRun::CompiledRun(const Diagram& diagram, const py::dict& settings)
    : options(unchecked_sim_options(settings)), model(diagram, model_options(options)) {
  check_for(&model, options);
}

void run_watched(SimOptions opt, const std::function<void(const SimOptions&)>& body) {
  auto watch = std::make_shared<SignalWatch>();
  if (on_main_thread())
    opt.interrupt = [w = watch.get()] {
      if (w->raised) return true;
      const auto now = std::chrono::steady_clock::now();
      if (now < w->next) return false;
      w->next = now + std::chrono::milliseconds(5);
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() == 0) return false;
      w->raised.emplace();  // takes the handler's exception out of Python's error state
      return true;
    };
  try {
    py::gil_scoped_release release;
    body(opt);
  } catch (const Interrupted&) {
    // A handler that raised something else than KeyboardInterrupt: that exception, as is.
    if (watch->raised && !watch->raised->matches(PyExc_KeyboardInterrupt)) {
      watch->raised->restore();
      throw py::error_already_set();
    }
    throw;  // -> blocksim.Interrupted (a KeyboardInterrupt) with .result
  }
}

namespace {

Result run(const Model& model, const SimOptions& opt) {
  Result r;
  run_watched(opt, [&](const SimOptions& o) { r = simulate(model, o); });
  return r;
}

}  // namespace

void bind_diagram(py::module_& m) {
  py::class_<Diagram>(m, "Diagram", "Blocks by name and their connections (the C++ core).")
      .def(py::init<>())
      .def(
          "add",
          [](Diagram& d, const std::string& type, const std::string& name, py::dict params) {
            d.add(type, name, to_json(params));
          },
          py::arg("type"), py::arg("name"), py::arg("params") = py::dict())
      .def(
          "add_block",
          [](Diagram& d, const std::string& name, std::shared_ptr<Block> block,
             const std::string& type) { d.add_block(name, std::move(block), type); },
          py::arg("name"), py::arg("block"), py::arg("type") = "Python")
      .def(
          "add_subsystem",
          [](Diagram& d, const std::string& name, const Diagram& inner) {
            d.add_subsystem(name, inner);
          },
          py::arg("name"), py::arg("diagram"))
      .def("connect", py::overload_cast<const std::string&, const std::string&>(&Diagram::connect),
           py::arg("src"), py::arg("dst"))
      .def("remove", py::overload_cast<const std::vector<std::string>&>(&Diagram::remove),
           py::arg("names"))
      .def("disconnect", py::overload_cast<const std::string&>(&Diagram::disconnect),
           py::arg("dst"))
      .def("disconnect",
           py::overload_cast<const std::string&, const std::string&>(&Diagram::disconnect),
           py::arg("src"), py::arg("dst"))
      .def(
          "set_params",
          [](Diagram& d, const std::string& name, py::dict params) {
            d.set_params(name, to_json(params));
          },
          py::arg("name"), py::arg("params"))
      .def("copy", [](const Diagram& d) { return Diagram(d); })
      .def("block_names",
           [](const Diagram& d) {
             std::vector<std::string> out;
             for (const auto& e : d.entries()) out.push_back(e.name);
             return out;
           })
      .def("has_block", &Diagram::has_block, py::arg("name"))
      .def("block_type", [](const Diagram& d, const std::string& n) { return d.entry(n).type; })
      .def("block_params",
           [](const Diagram& d, const std::string& n) { return from_json(d.entry(n).params); })
      .def("ports",
           [](const Diagram& d, const std::string& n) {
             const Block& b = *d.entry(n).block;
             py::dict out;
             std::vector<std::pair<std::string, int>> in, o;
             for (const auto& p : b.inputs()) in.emplace_back(p.name, p.width);
             for (const auto& p : b.outputs()) o.emplace_back(p.name, p.width);
             out["inputs"] = in;
             out["outputs"] = o;
             return out;
           })
      .def("connections",
           [](const Diagram& d) {
             std::vector<std::pair<std::string, std::string>> out;
             for (const auto& c : d.connections())
               out.emplace_back(d.port_name(c.from, true), d.port_name(c.to, false));
             return out;
           })
      .def(
          "to_json",
          [](const Diagram& d, py::object options, const std::string& description) {
            SimOptions o;
            if (!options.is_none()) o = sim_options_from_json(to_json(options));
            return from_json(diagram_to_json(d, options.is_none() ? nullptr : &o, description));
          },
          py::arg("options") = py::none(), py::arg("description") = "")
      .def("to_dot", &diagram_to_dot);

  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "A diagram compiled to flat form.")
      .def(py::init([](const Diagram& d, py::dict options) {
             return std::make_shared<Model>(d, model_options(sim_options_from(options)));
           }),
           py::arg("diagram"), py::arg("options") = py::dict(),
           "options: the run's settings (algebraic_loops is the one compiling reads)")
      .def_property_readonly("num_states", &Model::num_states)
      .def("signals", [](const Model& mo) {
        std::vector<std::string> out;
        for (const auto& s : mo.signals()) out.push_back(s.name);
        return out;
      });

  m.def(
      "simulate",
      [](const Diagram& d, py::dict options) {
        CompiledRun c(d, options);
        return run(c.model, std::move(c.options));
      },
      py::arg("diagram"), py::arg("options"),
      "run a diagram; options as in the \"simulation\" JSON");
  m.def(
      "simulate_model",
      [](const Model& model, py::dict options) {
        return run(model, sim_options_from(options, &model));
      },
      py::arg("model"), py::arg("options"));
  m.def(
      "load_file",
      [](const std::string& path, py::dict overrides, bool allow_plugins,
         const std::string& override_syntax) {
        return file_tuple(
            load_diagram_file(path, load_options(overrides, allow_plugins, override_syntax)));
      },
      py::arg("path"), py::arg("overrides") = py::dict(), py::arg("allow_plugins") = false,
      py::arg("override_syntax") = "overrides={\"%\": ...}", "-> (Diagram, options, info)");
  m.def(
      "load_json",
      [](py::dict doc, const std::string& origin, const std::string& base_dir, py::dict overrides,
         bool allow_plugins, const std::string& override_syntax) {
        return file_tuple(
            load_diagram_json(to_json(doc), origin, base_dir,
                              load_options(overrides, allow_plugins, override_syntax)));
      },
      py::arg("doc"), py::arg("origin") = "<dict>", py::arg("base_dir") = ".",
      py::arg("overrides") = py::dict(), py::arg("allow_plugins") = false,
      py::arg("override_syntax") = "overrides={\"%\": ...}");
  m.def(
      "set_block_parameter",
      [](Diagram& d, const std::string& target, py::handle value, py::dict parameters) {
        set_block_parameter(d, to_json(parameters), {target, to_json(value)});
      },
      py::arg("diagram"), py::arg("target"), py::arg("value"), py::arg("parameters"),
      "sets \"block.param\" as loading a file with it would (expressions of `parameters` for "
      "numeric kinds, text as it is)");
  m.def("default_options", [] { return from_json(options_json(SimOptions{})); });
  m.def(
      "simulation_settings", [] { return describe_sim_options_text(); },
      "the simulation settings (name, kind, default, range, meaning), from the engine's table");
  m.def(
      "time_cpp_run",
      [](const Model& model, py::dict options, int repetitions) {
        // Median wall time of `repetitions` runs timed inside C++ (the reference for the
        // Python-overhead benchmark).
        const SimOptions opt = sim_options_from(options);
        py::gil_scoped_release release;
        std::vector<double> times;
        for (int i = 0; i < repetitions; ++i) {
          const auto t0 = std::chrono::steady_clock::now();
          simulate(model, opt);
          times.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(times.begin(), times.end());
        return times[times.size() / 2];
      },
      py::arg("model"), py::arg("options"), py::arg("repetitions") = 21);
}

}  // namespace blocksim::python
