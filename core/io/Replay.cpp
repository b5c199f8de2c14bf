#include "io/Replay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "experiment/RunReport.h"
#include "experiment/SignalCatalogue.h"
#include "io/RecordFormat.h"

namespace ehss::io {

ReplayResult replayRecording(const std::string& path) {
    ReplayResult res;
    struct Acc {
        double lastPs = 0, lastQ = 0;
        ReplayLane lane;
    };
    std::vector<Acc> acc;
    bool started = false;
    double t0 = 0, lastT = 0;
    // readRecordingSamples has checked the header and every column against the supplies it
    // lists (at least one) before the first row: one sample per lane, the recorded signals set.
    auto onTick = [&](std::span<const experiment::Sample> lanes) {
        if (acc.empty()) {
            for (const auto& s : lanes) {
                Acc a;
                a.lane.supply = static_cast<model::SupplyKind>(s.supply);
                acc.push_back(a);
            }
        }
        const experiment::Sample& first = lanes.front();
        // The approach to x_d(0) and paused holds of a hardware run are recorded but are not the
        // experiment's (experiment::kSampleNotExperiment); the phases are common to all lanes.
        // The flags of the first lane decide (a value that is no 32-bit pattern reads as none).
        if ((first.flags & experiment::kSampleNotExperiment) != 0) return;
        if (!started) {
            started = true;
            t0 = first.t_s;
        } else {
            const double dt = first.t_s - lastT;
            for (std::size_t l = 0; l < acc.size(); ++l) {
                auto& a = acc[l];
                a.lane.psIntegral_Pa_s += 0.5 * (lanes[l].ps_Pa + a.lastPs) * dt;
                a.lane.hydraulicEnergy_J += 0.5 * (lanes[l].ps_Pa * lanes[l].pumpFlow_m3_s + a.lastPs * a.lastQ) * dt;
            }
        }
        for (std::size_t l = 0; l < acc.size(); ++l) {
            auto& a = acc[l];
            const auto& s = lanes[l];
            a.lastPs = s.ps_Pa;
            a.lastQ = s.pumpFlow_m3_s;
            a.lane.recordedSupply_J = s.supply_J;
            a.lane.maxAbsError_m = std::max(a.lane.maxAbsError_m, std::abs(experiment::signal(experiment::SignalId::TrackingError).get(s)));
        }
        lastT = first.t_s;
        ++res.rows;
    };
    RecordingReader r = readRecordingSamples(path, onTick);
    res.info = r.info;
    res.complete = r.complete;
    if (res.rows == 0) throw std::invalid_argument(path + ": the recording has no data rows");
    if (acc.empty()) throw std::invalid_argument(path + ": the recording has no supply lane");
    // The last tick's commands hold for one more sample period (the run ends at N Ts).
    const double ts = res.info.sampleTime_s;
    for (auto& a : acc) {
        a.lane.psIntegral_Pa_s += a.lastPs * ts;
        a.lane.hydraulicEnergy_J += a.lastPs * a.lastQ * ts;
        res.lanes.push_back(a.lane);
    }
    res.duration_s = lastT - t0 + ts;
    const ReplayLane* src = &res.lanes.front();
    for (const auto& l : res.lanes) {
        if (l.supply == model::SupplyKind::LoadSensing) src = &l;
    }
    res.source = model::supplyName(src->supply);
    const double qFix = res.info.params.get("supply.q_fix");
    res.fixed_J = res.info.params.get("supply.p_fix") * qFix * res.duration_s;
    res.vspc_J = qFix * src->psIntegral_Pa_s;
    res.loadSensing_J = src->hydraulicEnergy_J;
    return res;
}

nlohmann::json toJson(const ReplayResult& r) {
    nlohmann::json j;
    j["experiment"] = r.info.experiment;
    j["controller"] = r.info.controller;
    j["profile"] = r.info.profile;
    j["complete"] = r.complete;
    j["rows"] = r.rows;
    j["duration_s"] = r.duration_s;
    j["paper_style"] = {{"source_lane", r.source},
                        {"fixed_J", r.fixed_J},
                        {"vspc_J", r.vspc_J},
                        {"load_sensing_J", r.loadSensing_J},
                        {"saving_vs_fixed_vspc", experiment::saving(r.vspc_J, r.fixed_J)},
                        {"saving_vs_fixed_load_sensing", experiment::saving(r.loadSensing_J, r.fixed_J)}};
    for (const auto& l : r.lanes) {
        j["lanes"][model::supplyName(l.supply)] = {{"ps_integral_Pa_s", l.psIntegral_Pa_s},
                                                   {"integral_ps_q_pump_J", l.hydraulicEnergy_J},
                                                   {"recorded_supply_J", l.recordedSupply_J},
                                                   {"max_abs_error_m", l.maxAbsError_m}};
    }
    return j;
}

std::string formatReplay(const ReplayResult& r) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "recording: experiment %s, controller %s, profile %s, %zu rows, %.3f s%s\n",
                  r.info.experiment.c_str(), r.info.controller.c_str(), r.info.profile.c_str(), r.rows,
                  r.duration_s, r.complete ? "" : " (incomplete: the run did not finish)");
    out += line;
    std::snprintf(line, sizeof line, "paper-style energies from the %s lane's ps trace:\n", r.source.c_str());
    out += line;
    std::snprintf(line, sizeof line, "  fixed         %10.3f kJ   p_fix Q_fix T\n", r.fixed_J / 1e3);
    out += line;
    std::snprintf(line, sizeof line, "  vspc          %10.3f kJ   Q_fix integral(ps dt)   saved %5.1f %%\n",
                  r.vspc_J / 1e3, 100.0 * experiment::saving(r.vspc_J, r.fixed_J));
    out += line;
    std::snprintf(line, sizeof line, "  load_sensing  %10.3f kJ   integral(ps Q_pump dt)  saved %5.1f %%\n",
                  r.loadSensing_J / 1e3, 100.0 * experiment::saving(r.loadSensing_J, r.fixed_J));
    out += line;
    out += "per lane:        int(ps Q) kJ  recorded ledger kJ  max|e| mm\n";
    for (const auto& l : r.lanes) {
        std::snprintf(line, sizeof line, "  %-13s %12.3f %19.3f %10.3f\n", model::supplyName(l.supply),
                      l.hydraulicEnergy_J / 1e3, l.recordedSupply_J / 1e3, l.maxAbsError_m * 1e3);
        out += line;
    }
    return out;
}

}  // namespace ehss::io
