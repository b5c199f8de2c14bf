#include "session/RunInputs.h"

#include <algorithm>
#include <stdexcept>

#include "model/PlantProfile.h"

namespace ehss::session {

void resolveRunInputs(experiment::RunnerConfig& cfg, const std::string& experimentName,
                      const std::string& profileText, const std::string& paramsFile,
                      const std::vector<std::string>& sets) {
    experiment::Experiment exp = experiment::resolveExperiment(experimentName);
    model::ParameterSet params = exp.applyTo(model::ParameterSet{});
    if (!profileText.empty()) model::applyProfile(params, model::parsePlantProfile(profileText));
    if (!paramsFile.empty()) params.loadFile(paramsFile);
    for (const auto& s : sets) params.assign(s);
    params.validate();
    exp.overrides.clear();
    cfg.experiment = std::move(exp);
    cfg.params = std::move(params);
}

std::vector<model::SupplyKind> parseSupplies(const std::vector<std::string>& names) {
    if (names.empty()) throw std::invalid_argument("supplies: none given; allowed fixed, vspc, load_sensing or all");
    std::vector<model::SupplyKind> out;
    for (const auto& name : names) {
        const std::vector<model::SupplyKind> kinds =
            name == "all" ? std::vector<model::SupplyKind>{model::SupplyKind::Fixed, model::SupplyKind::Vspc,
                                                           model::SupplyKind::LoadSensing}
                          : std::vector<model::SupplyKind>{model::parseSupplyKind(name)};
        for (const auto k : kinds) {
            if (std::find(out.begin(), out.end(), k) != out.end()) {
                throw std::invalid_argument(std::string("supply '") + model::supplyName(k) +
                                            "' given twice; each of fixed, vspc, load_sensing is one lane");
            }
            out.push_back(k);
        }
    }
    return out;
}

}  // namespace ehss::session
