#include "experiment/Experiment.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "model/EmbeddedFiles.h"
#include "model/JsonFile.h"

namespace ehss::experiment {

namespace {

constexpr double kBar = 1e5;

// What the paper reports for a built-in experiment (not part of the experiment file format:
// the files describe a run, these are the published figures it is compared against).
std::optional<PaperFigures> paperFigures(const std::string& id) {
    PaperFigures p;
    if (id == "harmonic") {
        p.fixed_J = 20e3;
        p.vspc_J = 14.8e3;
        p.loadSensing_J = 7.5e3;
        p.savingVsFixed_vspc = 1.0 - 14.8 / 20.0;
        p.savingVsFixed_loadSensing = 0.625;
        p.maxMargin_Pa = 7.5 * kBar;
        p.absmcMaxError_m = 1.2e-3;
        p.absmcMeanError_m = 0.75e-3;
        p.smcMeanError_m = 0.9e-3;
        p.smcPeakError_m = 3e-3;
        p.notes = "Figs 4-7, 9: measured on the rig (sensor noise, valve deadband, unstated load).";
    } else if (id == "harmonic-alpha-0.7") {
        p.notes = "Fig 8: slightly smaller tracking error than alpha 0.86, more energy; no figures given.";
    } else if (id == "multistep") {
        p.fixed_J = 28e3;
        p.savingVsFixed_vspc = 0.62;
        p.savingVsFixed_loadSensing = 0.90;
        p.vspc_J = 28e3 * (1.0 - 0.62);
        p.loadSensing_J = 28e3 * (1.0 - 0.90);
        p.maxMargin_Pa = 10 * kBar;
        p.notes = "Figs 10-12: savings 'about' 62 % and 90 %; energies derived from them.";
    } else {
        return std::nullopt;  // alpha-study: a study of this project, not a figure of the paper
    }
    return p;
}

double number(const nlohmann::json& j, const char* key, double def, const std::string& where) {
    if (!j.contains(key)) return def;
    const auto& v = j.at(key);
    if (!v.is_number()) {
        throw std::invalid_argument(where + ": '" + key + "' must be a number, got " + model::quoteJson(v));
    }
    return v.get<double>();
}

// Every experiment, from a file or a bare CSV reference, runs at most a day.
constexpr double kMaxDuration_s = 24 * 3600.0;

void checkDuration(double duration_s, const std::string& what) {
    if (!(duration_s > 0.0 && duration_s <= kMaxDuration_s)) {
        throw std::invalid_argument(what + " = " + model::formatValue(duration_s) +
                                    " s is out of range (0, 86400] s");
    }
}

}  // namespace

model::ParameterSet Experiment::applyTo(const model::ParameterSet& base) const {
    model::ParameterSet s = base;
    for (const auto& [key, value] : overrides) s.set(key, value);
    s.validate();
    return s;
}

std::vector<std::string> builtinExperimentIds() {
    return {"harmonic", "harmonic-alpha-0.7", "multistep", "alpha-study"};
}

bool isBuiltinExperiment(const std::string& id) {
    for (const auto& b : builtinExperimentIds()) {
        if (b == id) return true;
    }
    return false;
}

Experiment makeBuiltinExperiment(const std::string& id) {
    if (isBuiltinExperiment(id)) {
        // The shipped file itself, compiled in (model/EmbeddedFiles.h).
        const std::string name = "experiments/" + id + ".json";
        const std::string_view text = model::embeddedFile(name);
        if (text.empty()) throw std::logic_error("built-in experiment '" + id + "' is not embedded");
        const std::string src = "built-in experiment " + name;
        Experiment e = model::withJsonErrors(src, [&] {
            return experimentFromJson(model::parseJsonText(text, src), src, "");
        });
        e.paper = paperFigures(id);
        return e;
    }
    std::string list;
    for (const auto& b : builtinExperimentIds()) list += (list.empty() ? "" : ", ") + b;
    throw std::invalid_argument("unknown experiment '" + id + "'; built-in: " + list +
                                ", or a path to an experiment .json or a reference .csv");
}

Experiment experimentFromJson(const nlohmann::json& j, const std::string& src,
                              const std::string& baseDir) {
    if (!j.is_object()) throw std::invalid_argument(src + ": an experiment must be a JSON object");
    static const char* kKeys[] = {"id", "title", "duration_s", "reference", "parameters"};
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const char* k : kKeys) known = known || it.key() == k;
        if (!known) {
            throw std::invalid_argument(src + ": unknown key '" + model::quoteCapped(it.key()) +
                                        "'; allowed: id, title, duration_s, reference, parameters");
        }
    }
    if (!j.contains("reference") || !j["reference"].is_object()) {
        throw std::invalid_argument(src + ": 'reference' object is required");
    }
    const auto& r = j["reference"];
    const std::string where = src + ": reference";
    const std::string type = model::optionalString(r, "type", "", where);
    Experiment e;
    if (type == "builtin") {
        e = makeBuiltinExperiment(model::optionalString(r, "id", "", where));
    } else if (type == "harmonic") {
        HarmonicSpec h;
        h.offset_m = number(r, "offset_m", h.offset_m, where);
        h.amplitude_m = number(r, "amplitude_m", h.amplitude_m, where);
        h.frequency_Hz = number(r, "frequency_Hz", h.frequency_Hz, where);
        h.duration_s = number(j, "duration_s", h.duration_s, src);
        e.reference = makeHarmonic(h);
    } else if (type == "steps") {
        StepListSpec s;
        s.start_m = number(r, "start_m", s.start_m, where);
        if (!r.contains("moves") || !r["moves"].is_array()) {
            throw std::invalid_argument(where + ": 'moves' must be an array of [start_s, duration_s, target_m]");
        }
        std::size_t i = 0;
        for (const auto& m : r["moves"]) {
            if (!m.is_array() || m.size() != 3 || !m[0].is_number() || !m[1].is_number() ||
                !m[2].is_number()) {
                throw std::invalid_argument(where + ": moves[" + std::to_string(i) +
                                            "] must be [start_s, duration_s, target_m], got " + model::quoteJson(m));
            }
            s.moves.push_back({m[0].get<double>(), m[1].get<double>(), m[2].get<double>()});
            ++i;
        }
        s.duration_s = number(j, "duration_s", 0.0, src);
        e.reference = makeStepList(s);
    } else if (type == "ramp") {
        RampSpec s;
        s.start_m = number(r, "start_m", s.start_m, where);
        s.end_m = number(r, "end_m", s.end_m, where);
        s.start_s = number(r, "start_s", s.start_s, where);
        s.speed_m_s = number(r, "speed_m_s", s.speed_m_s, where);
        s.blend_s = number(r, "blend_s", s.blend_s, where);
        s.hold_s = number(r, "hold_s", s.hold_s, where);
        s.returning = model::optionalBool(r, "returning", s.returning, where);
        s.duration_s = number(j, "duration_s", 0.0, src);
        e.reference = makeRamp(s);
    } else if (type == "csv") {
        const std::string file = model::optionalString(r, "file", "", where);
        if (file.empty()) throw std::invalid_argument(where + ": 'file' is required for type csv");
        std::filesystem::path p(file);
        if (p.is_relative()) p = std::filesystem::path(baseDir) / p;
        CsvReferenceSpec c;
        c.smoothing = number(r, "smoothing", 0.0, where);
        e.reference = loadCsvReference(p.string(), c);
    } else {
        throw std::invalid_argument(where + ": unknown type '" + model::quoteCapped(type) +
                                    "'; allowed: harmonic, steps, ramp, csv, builtin");
    }
    e.id = model::optionalString(j, "id", e.id.empty() ? std::filesystem::path(src).stem().string() : e.id, src);
    e.title = model::optionalString(j, "title", e.title.empty() ? e.reference->describe() : e.title, src);
    e.duration_s = number(j, "duration_s", e.duration_s > 0 ? e.duration_s : e.reference->duration_s(), src);
    checkDuration(e.duration_s, src + ": 'duration_s'");
    if (j.contains("parameters")) {
        model::ParameterSet check;
        check.mergeJson(j["parameters"], src + ": parameters");  // validates every entry
        for (const auto& key : check.changedKeys()) {
            bool replaced = false;
            for (auto& [k, v] : e.overrides) {
                if (k == key) {
                    v = check.get(key);
                    replaced = true;
                }
            }
            if (!replaced) e.overrides.emplace_back(key, check.get(key));
        }
    }
    return e;
}

Experiment loadExperimentFile(const std::string& path) {
    const nlohmann::json j = model::readJsonFile(path, "experiment file");
    return model::withJsonErrors(path, [&] {
        return experimentFromJson(j, path, std::filesystem::path(path).parent_path().string());
    });
}

Experiment resolveExperiment(const std::string& nameOrPath) {
    if (isBuiltinExperiment(nameOrPath)) return makeBuiltinExperiment(nameOrPath);
    const std::filesystem::path p(nameOrPath);
    if (p.extension() == ".json") return loadExperimentFile(nameOrPath);
    if (p.extension() == ".csv") {
        Experiment e;
        e.id = p.stem().string();
        e.reference = loadCsvReference(nameOrPath, {});
        e.title = "CSV reference " + p.filename().string();
        e.duration_s = e.reference->duration_s();
        checkDuration(e.duration_s, nameOrPath + ": duration (the last sample time)");
        return e;
    }
    return makeBuiltinExperiment(nameOrPath);  // throws with the list
}

}  // namespace ehss::experiment
