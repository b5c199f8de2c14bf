#include "session/SetupFile.h"

#include "rig/ResidualMonitor.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "control/Controller.h"
#include "experiment/Experiment.h"
#include "model/JsonFile.h"
#include "rig/ResidualMonitor.h"
#include "session/Session.h"

namespace ehss::session {

namespace {
constexpr const char* kFormat = "ehss-lab-setup";
constexpr int kVersion = 1;
}  // namespace

nlohmann::json setupToJson(const Setup& s) {
    nlohmann::json j;
    j["format"] = kFormat;
    j["version"] = kVersion;
    j["experiment"] = s.experiment;
    j["controller"] = s.controller;
    nlohmann::json sup = nlohmann::json::array();
    for (auto k : s.supplies) sup.push_back(model::supplyName(k));
    j["supplies"] = sup;
    j["profile"] = s.profile;
    j["backend"] = s.backend;
    j["rig"] = {{"register_map", s.rig.registerMapFile},
                {"reply_timeout_ms", std::round(s.rig.replyTimeout_s * 1e6) / 1e3},  // whole us: reads back as saved
                {"unit_id", s.rig.unitId}};
    j["speed"] = s.speed;
    j["twin"] = s.twin;
    if (!s.twinBaseline.is_null()) j["twin_baseline"] = s.twinBaseline;
    j["recording"] = {{"on_failure", recordingFailureName(s.recordOnFailure)}};
    j["parameters"] = s.params.toJson();
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& e : s.events) {
        nlohmann::json o = {{"wall_time", e.wallTime}, {"key", e.key}, {"old", e.oldValue}, {"new", e.newValue},
                            {"version", e.version}};
        o["t_s"] = std::isfinite(e.t_s) ? nlohmann::json(e.t_s) : nlohmann::json(nullptr);
        o["applied_t_s"] = std::isfinite(e.appliedAt_s) ? nlohmann::json(e.appliedAt_s) : nlohmann::json(nullptr);
        o["applied_tick"] = e.appliedTick;
        ev.push_back(o);
    }
    j["events"] = ev;
    return j;
}

Setup setupFromJson(const nlohmann::json& j, const std::string& src, const std::string& baseDir) {
    if (!j.is_object()) throw SetupError(src + ": a setup must be a JSON object");
    static const char* kKeys[] = {"format", "version", "experiment", "controller", "supplies", "profile",
                                  "backend", "rig", "speed", "twin", "twin_baseline", "recording", "parameters", "events"};
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const char* k : kKeys) known = known || it.key() == k;
        if (!known) {
            throw SetupError(src + ": unknown key '" + model::quoteCapped(it.key()) +
                             "'; allowed: format, version, experiment, controller, supplies, profile, backend, "
                             "rig, speed, twin, twin_baseline, recording, parameters, events");
        }
    }
    if (j.contains("format") && (!j["format"].is_string() || j["format"].get<std::string>() != kFormat)) {
        throw SetupError(src + ": key 'format' = " + model::quoteJson(j["format"]) + "; expected \"" + kFormat + "\"");
    }
    Setup s;
    auto str = [&](const char* key, std::string& out) {
        if (!j.contains(key)) return;
        if (!j[key].is_string()) throw SetupError(src + ": key '" + key + "' must be a string, got " + model::quoteJson(j[key]));
        out = j[key].get<std::string>();
    };
    try {
        if (j.contains("experiment")) {
            s.experiment = j["experiment"];
            experiment::experimentFromJson(s.experiment, src + ": key 'experiment'", baseDir);  // validate
        }
        str("controller", s.controller);
        control::parseControllerKind(s.controller);
        str("profile", s.profile);
        str("backend", s.backend);
        try {
            BackendUrl::parse(s.backend);
        } catch (const std::invalid_argument& e) {
            throw SetupError(src + ": key 'backend': " + e.what());
        }
        if (j.contains("rig")) {
            const auto& r = j["rig"];
            const std::string where = src + ": key 'rig";
            if (!r.is_object()) throw SetupError(where + "' must be an object with register_map, reply_timeout_ms, unit_id");
            for (auto it = r.begin(); it != r.end(); ++it) {
                if (it.key() != "register_map" && it.key() != "reply_timeout_ms" && it.key() != "unit_id") {
                    throw SetupError(where + "." + model::quoteCapped(it.key()) + "' is unknown; allowed: register_map, reply_timeout_ms, unit_id");
                }
            }
            if (r.contains("register_map")) {
                if (!r["register_map"].is_string()) throw SetupError(where + ".register_map' must be a string (a file; empty: the built-in map)");
                s.rig.registerMapFile = r["register_map"].get<std::string>();
                // Relative to the setup file, like a CSV reference.
                if (!s.rig.registerMapFile.empty() && std::filesystem::path(s.rig.registerMapFile).is_relative()) {
                    s.rig.registerMapFile = (std::filesystem::path(baseDir) / s.rig.registerMapFile).lexically_normal().string();
                }
            }
            if (r.contains("reply_timeout_ms")) {
                if (!r["reply_timeout_ms"].is_number()) throw SetupError(where + ".reply_timeout_ms' must be a number in [1, 1000] ms");
                s.rig.replyTimeout_s = r["reply_timeout_ms"].get<double>() * 1e-3;
            }
            if (r.contains("unit_id")) {
                if (!r["unit_id"].is_number_integer()) throw SetupError(where + ".unit_id' must be an integer in [0, 255] or -1 (the register map's)");
                s.rig.unitId = r["unit_id"].get<int>();
            }
            const std::string bad = checkRigConnection(s.rig);
            if (!bad.empty()) throw SetupError(where + "': " + bad);
        }
        if (j.contains("speed")) {
            if (!j["speed"].is_number()) throw SetupError(src + ": key 'speed' must be a number, got " + model::quoteJson(j["speed"]));
            s.speed = j["speed"].get<double>();
            if (!(s.speed == 0.0 || (s.speed >= 0.1 && s.speed <= 10.0))) {
                throw SetupError(src + ": key 'speed' = " + model::quoteJson(j["speed"]) + " x is out of range; allowed [0.1, 10] or 0");
            }
        }
        s.twin = !BackendUrl::namesSimulation(s.backend);  // the default of a file without the key (older setups)
        if (j.contains("twin")) {
            if (!j["twin"].is_boolean()) throw SetupError(src + ": key 'twin' must be true or false, got " + model::quoteJson(j["twin"]));
            s.twin = j["twin"].get<bool>();
        }
        if (j.contains("twin_baseline") && !j["twin_baseline"].is_null()) {
            try {
                rig::twinBaselineFromJson(j["twin_baseline"], src + ": key 'twin_baseline'");
            } catch (const std::invalid_argument& e) {
                throw SetupError(e.what());
            }
            s.twinBaseline = j["twin_baseline"];
        }
        if (j.contains("recording")) {
            const auto& r = j["recording"];
            const std::string where = src + ": key 'recording";
            if (!r.is_object()) throw SetupError(where + "' must be an object with on_failure (stop or continue)");
            for (auto it = r.begin(); it != r.end(); ++it) {
                if (it.key() != "on_failure") {
                    throw SetupError(where + "." + model::quoteCapped(it.key()) + "' is unknown; allowed: on_failure");
                }
            }
            if (r.contains("on_failure")) {
                const auto& v = r["on_failure"];
                if (!v.is_string() || (v != "stop" && v != "continue")) {
                    throw SetupError(where + ".on_failure' = " + model::quoteJson(v) +
                                     " is not a choice; allowed: \"stop\" (end the run safely), \"continue\" (run "
                                     "on unrecorded, with a warning)");
                }
                s.recordOnFailure = parseRecordingFailure(v.get<std::string>(), "recording.on_failure");
            }
        }
        if (j.contains("supplies")) {
            if (!j["supplies"].is_array() || j["supplies"].empty()) {
                throw SetupError(src + ": key 'supplies' must be a non-empty array of fixed, vspc, load_sensing");
            }
            s.supplies.clear();
            for (const auto& v : j["supplies"]) {
                if (!v.is_string()) throw SetupError(src + ": key 'supplies' holds " + model::quoteJson(v) + "; allowed fixed, vspc, load_sensing");
                s.supplies.push_back(model::parseSupplyKind(v.get<std::string>()));
            }
        }
        if (j.contains("parameters")) {
            s.params.mergeJson(j["parameters"], src + ": key 'parameters'");
            s.params.validate();
        }
        if (j.contains("events")) {
            if (!j["events"].is_array()) throw SetupError(src + ": key 'events' must be an array");
            std::size_t i = 0;
            for (const auto& e : j["events"]) {
                const std::string where = src + ": key 'events[" + std::to_string(i++) + "]'";
                if (!e.is_object() || !e.contains("key") || !e["key"].is_string() || !e.contains("new") ||
                    !e["new"].is_number()) {
                    throw SetupError(where + " must be an object with 'key' (string) and 'new' (number)");
                }
                for (auto it = e.begin(); it != e.end(); ++it) {
                    static const char* kEventKeys[] = {"wall_time", "key", "old", "new", "version",
                                                       "t_s", "applied_t_s", "applied_tick"};
                    if (std::find(std::begin(kEventKeys), std::end(kEventKeys), it.key()) == std::end(kEventKeys)) {
                        throw SetupError(src + ": key 'events[" + std::to_string(i - 1) + "]." + model::quoteCapped(it.key()) +
                                         "' is unknown; allowed: wall_time, key, old, new, version, t_s, "
                                         "applied_t_s, applied_tick");
                    }
                }
                ParameterEvent pe;
                pe.key = e["key"].get<std::string>();
                pe.newValue = e["new"].get<double>();
                pe.oldValue = e.value("old", 0.0);
                pe.wallTime = e.value("wall_time", std::string());
                pe.version = e.value("version", std::uint64_t{0});
                pe.appliedTick = e.value("applied_tick", std::uint64_t{0});
                pe.t_s = e.contains("t_s") && e["t_s"].is_number() ? e["t_s"].get<double>() : std::nan("");
                pe.appliedAt_s = e.contains("applied_t_s") && e["applied_t_s"].is_number()
                                     ? e["applied_t_s"].get<double>()
                                     : std::nan("");
                s.events.push_back(pe);
            }
        }
    } catch (const SetupError&) {
        throw;
    } catch (const nlohmann::json::exception& e) {
        std::string m = e.what();  // without the library's "[json.exception.type_error.302] "
        if (const auto close = m.find("] "); m.rfind("[json.exception.", 0) == 0 && close != std::string::npos) {
            m.erase(0, close + 2);
        }
        throw SetupError(src + ": " + model::quoteCapped(m));
    } catch (const std::exception& e) {
        const std::string m = e.what();
        throw SetupError(m.rfind(src, 0) == 0 ? m : src + ": " + m);
    }
    return s;
}

Setup parseSetup(const std::string& text, const std::string& src, const std::string& baseDir) {
    nlohmann::json j;
    try {
        j = model::parseJsonText(text, src);
    } catch (const model::JsonError& e) {
        throw SetupError(e.what());
    }
    return setupFromJson(j, src, baseDir);
}

RunRequest requestFromSetup(const Setup& s, const std::string& src, const std::string& baseDir) {
    RunRequest r;
    try {
        r.runner.experiment = experiment::experimentFromJson(s.experiment, src + ": key 'experiment'", baseDir);
        r.runner.controller = control::parseControllerKind(s.controller);
    } catch (const std::exception& e) {
        const std::string m = e.what();
        throw SetupError(m.rfind(src, 0) == 0 ? m : src + ": " + m);
    }
    r.runner.experiment.overrides.clear();  // already in the setup's effective parameters
    r.runner.params = s.params;
    r.runner.supplies = s.supplies;
    r.backendUrl = s.backend;
    r.rig = s.rig;
    r.speed = s.speed;
    r.runner.twin.enabled = s.twin;  // the twin's model: the run's parameters
    if (!s.twinBaseline.is_null()) {
        r.runner.twin.monitor = rig::twinBaselineFromJson(s.twinBaseline, src + ": key 'twin_baseline'");
        r.runner.twin.baseline = src + " (twin_baseline)";
    }
    r.onRecordFailure = s.recordOnFailure;
    return r;
}

RunRequest loadRunRequest(const std::string& path) {
    return requestFromSetup(loadSetup(path), path, std::filesystem::path(path).parent_path().string());
}

void saveSetup(const Setup& s, const std::string& path) {
    std::ofstream out(path);
    if (!out) throw SetupError(path + ": cannot write the setup file");
    out << setupToJson(s).dump(2) << '\n';
    if (!out) throw SetupError(path + ": write failed");
}

Setup loadSetup(const std::string& path) {
    nlohmann::json j;
    try {
        j = model::readJsonFile(path, "setup file");
    } catch (const model::JsonError& e) {
        throw SetupError(e.what());
    }
    return setupFromJson(j, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace ehss::session
