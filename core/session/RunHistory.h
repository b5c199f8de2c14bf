#pragma once
// The last runs of a session (live, hardware, or an alpha-explorer point loaded as a run).
// Each keeps what it ran with and what it produced: its samples, the effective parameters at
// its start, experiment / controller / backend / profile, the parameter edits applied during
// it and its own run events, and its result once it ended. Exports, the energy panel and the
// runs table read a run from here, never the window's current setup (which moves on). Qt-free.
#include <array>
#include <cstddef>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "session/BackendFactory.h"
#include "session/SampleStore.h"
#include "session/SetupFile.h"
#include "experiment/ExperimentRunner.h"

namespace ehss::session {

// A run's own event: start, pause, resume, stop, finish, failure, export, trip, re-arm, ...
struct RunEvent {
    std::string wallTime;  // ISO 8601, local time
    double t_s = std::numeric_limits<double>::quiet_NaN();  // run time (NaN: not in a run)
    std::string kind;
    std::string text;
};

struct RunRecord {
    int id = 0;            // 1, 2, ... in the session
    std::string label;     // "run 3", "alpha = 0.7"
    experiment::Experiment experiment;
    std::string controller;
    std::string backend;   // URL, "sim" for the simulation
    std::string profile;
    model::ParameterSet params;  // effective at the start (experiment overrides and edits applied)
    SampleStore store;           // the lanes it drove (bounded: SampleStore.h)
    std::vector<ParameterEvent> edits;  // submitted during this run (applied time once known)
    std::vector<RunEvent> events;
    std::optional<experiment::RunResult> result;
    // Safety trips on the experiment clock, from the trip to its re-arm (+inf: not re-armed):
    // shaded on the charts even where a communication loss left no samples.
    std::vector<std::pair<double, double>> trips;
    bool exported = false;
    // The full-rate recording on disk of a hardware run (ehss-lab records every rig run), or
    // empty; the store above keeps a bounded window and history only (SampleStore.h).
    std::string recordingPath;
    bool twin = false;  // the lanes carry shadow-twin residuals (exports record them)
    // The alarm thresholds its residual monitor judged by (SI: x, v, p1, p2, ps).
    std::array<double, rig::kTwinSignals> twinThresholds = rig::MonitorConfig{}.threshold;

    bool hardware() const { return !BackendUrl::namesSimulation(backend); }
    bool hasSamples() const { return store.totalSamples() > 0; }
    // "run 3: harmonic, absmc, sim"
    std::string describe() const;
};

class RunHistory {
public:
    static constexpr std::size_t kMaxRuns = 10;

    // Takes the run; the oldest one beyond kMaxRuns is dropped. Returns the stored run.
    RunRecord& add(std::unique_ptr<RunRecord> run);
    // nullptr if no run has that id (never recorded, or dropped).
    RunRecord* find(int id);
    const RunRecord* find(int id) const;
    bool remove(int id);
    std::size_t size() const { return runs_.size(); }
    bool empty() const { return runs_.empty(); }
    // Oldest first.
    const RunRecord& at(std::size_t i) const { return *runs_[i]; }
    RunRecord* latest() { return runs_.empty() ? nullptr : runs_.back().get(); }
    int nextId() const { return nextId_; }
    // Runs with samples that were never exported.
    std::size_t unexportedCount() const;

private:
    std::deque<std::unique_ptr<RunRecord>> runs_;
    int nextId_ = 1;
};

}  // namespace ehss::session
