// _ehss: the compiled half of the Python package `ehss` (python/ehss/__init__.py wraps it).
// Everything here assembles requests for the core (session, sweep, recordings) from Python
// arguments, as app/cli does from the command line, and converts the results; no engine code.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "Convert.h"
#include "Interruptible.h"
#include "PrefaultAllocator.h"
#include "Study.h"
#include "control/Controller.h"
#include "experiment/ExperimentRunner.h"
#include "experiment/RunReport.h"
#include "experiment/SignalCatalogue.h"
#include "experiment/Sweep.h"
#include "io/Recording.h"
#include "io/Replay.h"
#include "model/Parameters.h"
#include "model/PlantProfile.h"
#include "session/RunInputs.h"
#include "session/Session.h"

namespace py = pybind11;

namespace ehss::python {

namespace {

// The inputs common to run and sweep, resolved as ehss-cli resolves them (session/RunInputs.h):
// the experiment's own values, then the plant profile, then each parameter in the order given
// ("key=value" text, as --set KEY=VALUE).
struct RunInputs {
    experiment::RunnerConfig runner;
    sim::IntegratorConfig integrator;
};

RunInputs resolveInputs(const std::string& experimentName, const std::vector<std::string>& sets,
                        const std::vector<std::string>& supplies, const std::string& controller,
                        const std::optional<std::string>& profile, const std::string& integrator) {
    RunInputs in;
    in.runner.controller = control::parseControllerKind(controller);
    in.runner.supplies = session::parseSupplies(supplies);
    in.integrator = sim::defaultIntegratorConfig(sim::parseIntegratorKind(integrator));
    session::resolveRunInputs(in.runner, experimentName, profile.value_or(""), "", sets);
    return in;
}

// A lane's samples (PrefaultAllocator.h: the buffer is populated before the run fills it).
using LaneSamples = std::vector<experiment::Sample, PrefaultAllocator<experiment::Sample>>;

// Collects every sample of a batch run, per lane (the run is single-threaded: no locking).
class SampleCollector : public experiment::SampleSink {
public:
    SampleCollector(std::size_t lanes, std::size_t expectedTicks) : lanes_(lanes) {
        for (auto& l : lanes_) l.reserve(expectedTicks);
    }
    void onSample(const experiment::Sample& s) noexcept override {
        const auto lane = static_cast<std::size_t>(s.lane);
        if (lane < lanes_.size()) lanes_[lane].push_back(s);  // reserved: no allocation in a normal run
    }
    std::vector<LaneSamples> take() { return std::move(lanes_); }

private:
    std::vector<LaneSamples> lanes_;
};

// The samples of a finished run, kept on the C++ side: a signal's array is built when Python
// asks for it (Result.signals is filled on first access), so ehss.run costs the run itself.
class RunSamples {
public:
    RunSamples(std::vector<model::SupplyKind> supplies, std::vector<LaneSamples> lanes)
        : supplies_(std::move(supplies)), lanes_(std::move(lanes)) {}
    std::vector<std::string> supplies() const {
        std::vector<std::string> out;
        for (const auto k : supplies_) out.emplace_back(model::supplyName(k));
        return out;
    }
    std::size_t ticks() const { return lanes_.empty() ? 0 : lanes_.front().size(); }
    // The signals of a lane: the run's (t_s, xd_m, xd_dot_m_s), then the lane's of the
    // catalogue, derived ones (e_m) included, without the shadow twin's.
    static std::vector<std::string> signalNames() {
        std::vector<std::string> out;
        for (const auto* def : experiment::kRunSignals) out.emplace_back(def->name);
        for (const auto& def : experiment::kSignals) {
            if (def.scope == experiment::SignalScope::Lane && def.availability != experiment::SignalAvailability::TwinOnly) {
                out.emplace_back(def.name);
            }
        }
        return out;
    }
    py::array_t<double> signal(const std::string& supply, const std::string& name) const;

private:
    std::vector<model::SupplyKind> supplies_;
    std::vector<LaneSamples> lanes_;
};

py::array_t<double> signalArray(const LaneSamples& samples, const experiment::SignalDef& def) {
    py::array_t<double> a(static_cast<py::ssize_t>(samples.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < samples.size(); ++i) m(static_cast<py::ssize_t>(i)) = def.get(samples[i]);
    return a;
}

py::array_t<double> RunSamples::signal(const std::string& supply, const std::string& name) const {
    const model::SupplyKind kind = model::parseSupplyKind(supply);
    const auto at = std::find(supplies_.begin(), supplies_.end(), kind);
    if (at == supplies_.end()) throw std::invalid_argument("supply '" + supply + "' was not a lane of this run");
    const experiment::SignalDef* def = experiment::findSignal(name);
    const auto names = signalNames();
    if (!def || std::find(names.begin(), names.end(), name) == names.end()) {
        throw std::invalid_argument("unknown signal '" + name + "'");
    }
    return signalArray(lanes_[static_cast<std::size_t>(at - supplies_.begin())], *def);
}

py::dict runImpl(const std::string& experimentName, const std::vector<std::string>& sets,
                 const std::vector<std::string>& supplies, const std::string& controller,
                 const std::optional<std::string>& profile, const std::string& integrator, bool keepSignals) {
    session::RunRequest req;
    {
        RunInputs in = resolveInputs(experimentName, sets, supplies, controller, profile, integrator);
        req.runner = std::move(in.runner);
        req.integrator = in.integrator;
    }
    req.backendUrl = "sim";
    req.speed = 1.0;
    req.suppliesChosen = true;
    session::Session session(req);  // the session's own validation (supplies, experiment)
    const auto& runner = session.request().runner;
    const double ts = session.params().get("control.sample_time");
    const auto expected = static_cast<std::size_t>(std::ceil(runner.experiment.duration_s / ts)) + 2;
    SampleCollector collector(keepSignals ? runner.supplies.size() : 0, expected);
    std::vector<experiment::SampleSink*> sinks;
    if (keepSignals) sinks.push_back(&collector);
    runInterruptible([&](const std::atomic<bool>& stop) { session.runToEnd(&stop, sinks); });
    const experiment::RunResult& result = session.result();
    const nlohmann::json j = session.resultJson();  // the JSON of ehss-cli run --json

    py::dict units;
    for (const auto& def : experiment::kSignals) units[py::str(std::string(def.name))] = py::str(std::string(def.unit));
    const io::RecordingInfo info = io::recordingInfo(runner, session.params(), model::describeProfile(session.params()));
    std::vector<std::string> columnUnits;
    const auto columns = io::recordingColumns(info, &columnUnits);

    py::dict out;
    out["metrics"] = toPython(j);
    out["samples"] = keepSignals ? py::cast(RunSamples(runner.supplies, collector.take())) : py::none();
    std::vector<std::string> supplyNames;
    for (const auto k : runner.supplies) supplyNames.emplace_back(model::supplyName(k));
    out["supplies"] = supplyNames;
    out["units"] = units;
    out["columns"] = columns;
    out["column_units"] = columnUnits;
    out["ok"] = result.ok;
    out["error"] = result.error;
    return out;
}

// A study checked as ehss-cli sweep checks it before any point runs: spec, inputs, every point.
struct SweepSetup {
    experiment::SweepSpec spec;
    RunInputs in;
    std::size_t points = 0;  // of this shard
};

SweepSetup prepareSweep(const std::string& experimentName, const std::vector<std::pair<std::string, std::string>>& axes,
                        int samples, std::optional<std::uint64_t> seed, int jobs, const std::vector<std::string>& sets,
                        const std::vector<std::string>& supplies, const std::string& controller,
                        const std::optional<std::string>& profile, const std::string& integrator,
                        const std::optional<std::pair<int, int>>& shard) {
    SweepSetup setup;
    experiment::SweepSpec& spec = setup.spec;
    for (const auto& [key, text] : axes) spec.axes.push_back(experiment::parseSweepAxis(key + "=" + text));
    if (samples < 0 || samples > 100000) {
        throw std::invalid_argument("samples = " + std::to_string(samples) + ": allowed 1..100000 (0: a grid)");
    }
    spec.samples = samples;
    if (seed) spec.seed = *seed;
    if (seed && !spec.monteCarlo()) throw std::invalid_argument("sweep: seed is for Monte Carlo (normal(...), uniform(...))");
    if (jobs < 1 || jobs > 256) throw std::invalid_argument("jobs = " + std::to_string(jobs) + ": allowed 1..256");
    if (shard) {  // checked with the rest of the spec (SweepSpec::validate)
        spec.shardIndex = shard->first;
        spec.shardCount = shard->second;
    }
    setup.in = resolveInputs(experimentName, sets, supplies, controller, profile, integrator);
    spec.validate();
    setup.points = experiment::shardPoints(spec, setup.in.runner.params).size();  // validates every point
    return setup;
}

py::dict sweepImpl(const std::string& experimentName, const std::vector<std::pair<std::string, std::string>>& axes,
                   int samples, std::optional<std::uint64_t> seed, int jobs, const std::vector<std::string>& sets,
                   const std::vector<std::string>& supplies, const std::string& controller,
                   const std::optional<std::string>& profile, const std::string& integrator,
                   const std::optional<std::pair<int, int>>& shard) {
    const SweepSetup setup = prepareSweep(experimentName, axes, samples, seed, jobs, sets, supplies, controller, profile,
                                          integrator, shard);
    const experiment::SweepSpec& spec = setup.spec;
    const RunInputs& in = setup.in;
    const nlohmann::json header = experiment::sweepHeader(in.runner, in.integrator);

    std::vector<nlohmann::json> results;
    runInterruptible([&](const std::atomic<bool>& stop) {
        experiment::SweepOptions opts;
        opts.jobs = jobs;
        opts.stop = &stop;
        results = experiment::runSweep(spec, in.runner, in.integrator, opts);
    });
    const nlohmann::json doc = experiment::sweepDocument(spec, header, std::move(results), false);
    return toPython(doc).cast<py::dict>();
}

py::dict loadRecordingImpl(const std::string& path) {
    std::vector<std::vector<double>> columns;
    io::RecordingReader reader;
    {
        py::gil_scoped_release release;
        reader = io::readRecording(path, [&](const std::vector<std::string>& names, const double* row) {
            if (columns.empty()) columns.resize(names.size());
            for (std::size_t i = 0; i < names.size(); ++i) columns[i].push_back(row[i]);
        });
    }
    std::vector<std::string> units;
    const auto names = io::recordingColumns(reader.info, &units);
    py::dict data, unitOf;
    for (std::size_t i = 0; i < reader.columns.size(); ++i) {
        const std::vector<double> empty;
        const auto& c = i < columns.size() ? columns[i] : empty;
        py::array_t<double> a(static_cast<py::ssize_t>(c.size()));
        std::copy(c.begin(), c.end(), a.mutable_data());
        data[py::str(reader.columns[i])] = a;
        const auto at = std::find(names.begin(), names.end(), reader.columns[i]);
        unitOf[py::str(reader.columns[i])] = at != names.end() ? units[static_cast<std::size_t>(at - names.begin())] : "";
    }
    py::dict out;
    out["header"] = toPython(reader.header);
    out["columns"] = data;
    out["units"] = unitOf;
    out["complete"] = reader.complete;
    return out;
}

}  // namespace

}  // namespace ehss::python

PYBIND11_MODULE(_ehss, m) {
    using namespace ehss;
    using namespace ehss::python;
    m.doc() = "EHSS Lab engine bindings (use the ehss package, which wraps this module).";
    py::class_<RunSamples>(m, "RunSamples", "The samples of a finished run; arrays are built on request.")
        .def("supplies", &RunSamples::supplies, "The run's lanes, in order.")
        .def("ticks", &RunSamples::ticks, "Samples per lane (control ticks).")
        .def_static("signal_names", &RunSamples::signalNames, "Signal names of every lane (run signals first).")
        .def("signal", &RunSamples::signal, py::arg("supply"), py::arg("name"),
             "One lane's signal as a new float64 array, one value per tick.");
    m.def(
        "parameters",
        [] {
            py::list out;
            for (const auto& s : model::ParameterRegistry::instance().specs()) {
                py::dict d;
                d["key"] = s.key;
                d["default"] = s.defaultValue;
                d["unit"] = s.unit;
                d["min"] = s.min;
                d["max"] = s.max;
                d["description"] = s.description;
                d["integer"] = s.integer;
                d["choices"] = s.choices;
                out.append(d);
            }
            return out;
        },
        "Metadata of every parameter (key, default, unit, min, max, description, integer, choices), SI units.");
    m.def("experiments", [] { return experiment::builtinExperimentIds(); }, "Ids of the built-in experiments.");
    m.def(
        "signals",
        [] {
            py::list out;
            for (const auto& s : experiment::kSignals) {
                py::dict d;
                d["name"] = std::string(s.name);
                d["unit"] = std::string(s.unit);
                d["description"] = std::string(s.description);
                d["scope"] = s.scope == experiment::SignalScope::Run ? "run" : "lane";
                d["recorded"] = s.recorded;
                out.append(d);
            }
            return out;
        },
        "The signal catalogue: name, SI unit, description, scope (run or lane), recorded.");
    m.def("run", &runImpl, py::arg("experiment"), py::arg("sets"), py::arg("supplies"), py::arg("controller"),
          py::arg("profile"), py::arg("integrator"), py::arg("signals") = true,
          "One simulated run to its end (GIL released); returns metrics, signals and units as dicts.");
    m.def("sweep", &sweepImpl, py::arg("experiment"), py::arg("axes"), py::arg("samples"), py::arg("seed"),
          py::arg("jobs"), py::arg("sets"), py::arg("supplies"), py::arg("controller"), py::arg("profile"),
          py::arg("integrator"), py::arg("shard"),
          "A parameter study (grid or Monte Carlo) on the worker pool (GIL released); returns the sweep document.");
    m.def(
        "sweep_points",
        [](const std::string& experimentName, const std::vector<std::pair<std::string, std::string>>& axes, int samples,
           std::optional<std::uint64_t> seed, int jobs, const std::vector<std::string>& sets,
           const std::vector<std::string>& supplies, const std::string& controller,
           const std::optional<std::string>& profile, const std::string& integrator) {
            return prepareSweep(experimentName, axes, samples, seed, jobs, sets, supplies, controller, profile,
                                integrator, std::nullopt)
                .points;
        },
        py::arg("experiment"), py::arg("axes"), py::arg("samples"), py::arg("seed"), py::arg("jobs"), py::arg("sets"),
        py::arg("supplies"), py::arg("controller"), py::arg("profile"), py::arg("integrator"),
        "The number of points of a study, its inputs and every point checked as sweep checks them (no run).");
    m.def(
        "replay",
        [](const std::string& path) {
            nlohmann::json j;
            {
                py::gil_scoped_release release;
                j = io::toJson(io::replayRecording(path));
            }
            return toPython(j);
        },
        py::arg("path"), "Paper-style energies of a recording, as ehss-cli replay --json.");
    m.def("load_recording", &loadRecordingImpl, py::arg("path"),
          "A recording read back: header dict, columns (name -> float64 array), units, complete.");
    registerStudy(m);
}
