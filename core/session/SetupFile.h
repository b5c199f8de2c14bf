#pragma once
// A setup: everything needed to repeat a session (parameters, experiment, controller, supplies,
// profile, backend, speed, shadow twin, what a failed recording does) and the time-stamped parameter-change log of the run. Saved as
// JSON by ehss-lab and run by ehss-cli (`run --setup FILE.json`); Qt-free. Files are read
// through model/JsonFile (the one JSON boundary: depth and number pre-scan, line and column).
// Loading validates everything into a new Setup before anything is replaced; errors
// (SetupError, exit code 2 in the CLI) name the file, the line and column or the key.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "session/BackendFactory.h"
#include "session/RecordingPolicy.h"

namespace ehss::session {

struct ParameterEvent {
    std::string wallTime;   // ISO 8601, local time of the change
    double t_s = 0.0;       // simulated time when submitted (NaN: no run)
    std::string key;
    double oldValue = 0.0;  // SI
    double newValue = 0.0;  // SI
    std::uint64_t version = 0;             // runner snapshot version (0: no run)
    double appliedAt_s = std::nan("");     // tick time it took effect
    std::uint64_t appliedTick = 0;
};

struct Setup {
    // An experiment object as experimentFromJson() reads it, e.g.
    // {"reference": {"type": "builtin", "id": "harmonic"}}.
    nlohmann::json experiment = {{"reference", {{"type", "builtin"}, {"id", "harmonic"}}}};
    std::string controller = "absmc";
    std::vector<model::SupplyKind> supplies = {model::SupplyKind::Fixed, model::SupplyKind::Vspc,
                                               model::SupplyKind::LoadSensing};
    std::string profile = "reference";
    std::string backend = "sim";
    RigConnection rig;   // "rig": {"register_map", "reply_timeout_ms", "unit_id"} (modbus backends)
    double speed = 1.0;  // 0 = as fast as possible
    // The shadow twin beside each lane (residual alarms, warnings only): "twin": true|false.
    // A file without the key (older setups) gets the GUI's default: on for a rig, off for "sim".
    bool twin = false;
    // The twin's commissioning on this setup's rig: a twin baseline object ("twin_baseline", as
    // ehss-cli twin-baseline --out writes it); null: none (the built-in thresholds, and the twin
    // says it is uncommissioned).
    nlohmann::json twinBaseline;
    // "recording": {"on_failure": "stop" | "continue"}: what a run does when its recording fails
    // (session/RecordingPolicy.h); a file without it: stop.
    RecordingFailure recordOnFailure = RecordingFailure::Stop;
    model::ParameterSet params;  // effective (experiment overrides applied, then the user's)
    std::vector<ParameterEvent> events;
};

class SetupError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

nlohmann::json setupToJson(const Setup& s);
// sourceName names the file in messages; baseDir resolves relative CSV paths.
Setup setupFromJson(const nlohmann::json& j, const std::string& sourceName, const std::string& baseDir);
void saveSetup(const Setup& s, const std::string& path);  // throws SetupError
Setup loadSetup(const std::string& path);                  // throws SetupError
// Setup text (as in a file); JSON syntax errors carry "SOURCE: not valid JSON: line L, column C".
Setup parseSetup(const std::string& text, const std::string& sourceName, const std::string& baseDir);

struct RunRequest;  // session/Session.h
// The run a setup describes, as ehss-lab would start it: its experiment (a CSV reference
// relative to baseDir), controller, supplies, backend and rig connection, speed and its
// effective parameters (the experiment's overrides are in them already) and the shadow twin
// (its model: the run's parameters). Throws SetupError.
RunRequest requestFromSetup(const Setup& s, const std::string& sourceName, const std::string& baseDir);
// loadSetup(path), then requestFromSetup (`ehss-cli run --setup FILE.json`).
RunRequest loadRunRequest(const std::string& path);

}  // namespace ehss::session
