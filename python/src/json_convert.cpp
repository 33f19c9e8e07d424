#include <pybind11/numpy.h>

#include <cmath>

#include "bindings.hpp"

namespace blocksim::python {

Json to_json(py::handle v) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow == 0 && !(i == -1 && PyErr_Occurred())) return i;
    PyErr_Clear();
    // Beyond 64 bits: as a double (+-inf past 1e308), so range checks report the value.
    const double d = PyLong_AsDouble(v.ptr());
    if (d == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return overflow < 0 ? -INFINITY : INFINITY;
    }
    return d;
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    Json out = Json::object();
    for (auto item : v.cast<py::dict>())
      out[py::str(item.first).cast<std::string>()] = to_json(item.second);
    return out;
  }
  if (py::isinstance<py::array>(v)) return to_json(v.attr("tolist")());
  if (py::hasattr(v, "item") && py::hasattr(v, "dtype"))
    return to_json(v.attr("item")());  // NumPy scalar
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    Json out = Json::array();
    for (auto item : v) out.push_back(to_json(item));
    return out;
  }
  throw py::type_error("cannot use a value of type " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>() +
                       " as a parameter (numbers, strings, lists and arrays are)");
}

py::object from_json(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(v.get<bool>());
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return py::int_(v.get<long long>());
    case Json::value_t::number_float:
      return py::float_(v.get<double>());
    case Json::value_t::string:
      return py::str(v.get<std::string>());
    case Json::value_t::array: {
      py::list out;
      for (const auto& x : v) out.append(from_json(x));
      return std::move(out);
    }
    case Json::value_t::object: {
      py::dict out;
      for (auto it = v.begin(); it != v.end(); ++it) out[py::str(it.key())] = from_json(it.value());
      return std::move(out);
    }
    default:
      return py::none();
  }
}

}  // namespace blocksim::python
