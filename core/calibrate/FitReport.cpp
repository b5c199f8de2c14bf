// The fit's reports: the JSON of ehss-cli fit --json and the fitted parameter file.
#include <algorithm>
#include <cmath>

#include "calibrate/Calibration.h"

namespace ehss::calibrate {

namespace {

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json residualsJson(const std::vector<LaneResidual>& rs, const FitOptions& o) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rs) {
        nlohmann::json j{{"recording", r.recording}, {"lane", model::supplyName(r.supply)}};
        for (std::size_t s = 0; s < kFitSignalCount; ++s) {
            const bool compared = std::find(o.compared.begin(), o.compared.end(), static_cast<FitSignal>(s)) != o.compared.end();
            j["rms_before"][std::string(fitSignalName(static_cast<FitSignal>(s)))] = numberOrNull(r.before[s]);
            j["rms_after"][std::string(fitSignalName(static_cast<FitSignal>(s)))] = numberOrNull(r.after[s]);
            if (compared) j["compared"].push_back(std::string(fitSignalName(static_cast<FitSignal>(s))));
        }
        out.push_back(j);
    }
    return out;
}

}  // namespace

nlohmann::json fitResultJson(const FitResult& r, const FitOptions& o, const std::vector<FitRecording>& recordings) {
    nlohmann::json j;
    j["formulation"] = "output error on windows re-initialised from the measured state";
    j["window_s"] = o.window_s;
    if (r.commandDelayFitted) {
        const auto& d = r.commandDelay;
        j["command_delay"] = {{"fitted", true}, {"start_s", d.start}, {"value_s", d.value}, {"lo_s", d.lo}, {"hi_s", d.hi},
                              {"stderr_s", numberOrNull(d.stderr_)}, {"ci95_s", {d.ci95Lo, d.ci95Hi}},
                              {"identifiable", d.identifiable}, {"note", d.note}};
    } else {
        j["command_delay"] = std::isnan(o.commandDelay_s) ? nlohmann::json("auto: one sample time on hardware lanes, 0 on simulated")
                                                          : nlohmann::json(o.commandDelay_s);
    }
    j["method"] = o.method == FitMethod::Global ? "global" : "local";
    j["algorithm"] = r.algorithm;
    for (const auto s : o.compared) {
        j["signals"].push_back(std::string(fitSignalName(s)));
        j["weights"][std::string(fitSignalName(s))] = o.weights[static_cast<std::size_t>(s)];
    }
    for (const auto& rec : recordings) {
        nlohmann::json rj{{"file", rec.path}, {"experiment", rec.info.experiment}, {"duration_s", rec.duration_s},
                          {"complete", rec.complete}, {"backend", rec.backend}};
        for (const auto& [name, spans] : {std::pair{"tripped", &rec.summary.tripped}, std::pair{"gaps", &rec.summary.gaps},
                                          std::pair{"held", &rec.summary.held}}) {
            rj[name] = nlohmann::json::array();
            for (const auto& sp : *spans) rj[name].push_back({{"t_s", sp.t_s}, {"duration_s", sp.duration_s}, {"rows", sp.rows}});
        }
        for (const auto& l : rec.lanes) {
            rj["lanes"].push_back(model::supplyName(l.supply));
            rj["command_delay_s"].push_back(r.commandDelayFitted ? r.commandDelay.value
                                                                 : fitCommandDelay(o, l, rec.info.sampleTime_s));
        }
        j["recordings"].push_back(rj);
    }
    j["parameters"] = nlohmann::json::array();
    for (const auto& p : r.parameters) {
        j["parameters"].push_back({{"key", p.key}, {"unit", p.unit}, {"start", p.start}, {"value", p.value},
                                   {"lo", p.lo}, {"hi", p.hi}, {"stderr", numberOrNull(p.stderr_)},
                                   {"ci95", {p.ci95Lo, p.ci95Hi}}, {"identifiable", p.identifiable},
                                   {"at_bound", p.atBound}, {"note", p.note}});
    }
    j["cost_before"] = r.costBefore;
    j["cost_after"] = r.costAfter;
    j["residuals"] = residualsJson(r.residuals, o);
    if (!r.validation.empty()) j["validation"] = residualsJson(r.validation, o);
    j["warnings"] = r.warnings;
    j["converged"] = r.converged;
    j["interrupted"] = r.interrupted;
    j["reason"] = r.reason;
    j["evaluations"] = r.evaluations;
    j["simulations"] = r.simulations;
    j["residual_count"] = r.residualCount;
    j["windows"] = r.windowCount;
    j["excluded_windows"] = r.excludedWindows;  // their simulation failed: left out of the intervals
    j["wall_s"] = r.wall_s;
    j["simulation_thread_s"] = r.simulation_s;
    j["optimizer_s"] = r.optimizer_s;
    j["simulations_per_s"] = r.wall_s > 0.0 ? static_cast<double>(r.simulations) / r.wall_s : 0.0;
    return j;
}

nlohmann::json fittedParameterFile(const FitResult& r) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& p : r.parameters) j[p.key] = p.value;
    return j;
}

}  // namespace ehss::calibrate
