// _ehss.merge and _ehss.fit: the shard merge of the sweep engine and the rig calibration of
// core/calibrate, with their arguments assembled as ehss-cli merge and ehss-cli fit assemble
// theirs (app/cli/SweepCommand.cpp runMerge, app/cli/FitCommand.cpp runFit).
#include "Study.h"

#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "Convert.h"
#include "Interruptible.h"
#include "calibrate/Calibration.h"
#include "experiment/Sweep.h"
#include "model/Number.h"
#include "model/Parameters.h"
#include "sim/Integrator.h"

namespace py = pybind11;

namespace ehss::python {

namespace {

// Shard documents as JSON text (ehss/__init__.py dumps the dicts): the same values the CLI
// reads from its files, so the merged document is the one of `ehss-cli merge --json`.
py::dict mergeImpl(const std::vector<std::string>& texts, const std::vector<std::string>& names) {
    if (names.size() != texts.size()) {
        throw std::invalid_argument("merge: " + std::to_string(texts.size()) + " documents but " +
                                    std::to_string(names.size()) + " names");
    }
    std::vector<nlohmann::json> docs;
    docs.reserve(texts.size());
    for (std::size_t i = 0; i < texts.size(); ++i) {
        try {
            docs.push_back(nlohmann::json::parse(texts[i]));
        } catch (const nlohmann::json::parse_error& e) {
            throw std::invalid_argument(names[i] + ": not JSON (" + e.what() + ")");
        }
    }
    nlohmann::json merged;
    {
        py::gil_scoped_release release;
        merged = experiment::mergeSweepDocuments(docs, names);
    }
    return toPython(merged).cast<py::dict>();
}

// A number given from Python, checked as the CLI checks the option's text: the message names
// the argument, the value, the unit and the allowed range.
double checkedNumber(double v, const std::string& field, double lo, double hi, const std::string& unit) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return model::parseNumber(text, field, unit, lo, hi);
}

struct FitArgs {
    std::vector<std::string> recordings, validate, fit, lanes, sets;
    std::string signals, method, start, integrator;
    std::vector<std::pair<std::string, double>> weights;
    double window_s = 0.5;
    std::optional<double> commandDelay_ms;
    int maxEvals = 0, jobs = 0;
    std::optional<std::string> paramsFile;
};

calibrate::FitOptions fitOptions(const FitArgs& a) {
    calibrate::FitOptions o;
    o.compared = calibrate::parseFitSignals(a.signals);
    for (const auto& [name, w] : a.weights) {
        const auto sig = calibrate::parseFitSignals(name);
        if (sig.size() != 1) throw std::invalid_argument("weights: one signal per key, got '" + name + "'");
        o.weights[static_cast<std::size_t>(sig[0])] = checkedNumber(w, "weights " + name, 0.0, 1e6, "");
    }
    o.window_s = checkedNumber(a.window_s, "window_s", 0.01, 60.0, "s");
    if (a.commandDelay_ms) o.commandDelay_s = 1e-3 * checkedNumber(*a.commandDelay_ms, "command_delay_ms", 0.0, 10.0, "ms");
    if (a.method == "local") o.method = calibrate::FitMethod::Local;
    else if (a.method == "global") o.method = calibrate::FitMethod::Global;
    else throw std::invalid_argument("method = '" + a.method + "': allowed local, global");
    if (a.maxEvals < 0 || a.maxEvals > 1000000) {
        throw std::invalid_argument("max_evals = " + std::to_string(a.maxEvals) + ": allowed 1..1000000 (0: the default)");
    }
    o.maxEvaluations = a.maxEvals;
    if (a.jobs < 0 || a.jobs > 1024) {
        throw std::invalid_argument("jobs = " + std::to_string(a.jobs) + ": allowed 1..1024 (0: every core)");
    }
    o.jobs = a.jobs;
    if (a.start != "recording" && a.start != "nominal") {
        throw std::invalid_argument("start = '" + a.start + "': allowed recording, nominal");
    }
    o.integrator = sim::defaultIntegratorConfig(sim::parseIntegratorKind(a.integrator));
    return o;
}

py::dict fitImpl(const FitArgs& a) {
    if (a.recordings.empty()) throw std::invalid_argument("fit: no recording given (ehss.fit([\"run.mat\"], fit=[KEY, ...]))");
    if (a.fit.empty()) throw std::invalid_argument("fit: no parameter to fit (fit=[\"plant.bulk_modulus\", ...])");
    calibrate::FitOptions o = fitOptions(a);
    std::vector<model::SupplyKind> lanes;
    for (const auto& l : a.lanes) lanes.push_back(model::parseSupplyKind(l));
    std::vector<calibrate::FitRecording> recs, val;
    calibrate::FitResult r;
    {
        py::gil_scoped_release release;  // reading the recordings is file I/O
        for (const auto& f : a.recordings) recs.push_back(calibrate::loadFitRecording(f, lanes, o.window_s));
        for (const auto& f : a.validate) val.push_back(calibrate::loadFitRecording(f, lanes, o.window_s));
    }
    calibrate::setFitModel(o, recs, a.fit, a.paramsFile.value_or(""), a.sets, a.start == "nominal");
    runInterruptible([&](const std::atomic<bool>& stop) { r = calibrate::fit(recs, o, &stop, {}, val); });
    py::dict out;
    out["document"] = toPython(calibrate::fitResultJson(r, o, recs));
    out["parameter_file"] = toPython(calibrate::fittedParameterFile(r));
    return out;
}

}  // namespace

void registerStudy(py::module_& m) {
    m.def("merge", &mergeImpl, py::arg("documents"), py::arg("names"),
          "Merges the sweep documents (JSON text) of one study's shards, as ehss-cli merge --json.");
    m.def(
        "fit",
        [](std::vector<std::string> recordings, std::vector<std::string> fit, std::vector<std::string> lanes,
           std::string signals, std::vector<std::pair<std::string, double>> weights, double window_s,
           std::optional<double> commandDelay_ms, std::string method, int maxEvals, int jobs,
           std::optional<std::string> paramsFile, std::vector<std::string> sets, std::string start,
           std::vector<std::string> validate, std::string integrator) {
            FitArgs a;
            a.recordings = std::move(recordings);
            a.fit = std::move(fit);
            a.lanes = std::move(lanes);
            a.signals = std::move(signals);
            a.weights = std::move(weights);
            a.window_s = window_s;
            a.commandDelay_ms = commandDelay_ms;
            a.method = std::move(method);
            a.maxEvals = maxEvals;
            a.jobs = jobs;
            a.paramsFile = std::move(paramsFile);
            a.sets = std::move(sets);
            a.start = std::move(start);
            a.validate = std::move(validate);
            a.integrator = std::move(integrator);
            return fitImpl(a);
        },
        py::arg("recordings"), py::arg("fit"), py::arg("lanes"), py::arg("signals"), py::arg("weights"),
        py::arg("window_s"), py::arg("command_delay_ms"), py::arg("method"), py::arg("max_evals"), py::arg("jobs"),
        py::arg("params_file"), py::arg("sets"), py::arg("start"), py::arg("validate"), py::arg("integrator"),
        "Rig calibration (GIL released): returns the document of ehss-cli fit --json and the fitted parameter file.");
}

}  // namespace ehss::python
