#pragma once
// A run's result as the JSON object of `ehss-cli run --json` and as a human-readable table.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "experiment/ExperimentRunner.h"

namespace ehss::experiment {

// Keys: experiment, controller, alpha, duration_s, wall_time_s,
// supplies.{fixed,vspc,load_sensing}.{energy_J, max_abs_error_m, mean_abs_error_m, rms_error_m,
// max_pressure_margin_Pa, peak_pump_flow_m3_per_s, ...}, paper_style.{fixed_J, vspc_J},
// saving_vs_fixed.{vspc, load_sensing}, solver.{steps, rhs_evals, ...}, paper (if known).
nlohmann::json toJson(const RunResult& result, const Experiment* experiment = nullptr);

std::string formatTable(const RunResult& result, const Experiment* experiment = nullptr);

// The one "saving" of the project: the fraction of reference_J that energy_J saves,
// 1 - energy_J / reference_J (negative when more is used). NaN when either energy is not
// finite or reference_J <= 0 (nothing to compare against); JSON writes that as null.
double saving(double energy_J, double reference_J);
// saving(E_arch, E_fixed), with E_fixed from the fixed lane (or paper-style when not run);
// NaN when the run has no lane of that supply.
double savingVsFixed(const RunResult& result, model::SupplyKind kind);

}  // namespace ehss::experiment
