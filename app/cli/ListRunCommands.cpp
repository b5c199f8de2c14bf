// ehss-cli list / run.
#include <cstdio>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "SessionRun.h"
#include "experiment/ExperimentRunner.h"
#include "experiment/RunReport.h"
#include "io/Recorder.h"
#include "model/JsonFile.h"
#include "model/PlantProfile.h"
#include "session/RunInputs.h"
#include "session/SetupFile.h"

namespace ehss::cli {

namespace {

const char* kRunHelp =
    "usage: ehss-cli run EXPERIMENT [options]\n"
    "       ehss-cli run --setup FILE.json [options]\n"
    "  EXPERIMENT               harmonic | harmonic-alpha-0.7 | multistep | alpha-study\n"
    "                           | FILE.json (experiment) | FILE.csv (reference: t [s], x [m])\n"
    "  --setup FILE.json        run a setup saved by ehss-lab (experiment, controller, supplies,\n"
    "                           profile, backend + rig connection, parameters); the options\n"
    "                           given below override it: --controller, --supply, --backend and\n"
    "                           the rig options replace its values, then --profile, --params\n"
    "                           and each --set apply on top of its parameters, in that order\n"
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
    "                           'ehss-cli replay FILE' evaluates it)\n"
    "  --on-record-failure stop|continue   when the recording fails (full disk, I/O error): stop\n"
    "                           ends the run at once, a rig through a safety trip (default; a setup's\n"
    "                           recording.on_failure), continue runs on unrecorded with a warning;\n"
    "                           either way the run fails (exit 1, ok false) naming the file and errno\n"
    "  --twin                   run the shadow twin beside each lane: the model driven by the same\n"
    "                           commands, residuals measured - twin and mismatch alarms in the JSON\n"
    "                           ('twin': residuals.{x,v,p1,p2,ps}.{rms,max}, alarms[]); warnings only\n"
    "  --twin-params FILE.json  the twin's model (e.g. 'ehss-cli fit --out'; default: the run's)\n"
    "  --twin-baseline FILE     alarm thresholds from a clean run ('ehss-cli twin-baseline')\n";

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
    // Each given option, or empty: with --setup the setup's value stands unless one is given.
    std::optional<control::ControllerKind> controller;
    std::optional<std::vector<model::SupplyKind>> supplies;
    std::optional<std::string> url, registerMap;
    std::optional<double> replyTimeout_s;
    std::optional<int> unitId;
    std::optional<session::RecordingFailure> onRecordFailure;
    sim::IntegratorConfig integ = defaultIntegrator();
    std::string experimentName, setupFile, paramsFile, profileText, recordPath;
    std::vector<std::string> sets;
    bool json = false, realtime = true, twin = false;
    std::string twinParams, twinBaseline;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::fputs(kRunHelp, stdout);
            std::fputs(integratorOptionsHelp().c_str(), stdout);
            return 0;
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--setup") {
            setupFile = args.value(opt);
        } else if (opt == "--controller") {
            controller = control::parseControllerKind(args.value(opt));
        } else if (opt == "--supply") {
            supplies = session::parseSupplies({args.value(opt)});
        } else if (opt == "--set") {
            sets.push_back(args.value(opt));
        } else if (opt == "--params") {
            paramsFile = args.value(opt);
        } else if (opt == "--backend") {
            url = args.value(opt);
            session::BackendUrl::parse(*url);  // validate now
        } else if (opt == "--register-map") {
            registerMap = args.value(opt);
        } else if (opt == "--reply-timeout-ms") {
            replyTimeout_s = 1e-3 * parseNumber(opt, args.value(opt), 1.0, 1000.0, "ms");
        } else if (opt == "--unit-id") {
            unitId = parseInt(opt, args.value(opt), 0, 255);
        } else if (opt == "--no-rt") {
            realtime = false;
        } else if (opt == "--twin") {
            twin = true;
        } else if (opt == "--twin-params") {
            twinParams = args.value(opt);
            twin = true;
        } else if (opt == "--twin-baseline") {
            twinBaseline = args.value(opt);
            twin = true;
        } else if (opt == "--profile") {
            profileText = args.value(opt);
            model::parsePlantProfile(profileText);  // validate now
        } else if (opt == "--record") {
            recordPath = args.value(opt);
            io::validateRecordPath(recordPath);
        } else if (opt == "--on-record-failure") {
            onRecordFailure = session::parseRecordingFailure(args.value(opt), opt);
        } else if (parseIntegratorOption(opt, args, integ)) {
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("run: unknown option '" + model::quoteCapped(opt) + "' (see ehss-cli run --help)");
        } else if (experimentName.empty()) {
            experimentName = opt;
        } else {
            throw UsageError("run: more than one experiment given ('" + model::quoteCapped(experimentName) + "', '" +
                             model::quoteCapped(opt) + "')");
        }
    }
    session::RunRequest req;
    if (!setupFile.empty()) {
        if (!experimentName.empty()) {
            throw UsageError("run: give EXPERIMENT or --setup FILE.json, not both (the setup names its experiment)");
        }
        req = session::loadRunRequest(setupFile);  // SetupError (exit 2) names the file and key
        // The options given override the setup: profile, then --params, then each --set.
        if (!profileText.empty()) model::applyProfile(req.runner.params, model::parsePlantProfile(profileText));
        if (!paramsFile.empty()) req.runner.params.loadFile(paramsFile);
        for (const auto& a : sets) req.runner.params.assign(a);
        req.runner.params.validate();
    } else {
        if (experimentName.empty()) throw UsageError("run: EXPERIMENT or --setup FILE.json is required (see ehss-cli run --help)");
        session::resolveRunInputs(req.runner, experimentName, profileText, paramsFile, sets);
        req.backendUrl = "sim";
    }
    if (controller) req.runner.controller = *controller;
    if (supplies) req.runner.supplies = *supplies;
    req.suppliesChosen = supplies.has_value();
    if (url) req.backendUrl = *url;
    if (registerMap) req.rig.registerMapFile = *registerMap;
    if (replyTimeout_s) req.rig.replyTimeout_s = *replyTimeout_s;
    if (unitId) req.rig.unitId = *unitId;
    req.integrator = integ;
    req.speed = 1.0;  // a simulation runs batch, as fast as possible; a rig at 1x
    req.realtimePriority = req.lockMemory = realtime;  // the rig's loop thread only
    req.recordPath = recordPath;
    if (onRecordFailure) req.onRecordFailure = *onRecordFailure;
    if (twin) {
        req.runner.twin.enabled = true;
        if (!twinParams.empty()) {
            model::ParameterSet tp = req.runner.params;
            tp.loadFile(twinParams);
            tp.validate();
            req.runner.twin.params = tp;
        }
        if (!twinBaseline.empty()) {
            req.runner.twin.monitor = rig::loadTwinBaseline(twinBaseline);
            req.runner.twin.baseline = twinBaseline;
        } else if (url && !session::BackendUrl::namesSimulation(*url)) {
            std::cerr << "ehss-cli: shadow twin " << rig::kUncommissionedTwinNote << " (--twin-baseline FILE)\n";
        }
    }
    return runSession(req, json);
}

}  // namespace ehss::cli
