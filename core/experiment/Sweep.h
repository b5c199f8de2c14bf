#pragma once
// Parameter studies on the batch runner: a grid of one or two parameters (LIST or
// START:STOP:STEP) or a Monte Carlo sample (normal(MEAN,SD), uniform(LO,HI)), run in parallel
// on the WorkerPool, deterministic regardless of the number of jobs (every point has a fixed
// index and its own seed), split into shards I/N for a cluster and merged back.
//
//   KEY=0.5,0.6,0.7          list
//   KEY=0.5:1.0:0.05         START:STOP:STEP (inclusive; STEP > 0 and STOP >= START, or both
//                            negative; at most 100000 points)
//   KEY=normal(0.86,0.03)    Monte Carlo with --samples N --seed S; draws outside the
//   KEY=uniform(0.7,0.95)    parameter's range are redrawn (a truncated distribution)
//
// Every spec is validated (syntax, empty ranges, step sign, unknown parameter, values out of
// the parameter's range) before any run starts; errors throw model::ParameterError.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/ExperimentRunner.h"

namespace ehss::experiment {

struct SweepAxis {
    enum class Kind { List, Normal, Uniform };
    std::string key;
    std::string text;  // as given, for reports and merge checks
    Kind kind = Kind::List;
    std::vector<double> values;  // List
    double a = 0.0, b = 0.0;     // Normal (mean, sd) / Uniform (lo, hi)
};

struct SweepSpec {
    std::vector<SweepAxis> axes;  // 1 or 2 for a grid; any number of distributions
    int samples = 0;              // Monte Carlo sample count
    std::uint64_t seed = 1;
    int shardIndex = 1, shardCount = 1;  // 1-based

    bool monteCarlo() const;
    std::size_t totalPoints() const;
    // Checks the combination (grid of <= 2 axes, no mixing, samples given for Monte Carlo).
    void validate() const;
    nlohmann::json toJson() const;  // the study's identity (without the shard)
};

SweepAxis parseSweepAxis(const std::string& spec);        // "KEY=..."
void parseShard(const std::string& text, int& index, int& count);  // "I/N"

struct SweepPoint {
    std::size_t index = 0;
    std::vector<double> values;  // one per axis
};

// All points of the study (every shard), in index order. Throws if a value is out of range.
std::vector<SweepPoint> sweepPoints(const SweepSpec& spec, const model::ParameterSet& base);
// The points of this shard: index % count == shardIndex - 1.
std::vector<SweepPoint> shardPoints(const SweepSpec& spec, const model::ParameterSet& base);

struct SweepOptions {
    int jobs = 1;
    const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): no new point starts
    // Called once per finished point, in completion order, serialised by a mutex.
    std::function<void(const SweepPoint&, const nlohmann::json& point, std::size_t done,
                       std::size_t total)> onPointDone;
};

// Runs the shard's points; base.params is the full parameter set (experiment values applied),
// each point sets its values on top. Returns the point objects in index order (finished ones
// only if stopped). A point whose run throws is returned with "ok": false and the message; an
// exception from onPointDone stops the sweep and is rethrown as std::runtime_error.
std::vector<nlohmann::json> runSweep(const SweepSpec& spec, const RunnerConfig& base,
                                     const sim::IntegratorConfig& integrator,
                                     const SweepOptions& options);

// One point: {"index", "values": {key: v}, "ok", "supplies": {...as run --json...},
// "saving_vs_fixed", "saving_load_sensing_vs_vspc", "paper_style"}.
nlohmann::json sweepPointJson(const SweepSpec& spec, const SweepPoint& point, const RunResult& r);

// The document header of a study of base (ehss-cli sweep, ehss.sweep): experiment, controller,
// profile, integrator, supplies and the full parameter set the points start from.
nlohmann::json sweepHeader(const RunnerConfig& base, const sim::IntegratorConfig& integrator);
// The study document: header, points, Pareto summary, missing indices.
nlohmann::json sweepDocument(const SweepSpec& spec, const nlohmann::json& header,
                             std::vector<nlohmann::json> points, bool interrupted);
// Non-dominated points per supply: energy vs rms tracking error (both minimised) and energy
// vs max pressure margin (energy minimised, margin maximised as the reserve it buys).
nlohmann::json paretoSummary(const std::vector<nlohmann::json>& points);
// Merges shard documents of one study; throws std::invalid_argument on mismatch.
nlohmann::json mergeSweepDocuments(const std::vector<nlohmann::json>& docs,
                                   const std::vector<std::string>& names);

// CSV table of the points (one row each; columns: index, swept keys, per-supply metrics).
std::string sweepCsvHeader(const std::vector<std::string>& keys);
std::string sweepCsvRow(const std::vector<std::string>& keys, const nlohmann::json& point);
std::vector<std::string> sweepKeys(const SweepSpec& spec);

}  // namespace ehss::experiment
