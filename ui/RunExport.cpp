#include "RunExport.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "model/PlantParams.h"
#include "io/Recorder.h"

namespace ehss::ui {

namespace {
void requireSamples(const std::string& path, const RunRecord& run) {
    if (!run.hasSamples()) {
        throw std::invalid_argument(path + ": " + run.label + " has no samples; nothing to export");
    }
}
}  // namespace

std::size_t exportRunCsv(const std::string& path, const RunRecord& run) {
    requireSamples(path, run);
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error(path + ": cannot open for writing");
    FILE* o = f.get();
    const SampleStore& store = run.store;
    std::fprintf(o, "# ehss-lab run export (SI units: m, m/s, Pa, V, m^3/s, J)\n");
    std::fprintf(o, "# run: %s\n# experiment: %s\n# controller: %s\n# backend: %s\n# profile: %s\n", run.label.c_str(),
                 run.experiment.id.c_str(), run.controller.c_str(), run.backend.c_str(), run.profile.c_str());
    std::string lanes;
    for (int l = 0; l < store.laneCount(); ++l) {
        lanes += (l ? " " : "") + std::string(model::supplyName(static_cast<model::SupplyKind>(store.laneSupply(l))));
    }
    std::fprintf(o, "# lanes: %s\n", lanes.c_str());
    // The run's effective parameters at its start, SI, round-trip precision.
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        std::fprintf(o, "# param %s=%.17g %s\n", s.key.c_str(), run.params.get(s.key), s.unit.c_str());
    }
    for (const auto& e : run.edits) {
        std::fprintf(o, "# event %s t_s=%.6g key=%s old=%.9g new=%.9g applied_t_s=%.6g\n", e.wallTime.c_str(), e.t_s,
                     e.key.c_str(), e.oldValue, e.newValue, e.appliedAt_s);
    }
    for (const auto& e : run.events) {
        std::fprintf(o, "# run_event %s t_s=%.6g kind=%s text=%s\n", e.wallTime.c_str(), e.t_s, e.kind.c_str(),
                     e.text.c_str());
    }
    std::fprintf(o,
                 "lane,supply,tick,t_s,xd_m,x_m,v_m_s,p1_Pa,p2_Pa,ps_Pa,psd_Pa,psCmd_Pa,u_V,urv_V,pumpFlow_m3_s,"
                 "margin_Pa,supply_J,useful_J,metering_J,relief_J,leakage_J,friction_J,stored_J,theta1,theta2,flags\n");
    std::size_t rows = 0;
    for (int l = 0; l < store.laneCount(); ++l) {
        const char* sup = model::supplyName(static_cast<model::SupplyKind>(store.laneSupply(l)));
        for (const auto& s : store.lane(l)) {
            std::fprintf(o,
                         "%d,%s,%llu,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                         "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u\n",
                         l, sup, static_cast<unsigned long long>(s.tick), s.t_s, s.xd_m, s.x_m, s.v_m_s, s.p1_Pa,
                         s.p2_Pa, s.ps_Pa, s.psd_Pa, s.psCmd_Pa, s.u_V, s.urv_V, s.pumpFlow_m3_s, s.margin_Pa,
                         s.supply_J, s.useful_J, s.metering_J, s.relief_J, s.leakage_J, s.friction_J, s.stored_J,
                         s.theta1, s.theta2, s.flags);
            ++rows;
        }
    }
    if (std::ferror(o)) throw std::runtime_error(path + ": write failed");
    return rows;
}

std::size_t exportRunMat(const std::string& path, const RunRecord& run) {
    requireSamples(path, run);
    const SampleStore& store = run.store;
    io::RecordingInfo ri;
    ri.experiment = run.experiment.id;
    ri.controller = run.controller;
    ri.profile = run.profile;
    ri.sampleTime_s = run.params.get("control.sample_time");
    for (int l = 0; l < store.laneCount(); ++l) ri.supplies.push_back(static_cast<model::SupplyKind>(store.laneSupply(l)));
    ri.params = run.params;
    io::Recorder rec(path, ri, io::RingFullPolicy::Wait);
    std::size_t n = store.lane(0).size();
    for (int l = 1; l < store.laneCount(); ++l) n = std::min(n, store.lane(l).size());
    for (std::size_t i = 0; i < n; ++i) {
        for (int l = 0; l < store.laneCount(); ++l) rec.onSample(store.lane(l)[i]);
    }
    rec.close();
    return n;
}

}  // namespace ehss::ui
