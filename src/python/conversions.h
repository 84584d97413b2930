#pragma once
// Between Python values and rbcshape's: coordinates as N×3 numpy arrays, summaries as dicts,
// --set overrides from a dict of Python values.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rbc::python {

namespace py = pybind11;

/// Flat 3·N coordinates as a fresh N×3 float64 array.
py::array_t<double> vertices_array(const std::vector<double>& x);

/// An N×3 (or 3·N) array as flat coordinates; ValueError unless it holds exactly 3·n values.
std::vector<double> flat_coordinates(const py::handle& array, int n);

/// JSON as plain Python objects (dict, list, float, int, str, bool, None).
py::object to_python(const nlohmann::json& j);

/// {"mesh.level": 4, "load.force": "50 pN"} → "key=value" strings with TOML values.
std::vector<std::string> overrides_of(const py::dict& set);

}  // namespace rbc::python
