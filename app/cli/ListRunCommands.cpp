// ehss-cli list / run.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "HardwareRun.h"
#include "experiment/ExperimentRunner.h"
#include "experiment/RunReport.h"
#include "io/Recorder.h"
#include "model/PlantProfile.h"

namespace ehss::cli {

namespace {

const char* kRunHelp =
    "usage: ehss-cli run EXPERIMENT [options]\n"
    "  EXPERIMENT               harmonic | harmonic-alpha-0.7 | multistep | alpha-study\n"
    "                           | FILE.json (setup) | FILE.csv (reference: t [s], x [m])\n"
    "  --controller absmc|smc|pid            (default absmc)\n"
    "  --supply fixed|vspc|load_sensing|all  (default all: the three in lockstep)\n"
    "  --set KEY=VALUE          set a parameter in SI units (repeatable; 'ehss-cli list')\n"
    "  --params FILE.json       load parameters ({\"key\": value, ...})\n"
    "  --json                   print exactly one JSON object on stdout\n"
    "  --backend sim|modbus://HOST:PORT   simulated lanes (default) or a rig over Modbus TCP\n"
    "                           (one supply, default load_sensing, paced at 1x, safety supervisor)\n"
    "  --register-map FILE      register map of the rig (default: built-in virtual-rig map)\n"
    "  --reply-timeout-ms N     Modbus reply timeout, 1..1000 ms (default 20)\n"
    "  --unit-id N              Modbus unit id, 0..255 (default: the register map's)\n"
    "  --no-rt                  do not request SCHED_FIFO / mlockall for the hardware loop\n"
    "  --profile reference|nonideal   plant profile (MODEL.md section 7; default: the experiment's)\n"
    "  --record FILE.csv|FILE.mat     record every signal at the control rate (any backend;\n"
    "                           'ehss-cli replay FILE' evaluates it)\n";

}  // namespace

int runList(Args& args) {
    bool json = false;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--json") json = true;
        else if (opt == "--help") {
            std::puts("usage: ehss-cli list [--json]");
            return 0;
        } else throw UsageError("list: unknown option '" + opt + "'");
    }
    const auto& specs = model::ParameterRegistry::instance().specs();
    if (json) {
        nlohmann::json j;
        j["experiments"] = experiment::builtinExperimentIds();
        j["controllers"] = {"absmc", "smc", "pid"};
        j["supplies"] = {"fixed", "vspc", "load_sensing"};
        j["integrators"] = {"rk4", "cvode"};
        for (const auto& s : specs) {
            j["parameters"].push_back({{"key", s.key}, {"unit", s.unit}, {"default", s.defaultValue},
                                       {"min", s.min}, {"max", s.max}, {"description", s.description}});
        }
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    std::puts("experiments:");
    for (const auto& id : experiment::builtinExperimentIds()) {
        const auto e = experiment::makeBuiltinExperiment(id);
        std::printf("  %-20s %s (%.3f s)\n", id.c_str(), e.title.c_str(), e.duration_s);
    }
    std::puts("controllers:  absmc (adaptive backstepping sliding mode), smc, pid");
    std::puts("supplies:     fixed, vspc, load_sensing");
    std::puts("integrators:  rk4 (default), cvode");
    std::puts("parameters (SI units; --set KEY=VALUE):");
    std::printf("  %-24s %14s  %-12s %-26s %s\n", "key", "default", "unit", "range", "description");
    for (const auto& s : specs) {
        const std::string range = "[" + model::formatValue(s.min) + ", " + model::formatValue(s.max) + "]";
        std::printf("  %-24s %14s  %-12s %-26s %s\n", s.key.c_str(),
                    model::formatValue(s.defaultValue).c_str(), s.unit.c_str(), range.c_str(),
                    s.description.c_str());
    }
    return 0;
}

int runRun(Args& args) {
    experiment::RunnerConfig cfg;
    sim::IntegratorConfig integ = defaultIntegrator();
    std::string experimentName;
    bool json = false;
    std::vector<std::string> sets;
    std::string paramsFile;
    HardwareRunOptions hw;
    std::string profileText, recordPath;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::fputs(kRunHelp, stdout);
            std::fputs(integratorOptionsHelp().c_str(), stdout);
            return 0;
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--controller") {
            cfg.controller = control::parseControllerKind(args.value(opt));
        } else if (opt == "--supply") {
            const std::string v = args.value(opt);
            hw.supplyGiven = true;
            if (v == "all") {
                cfg.supplies = {model::SupplyKind::Fixed, model::SupplyKind::Vspc,
                                model::SupplyKind::LoadSensing};
            } else {
                cfg.supplies = {model::parseSupplyKind(v)};
            }
        } else if (opt == "--set") {
            sets.push_back(args.value(opt));
        } else if (opt == "--params") {
            paramsFile = args.value(opt);
        } else if (opt == "--backend") {
            hw.url = args.value(opt);
        } else if (opt == "--register-map") {
            hw.registerMapFile = args.value(opt);
        } else if (opt == "--reply-timeout-ms") {
            hw.replyTimeout_s = 1e-3 * parseNumber(opt, args.value(opt), 1.0, 1000.0, "ms");
        } else if (opt == "--unit-id") {
            hw.unitId = parseInt(opt, args.value(opt), 0, 255);
        } else if (opt == "--no-rt") {
            hw.realtime = false;
        } else if (opt == "--profile") {
            profileText = args.value(opt);
            model::parsePlantProfile(profileText);  // validate now
        } else if (opt == "--record") {
            recordPath = args.value(opt);
            io::validateRecordPath(recordPath);
        } else if (parseIntegratorOption(opt, args, integ)) {
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("run: unknown option '" + opt + "' (see ehss-cli run --help)");
        } else if (experimentName.empty()) {
            experimentName = opt;
        } else {
            throw UsageError("run: more than one experiment given ('" + experimentName + "', '" + opt + "')");
        }
    }
    if (experimentName.empty()) throw UsageError("run: EXPERIMENT is required (see ehss-cli run --help)");
    resolveRunInputs(cfg, experimentName, profileText, paramsFile, sets);
    const model::ParameterSet& params = cfg.params;

    if (!hw.url.empty() && hw.url != "sim") {
        hw.recordPath = recordPath;
        return runHardware(cfg, hw, json);
    }
    std::unique_ptr<io::Recorder> recorder;
    std::vector<experiment::SampleSink*> sinks;
    if (!recordPath.empty()) {
        io::RecordingInfo info;
        info.experiment = cfg.experiment.id;
        info.controller = control::controllerName(cfg.controller);
        info.profile = model::describeProfile(params);
        info.sampleTime_s = params.get("control.sample_time");
        info.supplies = cfg.supplies;
        info.params = params;
        recorder = std::make_unique<io::Recorder>(recordPath, info);
        sinks.push_back(recorder.get());
    }
    const experiment::RunResult res = experiment::runSimulation(cfg, integ, sinks);
    // A failed recording (full disk, I/O error) fails the run: exit 1, the report still
    // printed with the error in it (as a hardware run does).
    const std::string recordError = recorder ? recorder->closeReportingError() : std::string();
    if (json) {
        auto j = experiment::toJson(res, &cfg.experiment);
        j["integrator"] = sim::integratorName(integ.kind);
        j["profile"] = model::describeProfile(params);
        if (recorder) {
            j["recording"] = {{"path", recordPath},
                              {"rows", recorder->rowsWritten()},
                              {"error", recordError.empty() ? nlohmann::json(nullptr) : nlohmann::json(recordError)}};
        }
        std::cout << j.dump(2) << '\n';
    } else {
        std::fputs(experiment::formatTable(res, &cfg.experiment).c_str(), stdout);
    }
    if (!recordError.empty()) {
        std::fprintf(stderr, "ehss-cli: recording %s failed: %s\n", recordPath.c_str(), recordError.c_str());
        return 1;
    }
    if (!res.ok) {
        std::fprintf(stderr, "ehss-cli: run failed: %s\n", res.error.c_str());
        return 1;
    }
    return 0;
}

}  // namespace ehss::cli
