// ehss-cli fit RECORDING... --fit KEY[=LO:HI]...: the plant and supply parameters that make the
// model reproduce recordings (core/calibrate/Calibration.h has the formulation).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "Commands.h"
#include "calibrate/Calibration.h"
#include "model/JsonFile.h"

namespace ehss::cli {

namespace {

std::atomic<bool> gFitStop{false};
extern "C" void onFitSigint(int) { gFitStop.store(true); }

constexpr const char* kHelp =
    "usage: ehss-cli fit RECORDING.mat|.csv [RECORDING2 ...] --fit KEY[=LO:HI] [--fit KEY...]\n"
    "         [--lane SUPPLY] [--signals x,p1,p2,ps] [--weights x=1,p1=1,...] [--window S]\n"
    "         [--command-delay MS|fit[:LO:HI]]\n"
    "         [--method local|global] [--max-evals N] [--jobs N] [--params FILE] [--set KEY=VALUE]\n"
    "         [--start recording|nominal] [--validate RECORDING] [--json] [--out FITTED.json]\n"
    "  Estimates the --fit parameters (any continuous key of 'ehss-cli list'; bounds default to\n"
    "  nominal/3..nominal*3 within the parameter's range) so that the model, driven by the valve\n"
    "  and PRV commands the recordings hold, reproduces their measured signals: output error on\n"
    "  windows of --window s (0.5) re-initialised from the measured state, cost the mean of\n"
    "  weight * (residual / scale)^2 (scales 1 mm, 10 mm/s, 1 bar). Every recording shares one\n"
    "  parameter vector. The model is the first recording's parameter set, then --params and each\n"
    "  --set; --start nominal starts the fitted keys from their defaults instead. NLopt BOBYQA\n"
    "  (local) or CRS2 then BOBYQA (global); windows simulate in parallel on --jobs threads (all\n"
    "  cores), the result is the same for any --jobs. Prints each value with its 95 % interval,\n"
    "  flags parameters the data cannot determine, the cost and RMS residuals before and after;\n"
    "  warns (stderr, and \"warnings\" in --json) of trips, holds and ticks without rows in a\n"
    "  recording, naming the time span; tripped rows are left out of the fit.\n"
    "  --command-delay: from a row's measurement to its command acting on the plant (default: one\n"
    "  sample time on a hardware lane, 0 on a simulated one); 'fit' makes it a coordinate of the\n"
    "  fit (within LO..HI ms, default 0 to 4 sample times), reported with its interval: every\n"
    "  other interval then carries its uncertainty.\n"
    "  --validate recordings are only evaluated (cross-validation). --out writes the fitted values\n"
    "  as a parameter file (run --params, ehss-virtual-rig --params, the GUI). Ctrl-C stops with\n"
    "  the best point so far. Exit 0 converged, 1 not converged or stopped, 2 bad input.";

std::vector<model::SupplyKind> parseLanes(const std::string& text) {
    std::vector<model::SupplyKind> out;
    std::size_t pos = 0;
    for (;;) {
        const auto comma = text.find(',', pos);
        const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        try {
            out.push_back(model::parseSupplyKind(item));
        } catch (const std::exception&) {
            throw UsageError("--lane: unknown supply '" + model::quoteCapped(item) +
                             "' (allowed: fixed, vspc, load_sensing, comma-separated)");
        }
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    return out;
}

void parseWeights(const std::string& text, std::array<double, calibrate::kFitSignalCount>& w) {
    std::size_t pos = 0;
    for (;;) {
        const auto comma = text.find(',', pos);
        const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        const auto eq = item.find('=');
        if (eq == std::string::npos) throw UsageError("--weights: expected SIGNAL=W, got '" + model::quoteCapped(item) + "'");
        const auto sig = calibrate::parseFitSignals(item.substr(0, eq));
        w[static_cast<std::size_t>(sig[0])] = parseNumber("--weights " + item.substr(0, eq), item.substr(eq + 1), 0.0, 1e6, "");
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
}

std::string formatSi(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.5g", v);
    return b;
}

void printText(const calibrate::FitResult& r, const calibrate::FitOptions& o) {
    std::printf("fit: %s, %zu evaluations, %zu window simulations, %.2f s wall (%.2f s simulating on all threads)\n",
                r.algorithm.c_str(), r.evaluations, r.simulations, r.wall_s, r.simulation_s);
    std::printf("%-28s %12s %12s %27s  %s\n", "parameter", "start", "fitted", "95 % interval", "unit");
    for (const auto& p : r.parameters) {
        const std::string ci = "[" + formatSi(p.ci95Lo) + ", " + formatSi(p.ci95Hi) + "]";
        std::printf("%-28s %12s %12s %27s  %s%s%s\n", p.key.c_str(), formatSi(p.start).c_str(), formatSi(p.value).c_str(),
                    ci.c_str(), p.unit.c_str(), p.note.empty() ? "" : "  ", p.note.c_str());
    }
    {
        const auto& d = r.commandDelay;
        const std::string ci = "[" + formatSi(d.ci95Lo * 1e3) + ", " + formatSi(d.ci95Hi * 1e3) + "]";
        std::printf("%-28s %12s %12s %27s  %s%s%s\n", "command delay", formatSi(d.start * 1e3).c_str(),
                    formatSi(d.value * 1e3).c_str(), r.commandDelayFitted ? ci.c_str() : "(not fitted)", "ms",
                    d.note.empty() ? "" : "  ", d.note.c_str());
    }
    std::printf("cost %.6g -> %.6g (%s)\n", r.costBefore, r.costAfter, r.reason.c_str());
    auto rms = [&](const std::vector<calibrate::LaneResidual>& rs, const char* title) {
        for (const auto& lr : rs) {
            std::printf("%s %s [%s]:", title, lr.recording.c_str(), model::supplyName(lr.supply));
            for (const auto s : o.compared) {
                const auto i = static_cast<std::size_t>(s);
                std::printf("  %s %s -> %s %s", std::string(calibrate::fitSignalName(s)).c_str(),
                            formatSi(lr.before[i]).c_str(), formatSi(lr.after[i]).c_str(),
                            std::string(calibrate::fitSignalUnit(s)).c_str());
            }
            std::printf("\n");
        }
    };
    rms(r.residuals, "rms");
    rms(r.validation, "validation rms");
}

}  // namespace

int runFit(Args& args) {
    std::vector<std::string> files, validateFiles, fitKeys, sets;
    std::vector<model::SupplyKind> lanes;
    calibrate::FitOptions o;
    std::string paramsFile, outFile, start = "recording";
    bool json = false;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::puts(kHelp);
            return 0;
        } else if (opt == "--fit") {
            fitKeys.push_back(args.value(opt));
        } else if (opt == "--lane") {
            lanes = parseLanes(args.value(opt));
        } else if (opt == "--signals") {
            try {
                o.compared = calibrate::parseFitSignals(args.value(opt));
            } catch (const std::invalid_argument& e) {
                throw UsageError(e.what());
            }
        } else if (opt == "--weights") {
            try {
                parseWeights(args.value(opt), o.weights);
            } catch (const std::invalid_argument& e) {
                throw UsageError(e.what());
            }
        } else if (opt == "--window") {
            o.window_s = parseNumber(opt, args.value(opt), 0.01, 60.0, "s");
        } else if (opt == "--command-delay") {
            // MS, or fit[:LO:HI] (ms): a coordinate of the fit, from the automatic (or --command-delay MS given
            // before) value within LO..HI (default 0 to 4 sample times).
            const std::string v = args.value(opt);
            if (v == "fit" || v.rfind("fit:", 0) == 0) {
                o.fitCommandDelay = true;
                if (v.size() > 3) {
                    const std::string b = v.substr(4);
                    const auto colon = b.find(':');
                    if (colon == std::string::npos) {
                        throw UsageError("--command-delay = '" + model::quoteCapped(v) + "': expected fit or fit:LO:HI in ms");
                    }
                    o.commandDelayLo_s = 1e-3 * parseNumber(opt, b.substr(0, colon), 0.0, 100.0, "ms");
                    o.commandDelayHi_s = 1e-3 * parseNumber(opt, b.substr(colon + 1), 0.0, 100.0, "ms");
                }
            } else {
                o.commandDelay_s = 1e-3 * parseNumber(opt, v, 0.0, 10.0, "ms");
            }
        } else if (opt == "--method") {
            const std::string m = args.value(opt);
            if (m == "local") o.method = calibrate::FitMethod::Local;
            else if (m == "global") o.method = calibrate::FitMethod::Global;
            else throw UsageError("--method = '" + model::quoteCapped(m) + "': allowed local, global");
        } else if (opt == "--max-evals") {
            o.maxEvaluations = parseInt(opt, args.value(opt), 1, 1000000);
        } else if (opt == "--jobs") {
            o.jobs = parseInt(opt, args.value(opt), 1, 1024);
        } else if (opt == "--params") {
            paramsFile = args.value(opt);
        } else if (opt == "--set") {
            sets.push_back(args.value(opt));
        } else if (opt == "--start") {
            start = args.value(opt);
            if (start != "recording" && start != "nominal") {
                throw UsageError("--start = '" + model::quoteCapped(start) + "': allowed recording, nominal");
            }
        } else if (opt == "--validate") {
            validateFiles.push_back(args.value(opt));
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--out") {
            outFile = args.value(opt);
        } else if (parseIntegratorOption(opt, args, o.integrator)) {
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("fit: unknown option '" + model::quoteCapped(opt) + "' (see ehss-cli fit --help)");
        } else {
            files.push_back(opt);
        }
    }
    if (files.empty()) throw UsageError("fit: no recording given (ehss-cli fit RECORDING.mat --fit KEY ...)");
    std::optional<AtomicOutFile> out;  // opened now: a bad directory costs no fit
    if (!outFile.empty()) out.emplace("--out", outFile);
    std::vector<calibrate::FitRecording> recs, val;
    for (const auto& f : files) recs.push_back(calibrate::loadFitRecording(f, lanes, o.window_s));
    for (const auto& f : validateFiles) val.push_back(calibrate::loadFitRecording(f, lanes, o.window_s));
    calibrate::setFitModel(o, recs, fitKeys, paramsFile, sets, start == "nominal");

    const bool tty = isatty(STDERR_FILENO) != 0;
    auto progress = [&](const calibrate::FitProgress& p) {
        if (!tty) return;
        std::fprintf(stderr, "\r%-10s evaluation %5zu  cost %.6g  best %.6g   ", p.phase, p.evaluation, p.cost, p.bestCost);
    };
    struct sigaction sa {};
    sa.sa_handler = onFitSigint;
    sigemptyset(&sa.sa_mask);
    struct sigaction old {};
    sigaction(SIGINT, &sa, &old);
    calibrate::FitResult r;
    try {
        r = calibrate::fit(recs, o, &gFitStop, progress, val);
    } catch (...) {
        sigaction(SIGINT, &old, nullptr);
        throw;
    }
    sigaction(SIGINT, &old, nullptr);
    if (tty) std::fputc('\n', stderr);
    for (const auto& w : r.warnings) std::fprintf(stderr, "ehss-cli: fit: warning: %s\n", w.c_str());
    if (out) out->commit(calibrate::fittedParameterFile(r).dump(2) + '\n');
    if (json) std::cout << calibrate::fitResultJson(r, o, recs).dump(2) << '\n';
    else printText(r, o);
    if (!r.converged) {
        std::fprintf(stderr, "ehss-cli: fit: %s\n", r.reason.c_str());
        return 1;
    }
    return 0;
}

}  // namespace ehss::cli
