#include "session/RunExport.h"

#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

#include "io/Recording.h"
#include "model/PlantProfile.h"

namespace ehss::session {

nlohmann::json runExportHeader(const RunRecord& run) {
    nlohmann::json edits = nlohmann::json::array();
    for (const auto& e : run.edits) {
        // NaN times (submitted between runs, not applied) are written as null.
        edits.push_back({{"wall_time", e.wallTime},
                         {"t_s", e.t_s},
                         {"key", e.key},
                         {"old", e.oldValue},
                         {"new", e.newValue},
                         {"version", e.version},
                         {"applied_t_s", e.appliedAt_s},
                         {"applied_tick", e.appliedTick}});
    }
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : run.events) {
        events.push_back({{"wall_time", e.wallTime}, {"t_s", e.t_s}, {"kind", e.kind}, {"text", e.text}});
    }
    nlohmann::json header = {{"label", run.label}, {"backend", run.backend}, {"edits", edits}, {"events", events}};
    // A run that ended early says so: what ran (the experiment clock of every figure) and why.
    if (run.result) {
        header["complete"] = run.result->complete;
        header["duration_s"] = run.result->duration_s;
        header["planned_duration_s"] = run.result->plannedDuration_s;
        if (!run.result->complete) header["incomplete_reason"] = run.result->incompleteReason;
    }
    return header;
}

namespace {

std::size_t exportRun(const std::string& path, const RunRecord& run, const char* extension) {  // ".csv" or ".mat"
    if (std::filesystem::path(path).extension() != extension) {
        throw std::invalid_argument(path + ": an export must end in .csv or .mat (what ehss-cli replay reads)");
    }
    if (!run.hasSamples()) {
        throw std::invalid_argument(path + ": " + run.label + " has no samples; nothing to export");
    }
    const SampleStore& store = run.store;
    io::RecordingInfo info;
    info.experiment = run.experiment.id;
    info.controller = run.controller;
    // The plant the run's parameters describe (its profile factors), like ehss-cli's
    // recordings; never the name a setup box showed.
    info.profile = run.hardware() ? "hardware " + run.backend : model::describeProfile(run.params);
    info.sampleTime_s = run.params.get("control.sample_time");
    info.experimentDuration_s = run.experiment.duration_s;
    info.params = run.params;
    info.twin = run.twin;
    std::vector<std::span<const experiment::Sample>> lanes;
    for (int l = 0; l < store.laneCount(); ++l) {
        info.supplies.push_back(static_cast<model::SupplyKind>(store.laneSupply(l)));
        lanes.emplace_back(store.lane(l));
    }
    return io::writeRecording(path, info, lanes, {{"run", runExportHeader(run)}});
}

}  // namespace

std::size_t exportRunCsv(const std::string& path, const RunRecord& run) { return exportRun(path, run, ".csv"); }
std::size_t exportRunMat(const std::string& path, const RunRecord& run) { return exportRun(path, run, ".mat"); }

}  // namespace ehss::session
