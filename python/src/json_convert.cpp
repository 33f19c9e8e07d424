#include <pybind11/numpy.h>

#include <cmath>

#include "bindings.hpp"
#include "blocksim/errors.hpp"

namespace blocksim::python {

std::string path_from(py::handle path, const char* what) {
  try {
    return py::module_::import("os").attr("fspath")(path).cast<std::string>();
  } catch (const std::exception&) {
    throw ParamError(what, "expected a path (str or os.PathLike), got " +
                               py::str(py::type::of(path).attr("__name__")).cast<std::string>());
  }
}

namespace {

// Python values may nest arbitrarily deep or contain themselves: the walk is bounded like the
// JSON reader's (kMaxJsonDepth), so a cyclic list is an error, not a stack overflow.
constexpr int kMaxDepth = 256;
constexpr long long kMaxExactInteger = 1LL << 53;

Json convert(py::handle v, int depth) {
  if (depth > kMaxDepth)
    throw ParamError(
        "",
        "value nested deeper than " + std::to_string(kMaxDepth) + " levels (or it contains itself)",
        "parameters are numbers, strings and (nested) lists of them");
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    // Beyond 2^53 a double is not exact; the JSON reader rejects such integers too.
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow == 0 && !(i == -1 && PyErr_Occurred()) && i <= kMaxExactInteger &&
        i >= -kMaxExactInteger)
      return i;
    PyErr_Clear();
    std::string digits = py::str(v).cast<std::string>();
    if (digits.size() > 60) digits = digits.substr(0, 57) + "...";
    throw ParamError("", "integer " + digits + " is beyond 2^53 and cannot be represented exactly",
                     "pass a float (e.g. 1e16) if an approximation is meant");
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    Json out = Json::object();
    for (auto item : v.cast<py::dict>())
      out[py::str(item.first).cast<std::string>()] = convert(item.second, depth + 1);
    return out;
  }
  if (py::isinstance<py::array>(v)) return convert(v.attr("tolist")(), depth + 1);
  if (py::hasattr(v, "item") && py::hasattr(v, "dtype"))
    return convert(v.attr("item")(), depth + 1);  // NumPy scalar
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    Json out = Json::array();
    for (auto item : v) out.push_back(convert(item, depth + 1));
    return out;
  }
  throw py::type_error("cannot use a value of type " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>() +
                       " as a parameter (numbers, strings, lists and arrays are)");
}

}  // namespace

Json to_json(py::handle v) { return convert(v, 0); }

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
