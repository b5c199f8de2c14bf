#pragma once
// The study bindings of _ehss: merging sweep shards (experiment::mergeSweepDocuments) and rig
// calibration (calibrate::fit), registered from PYBIND11_MODULE in Module.cpp.
#include <pybind11/pybind11.h>

namespace ehss::python {

void registerStudy(pybind11::module_& m);

}  // namespace ehss::python
