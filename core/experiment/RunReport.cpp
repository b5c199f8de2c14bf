#include "experiment/RunReport.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace ehss::experiment {

namespace {

nlohmann::json numberOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double fixedEnergy(const RunResult& r) {
    const LaneResult* f = r.lane(model::SupplyKind::Fixed);
    return f ? f->energy_J : r.paperFixed_J;
}

}  // namespace

double saving(double energy_J, double reference_J) {
    if (!std::isfinite(energy_J) || !std::isfinite(reference_J) || !(reference_J > 0.0)) return std::nan("");
    return 1.0 - energy_J / reference_J;
}

double savingVsFixed(const RunResult& r, model::SupplyKind kind) {
    const LaneResult* l = r.lane(kind);
    return l ? saving(l->energy_J, fixedEnergy(r)) : std::nan("");
}

namespace {

// The twin of one lane: residual RMS and max per signal, the alarms (run --json's "twin").
nlohmann::json twinJson(const LaneResult& l) {
    nlohmann::json t;
    for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
        const char* name = rig::twinSignalName(static_cast<rig::TwinSignal>(i));
        t["residuals"][name] = {{"rms", l.twinStats.rms(i)}, {"max", l.twinStats.maxAbs[i]}};
    }
    t["alarms"] = nlohmann::json::array();
    for (const auto& a : l.twinAlarms) {
        t["alarms"].push_back({{"signal", rig::twinSignalName(a.signal)}, {"t_s", a.t_s}, {"statistic", a.statistic},
                               {"threshold", a.threshold}, {"mean", a.mean}, {"cause", a.cause}});
    }
    t["alarms_dropped"] = l.twinAlarmsDropped;
    t["ticks"] = l.twinStats.count;
    t["command_delay_s"] = l.twinCommandDelay_s;
    t["commissioned"] = !l.twinBaseline.empty();
    t["baseline"] = l.twinBaseline.empty() ? nlohmann::json() : nlohmann::json(l.twinBaseline);
    if (l.twinBaseline.empty()) t["note"] = std::string(rig::kUncommissionedTwinNote);
    for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
        t["thresholds"][rig::twinSignalName(static_cast<rig::TwinSignal>(i))] = l.twinThresholds[i];
    }
    return t;
}

}  // namespace

nlohmann::json toJson(const RunResult& r, const Experiment* e) {
    nlohmann::json j;
    j["experiment"] = r.experiment;
    j["controller"] = r.controller;
    j["alpha"] = r.alpha;
    j["duration_s"] = r.duration_s;
    j["wall_time_s"] = r.wallTime_s;
    j["ok"] = r.ok;
    if (!r.ok) j["error"] = r.error;
    // Every figure covers the experiment clock 0..duration_s of what ran, for every supply.
    j["complete"] = r.complete;
    j["planned_duration_s"] = r.plannedDuration_s;
    if (!r.complete) j["incomplete_reason"] = r.incompleteReason;
    nlohmann::json supplies = nlohmann::json::object();
    long steps = 0, rhs = 0, jac = 0;
    for (const auto& l : r.lanes) {
        const auto& m = l.metrics;
        nlohmann::json s;
        s["backend"] = l.backend;
        s["energy_J"] = l.energy_J;
        s["energy_exact"] = l.exactEnergy;
        s["max_abs_error_m"] = m.maxAbsError_m;
        s["mean_abs_error_m"] = m.meanAbsError_m();
        s["rms_error_m"] = m.rmsError_m();
        s["max_pressure_margin_Pa"] = numberOrNull(m.maxMargin_Pa);
        s["peak_pump_flow_m3_per_s"] = m.peakPumpFlow_m3_s;
        s["valve_saturation_fraction"] = m.saturationFraction();
        if (l.exactEnergy) {
            const auto& en = l.energy;
            s["energy_split_J"] = {
                {"useful_work", en.useful_J},
                {"metering", en.metering_J},
                {"relief_overflow", en.relief_J},
                {"leakage", en.leakage_J},
                {"friction", en.friction_J},
                {"pilot", en.pilot_J},
                {"stored", en.compression_J + en.kinetic_J + en.stopSpring_J},
            };
            s["pump_volume_m3"] = en.pumpVolume_m3;
            s["flow_deficit_volume_m3"] = en.deficitVolume_m3;
        }
        s["solver"] = {{"steps", l.solver.steps}, {"rhs_evals", l.solver.rhsEvals},
                       {"jac_evals", l.solver.jacEvals}};
        steps += l.solver.steps;
        rhs += l.solver.rhsEvals;
        jac += l.solver.jacEvals;
        if (l.twin) s["twin"] = twinJson(l);
        supplies[model::supplyName(l.supply)] = s;
    }
    j["supplies"] = supplies;
    // The run's twin: the first lane that had one (a rig run has one lane with hardware).
    for (const auto& l : r.lanes) {
        if (l.twin) {
            j["twin"] = twinJson(l);
            j["twin"]["lane"] = model::supplyName(l.supply);
            break;
        }
    }
    j["paper_style"] = {{"fixed_J", r.paperFixed_J}, {"vspc_J", r.paperVspc_J}};
    j["saving_vs_fixed"] = {
        {"vspc", numberOrNull(savingVsFixed(r, model::SupplyKind::Vspc))},
        {"load_sensing", numberOrNull(savingVsFixed(r, model::SupplyKind::LoadSensing))}};
    const LaneResult* v = r.lane(model::SupplyKind::Vspc);
    const LaneResult* ls = r.lane(model::SupplyKind::LoadSensing);
    j["saving_load_sensing_vs_vspc"] =
        (v && ls) ? numberOrNull(saving(ls->energy_J, v->energy_J)) : nlohmann::json(nullptr);
    const double ticks = static_cast<double>(r.ticks) * std::max<std::size_t>(r.lanes.size(), 1);
    j["solver"] = {{"steps", steps},
                   {"rhs_evals", rhs},
                   {"jac_evals", jac},
                   {"ticks", r.ticks},
                   {"steps_per_tick", ticks > 0 ? steps / ticks : 0.0},
                   {"rhs_evals_per_tick", ticks > 0 ? rhs / ticks : 0.0}};
    if (e && e->paper) {
        const auto& p = *e->paper;
        j["paper"] = {{"fixed_J", numberOrNull(p.fixed_J)},
                      {"vspc_J", numberOrNull(p.vspc_J)},
                      {"load_sensing_J", numberOrNull(p.loadSensing_J)},
                      {"saving_vs_fixed_vspc", numberOrNull(p.savingVsFixed_vspc)},
                      {"saving_vs_fixed_load_sensing", numberOrNull(p.savingVsFixed_loadSensing)},
                      {"max_pressure_margin_Pa", numberOrNull(p.maxMargin_Pa)},
                      {"absmc_max_error_m", numberOrNull(p.absmcMaxError_m)},
                      {"absmc_mean_error_m", numberOrNull(p.absmcMeanError_m)},
                      {"notes", p.notes}};
    }
    return j;
}

std::string formatTable(const RunResult& r, const Experiment* e) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "experiment %s, controller %s, alpha %.2f, %.3f s simulated in %.3f s\n",
                  r.experiment.c_str(), r.controller.c_str(), r.alpha, r.duration_s, r.wallTime_s);
    out += line;
    if (!r.ok) out += "RUN FAILED: " + r.error + "\n";
    if (!r.complete) {
        std::snprintf(line, sizeof line, "INCOMPLETE: %s; every figure covers t = 0 - %.3f s of the planned %.3f s\n",
                      r.incompleteReason.c_str(), r.duration_s, r.plannedDuration_s);
        out += line;
    }
    std::snprintf(line, sizeof line, "%-13s %10s %8s %10s %10s %10s %10s %11s\n", "supply", "energy kJ",
                  "saved %", "max|e| mm", "mean|e| mm", "rms e mm", "margin bar", "peak L/min");
    out += line;
    for (const auto& l : r.lanes) {
        const auto& m = l.metrics;
        const double saved = savingVsFixed(r, l.supply);
        std::snprintf(line, sizeof line, "%-13s %10.3f %8.1f %10.3f %10.3f %10.3f %10.2f %11.2f\n",
                      model::supplyName(l.supply), l.energy_J / 1e3,
                      std::isfinite(saved) ? 100.0 * saved : 0.0, m.maxAbsError_m * 1e3,
                      m.meanAbsError_m() * 1e3, m.rmsError_m() * 1e3, m.maxMargin_Pa / 1e5,
                      m.peakPumpFlow_m3_s * 6e4);
        out += line;
    }
    std::snprintf(line, sizeof line, "paper-style from one run: fixed %.3f kJ, vspc %.3f kJ\n",
                  r.paperFixed_J / 1e3, r.paperVspc_J / 1e3);
    out += line;
    if (e && e->paper && std::isfinite(e->paper->fixed_J)) {
        const auto& p = *e->paper;
        std::snprintf(line, sizeof line,
                      "paper reports: fixed %.1f kJ, vspc %.1f kJ, load_sensing %.1f kJ, max margin %.1f bar\n",
                      p.fixed_J / 1e3, p.vspc_J / 1e3, p.loadSensing_J / 1e3, p.maxMargin_Pa / 1e5);
        out += line;
    }
    return out;
}

}  // namespace ehss::experiment
