#pragma once
// nlohmann::json <-> Python objects for the ehss module. JSON numbers that are not finite
// become None, as nlohmann's dump() writes them (null), so a dict equals the CLI's --json
// object parsed by Python's json module.
#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace ehss::python {

pybind11::object toPython(const nlohmann::json& j);

}  // namespace ehss::python
