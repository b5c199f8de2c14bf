// ehss-cli twin-baseline RECORDING... --out BASELINE.json: the shadow twin's alarm thresholds
// from clean recordings (core/calibrate/TwinBaseline.h has the replay), for run --twin-baseline.

#include <cstdio>
#include <iostream>
#include <optional>

#include "Commands.h"
#include "calibrate/TwinBaseline.h"
#include "model/JsonFile.h"

namespace ehss::cli {

namespace {

constexpr const char* kHelp =
    "usage: ehss-cli twin-baseline RECORDING.mat|.csv [RECORDING2 ...] [--out BASELINE.json] "
    "[--json]\n"
    "         [--lane SUPPLY] [--twin-params FILE.json] [--factor F] [--window S] [--command-delay "
    "MS]\n"
    "  Replays clean recordings ('ehss-cli run --record', ehss-lab's rig recordings) through the\n"
    "  shadow twin and its residual monitor, as 'run --twin' drives them, and sets each signal's\n"
    "  alarm threshold (x, v, p1, p2, ps) to --factor (3, allowed [1, 100]) times the largest\n"
    "  moving RMS of its residual over the recordings, at least the monitor's floor. Counted: the\n"
    "  experiment rows from the monitor's settle time (0.5 s) after the twin's anchor; approach,\n"
    "  hold and tripped rows are replayed, not counted; a gap re-anchors the twin.\n"
    "  --lane SUPPLY        the lane of a recording with several (default: the only lane, else\n"
    "                       load_sensing); every recording must have it\n"
    "  --twin-params FILE   the twin's model (e.g. 'ehss-cli fit --out'), merged onto each\n"
    "                       recording's header parameters (default: those alone)\n"
    "  --window S           the moving RMS's time constant (default 0.25, allowed [0.01, 10] s);\n"
    "                       written to the file, the monitor of 'run --twin-baseline' uses it\n"
    "  --command-delay MS   measurement to command acting (default: one sample time for a rig\n"
    "                       recording, 0 for a simulated one; 0 or whole sample times up to 10 "
    "ms)\n"
    "  --out FILE           writes the baseline ('run --twin-baseline FILE'), replacing FILE\n"
    "  --json               prints the same object on stdout instead of the table\n"
    "  Exit 0 written, 2 bad input (a missing file, an unknown lane, a value out of range, a\n"
    "  recording without an experiment row), 1 a failed write.";

// One lane: a baseline is for one supply (fit's --lane takes a list).
model::SupplyKind parseLane(const std::string& text) {
    try {
        return model::parseSupplyKind(text);
    } catch (const std::exception&) {
        throw UsageError("--lane: unknown supply '" + model::quoteCapped(text) +
                         "' (allowed: fixed, vspc, load_sensing)");
    }
}

void printTable(const calibrate::TwinBaselineResult& r, const std::string& outFile) {
    std::printf(
        "twin baseline: %s lane, %zu recording%s, %zu rows counted, window %.4g s, factor %.4g\n",
        model::supplyName(r.supply), r.sources.size(), r.sources.size() == 1 ? "" : "s", r.rowsUsed,
        r.config.window_s, r.factor);
    std::printf("%-6s %22s %14s  %s\n", "signal", "largest moving RMS", "threshold", "unit");
    for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
        const bool floored = r.config.threshold[i] <= r.floor[i];
        std::printf(
            "%-6s %22.5g %14.5g  %s%s\n", rig::twinSignalName(static_cast<rig::TwinSignal>(i)),
            r.largest[i], r.config.threshold[i],
            std::string(calibrate::fitSignalUnit(static_cast<calibrate::FitSignal>(i))).c_str(),
            floored ? "  (floor)" : "");
    }
    if (!outFile.empty()) std::printf("written to %s\n", outFile.c_str());
}

}  // namespace

int runTwinBaseline(Args& args) {
    std::vector<std::string> files;
    std::optional<model::SupplyKind> lane;
    calibrate::TwinBaselineOptions o;
    std::string twinParamsFile, outFile;
    bool json = false;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::puts(kHelp);
            return 0;
        } else if (opt == "--lane") {
            lane = parseLane(args.value(opt));
        } else if (opt == "--twin-params") {
            twinParamsFile = args.value(opt);
        } else if (opt == "--factor") {
            o.factor = parseNumber(opt, args.value(opt), calibrate::kBaselineFactorMin,
                                   calibrate::kBaselineFactorMax, "");
        } else if (opt == "--window") {
            o.window_s = parseNumber(opt, args.value(opt), calibrate::kBaselineWindowMin_s,
                                     calibrate::kBaselineWindowMax_s, "s");
        } else if (opt == "--command-delay") {
            o.commandDelay_s = 1e-3 * parseNumber(opt, args.value(opt), 0.0,
                                                  1e3 * calibrate::kBaselineDelayMax_s, "ms");
        } else if (opt == "--out") {
            outFile = args.value(opt);
        } else if (opt == "--json") {
            json = true;
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("twin-baseline: unknown option '" + model::quoteCapped(opt) +
                             "' (see ehss-cli twin-baseline --help)");
        } else {
            files.push_back(opt);
        }
    }
    if (files.empty()) {
        throw UsageError(
            "twin-baseline: no recording given (ehss-cli twin-baseline RECORDING.mat --out "
            "BASELINE.json)");
    }
    if (!twinParamsFile.empty()) {
        o.twinParams = model::readJsonFile(twinParamsFile, "parameter file");
        model::ParameterSet check;  // the file's own errors name it, not each recording
        check.mergeJson(o.twinParams, twinParamsFile);
    }
    std::optional<AtomicOutFile> out;
    if (!outFile.empty()) out.emplace("--out", outFile);
    std::vector<calibrate::TwinBaselineRecording> recs;
    for (const auto& f : files) recs.push_back(calibrate::loadTwinBaselineRecording(f, lane));
    const calibrate::TwinBaselineResult r = calibrate::twinBaseline(recs, o);
    const nlohmann::json j = calibrate::twinBaselineResultJson(r);
    if (out) out->commit(j.dump(2) + '\n');
    if (json)
        std::cout << j.dump(2) << '\n';
    else
        printTable(r, outFile);
    return 0;
}

}  // namespace ehss::cli
