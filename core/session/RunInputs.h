#pragma once
// The inputs of a run or sweep as every front end resolves them (ehss-cli run/sweep, the
// Python package): the experiment, its parameter set and the supplies named by the user.
#include <string>
#include <vector>

#include "experiment/ExperimentRunner.h"
#include "model/Parameters.h"

namespace ehss::session {

// Resolves the experiment (a built-in id or an experiment file) and its parameter set, in
// order of precedence: the experiment's own values (alpha, p_fix), then the plant profile
// (empty: none), the parameter file (empty: none) and each "key=value" of sets. Fills
// cfg.experiment and cfg.params (the experiment's overrides folded into them). Throws
// std::invalid_argument / model::ParameterError naming the bad input; cfg is then unchanged.
void resolveRunInputs(experiment::RunnerConfig& cfg, const std::string& experimentName,
                      const std::string& profileText, const std::string& paramsFile,
                      const std::vector<std::string>& sets);

// Supplies by name ("fixed", "vspc", "load_sensing", or "all" for the three), in the order
// given; a supply named twice, an unknown name or an empty list throw std::invalid_argument.
std::vector<model::SupplyKind> parseSupplies(const std::vector<std::string>& names);

}  // namespace ehss::session
