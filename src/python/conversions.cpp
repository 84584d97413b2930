#include "python/conversions.h"

#include <sstream>

namespace rbc::python {

py::array_t<double> vertices_array(const std::vector<double>& x) {
  const py::ssize_t n = static_cast<py::ssize_t>(x.size() / 3);
  py::array_t<double> a({n, py::ssize_t{3}});
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

std::vector<double> flat_coordinates(const py::handle& array, int n) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a) throw py::value_error("coordinates: expected an array of numbers");
  if (a.size() != 3 * static_cast<py::ssize_t>(n))
    throw py::value_error("coordinates: expected " + std::to_string(n) + "×3 values (the scene's mesh), got " +
                          std::to_string(a.size()));
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::object to_python(const nlohmann::json& j) {
  // The json module parses exactly what summary.json holds (NaN never occurs: it is written null).
  return py::module_::import("json").attr("loads")(j.dump());
}

namespace {

std::string toml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return std::to_string(v.cast<long long>());
  if (py::isinstance<py::float_>(v)) {
    std::ostringstream os;
    os.precision(17);
    os << v.cast<double>();
    const std::string s = os.str();
    return s.find_first_of(".eEin") == std::string::npos ? s + ".0" : s;  // TOML floats need a dot or exponent
  }
  if (py::isinstance<py::str>(v)) {
    std::string q = "\"";
    for (char c : v.cast<std::string>()) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    for (const py::handle& e : v) s += (s.size() > 1 ? ", " : "") + toml_value(e);
    return s + "]";
  }
  throw py::type_error("set: values must be bool, int, float, str or a list of them, got " +
                       py::str(v.get_type()).cast<std::string>());
}

}  // namespace

std::vector<std::string> overrides_of(const py::dict& set) {
  std::vector<std::string> out;
  for (const auto& [k, v] : set) out.push_back(py::str(k).cast<std::string>() + "=" + toml_value(v));
  return out;
}

}  // namespace rbc::python
