// The fit's inputs: the signal table, the --signals and --fit forms, reading a recording for a
// fit, the command delay of a lane, and the model the fit starts from (calibrate/Calibration.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "calibrate/Calibration.h"
#include "experiment/Sample.h"
#include "model/JsonFile.h"
#include "model/Number.h"

namespace ehss::calibrate {

namespace {

struct SignalInfo {
    std::string_view name, column, unit;
    double scale;
};
constexpr std::array<SignalInfo, kFitSignalCount> kInfo{{
    {"x", "x_m", "m", 1e-3},
    {"v", "v_m_s", "m/s", 1e-2},
    {"p1", "p1_Pa", "Pa", 1e5},
    {"p2", "p2_Pa", "Pa", 1e5},
    {"ps", "ps_Pa", "Pa", 1e5},
}};

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::string_view fitSignalName(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].name; }
std::string_view fitSignalColumn(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].column; }
std::string_view fitSignalUnit(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].unit; }
double fitSignalScale(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].scale; }

std::vector<FitSignal> parseFitSignals(std::string_view list) {
    std::vector<FitSignal> out;
    std::size_t pos = 0;
    while (pos <= list.size()) {
        const auto comma = list.find(',', pos);
        const std::string_view item = list.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
        bool found = false;
        for (std::size_t s = 0; s < kFitSignalCount; ++s) {
            if (item == kInfo[s].name) {
                const auto sig = static_cast<FitSignal>(s);
                if (std::find(out.begin(), out.end(), sig) != out.end()) {
                    throw std::invalid_argument("--signals: '" + std::string(item) + "' is listed twice");
                }
                out.push_back(sig);
                found = true;
            }
        }
        if (!found) {
            throw std::invalid_argument("--signals: unknown signal '" + model::quoteCapped(item) +
                                        "' (allowed: x, v, p1, p2, ps, comma-separated)");
        }
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    return out;
}

void checkFitParameter(FitParameter& p) {
    const auto& spec = model::ParameterRegistry::instance().spec(p.key);  // throws for an unknown key
    if (spec.integer || !spec.choices.empty()) {
        throw std::invalid_argument("--fit " + p.key + ": a switch or count (" + spec.rangeText() +
                                    ") cannot be fitted; only continuous parameters can");
    }
    auto inRange = [&](double v, const char* which) {
        if (!std::isfinite(v) || v < spec.min || v > spec.max) {
            throw std::invalid_argument("--fit " + p.key + ": " + which + " bound " + model::formatValue(v) + " " +
                                        spec.unit + " is outside the parameter's range " + spec.rangeText());
        }
    };
    inRange(p.lo, "lower");
    inRange(p.hi, "upper");
    if (!(p.lo < p.hi)) {
        throw std::invalid_argument("--fit " + p.key + ": lower bound " + model::formatValue(p.lo) + " " + spec.unit +
                                    " must be below the upper bound " + model::formatValue(p.hi) + " " + spec.unit);
    }
    p.logScale = p.lo > 0.0 && p.hi / p.lo > 100.0;
}

FitParameter parseFitParameter(std::string_view text, const model::ParameterSet& nominal) {
    FitParameter p;
    const auto eq = text.find('=');
    p.key = std::string(text.substr(0, eq));
    const auto& spec = model::ParameterRegistry::instance().spec(p.key);
    if (eq == std::string_view::npos) {
        const double v = nominal.get(p.key);
        if (v > 0.0) {
            p.lo = std::max(spec.min, v / 3.0);
            p.hi = std::min(spec.max, v * 3.0);
        } else if (v < 0.0) {
            p.lo = std::max(spec.min, v * 3.0);
            p.hi = std::min(spec.max, v / 3.0);
        } else {
            p.lo = spec.min;
            p.hi = spec.max;
        }
    } else {
        const std::string_view bounds = text.substr(eq + 1);
        const auto colon = bounds.find(':');
        if (colon == std::string_view::npos) {
            throw std::invalid_argument("--fit " + p.key + "=" + model::quoteCapped(bounds) +
                                        ": expected LO:HI in " + spec.unit + " (range " + spec.rangeText() + ")");
        }
        p.lo = model::parseNumber(bounds.substr(0, colon), "--fit " + p.key + " lower bound", spec.unit);
        p.hi = model::parseNumber(bounds.substr(colon + 1), "--fit " + p.key + " upper bound", spec.unit);
    }
    checkFitParameter(p);
    return p;
}

FitRecording loadFitRecording(const std::string& path, const std::vector<model::SupplyKind>& lanes, double window_s) {
    FitRecording rec;
    rec.path = path;
    std::vector<FitLane> all;  // every lane of the recording, in its order
    std::vector<double> rowTime;  // experiment time t_s of each row
    std::vector<std::uint32_t> rowFlags;  // the OR of each row's lane flags
    double firstExperiment = kInf, lastExperiment = -kInf;
    const io::RecordingReader r = io::readRecordingSamples(path, [&](std::span<const experiment::Sample> samples) {
        if (all.empty()) all.resize(samples.size());
        rowTime.push_back(samples[0].t_s);
        std::uint32_t flags = 0;
        for (const auto& s : samples) flags |= s.flags;
        rowFlags.push_back(flags);
        if ((samples[0].flags & experiment::kSampleNotExperiment) == 0) {
            firstExperiment = std::min(firstExperiment, samples[0].t_s);
            lastExperiment = std::max(lastExperiment, samples[0].t_s);
        }
        for (std::size_t i = 0; i < samples.size(); ++i) {
            FitLane& l = all[i];
            const auto& s = samples[i];
            const std::array<double, kFitSignalCount> v{s.x_m, s.v_m_s, s.p1_Pa, s.p2_Pa, s.ps_Pa};
            for (std::size_t k = 0; k < kFitSignalCount; ++k) l.measured[k].push_back(v[k]);
            l.valve_V.push_back(s.u_V);
            l.prv_V.push_back(s.urv_V);
            l.flags.push_back(s.flags);
        }
    });
    rec.info = r.info;
    if (r.header.contains("run") && r.header["run"].is_object()) {
        const auto& run = r.header["run"];
        if (run.contains("backend") && run["backend"].is_string()) rec.backend = run["backend"].get<std::string>();
    }
    // ehss-cli's rig recordings name the rig in their profile ("hardware modbus://HOST:PORT").
    if (rec.backend.empty() && r.info.profile.rfind("hardware ", 0) == 0) rec.backend = r.info.profile.substr(9);
    const auto& sup = r.info.supplies;
    for (const auto want : lanes) {
        if (std::find(sup.begin(), sup.end(), want) == sup.end()) {
            std::string have;
            for (const auto k : sup) have += std::string(have.empty() ? "" : ", ") + model::supplyName(k);
            throw std::invalid_argument(path + ": has no '" + model::supplyName(want) + "' lane (its lanes: " + have + ")");
        }
    }
    all.resize(sup.size());
    // The model's time: the experiment time where it advances, one sample time per row where it
    // stands (the hold at the end); rows a rig run skipped stay a gap the model integrates over.
    const double ts = r.info.sampleTime_s;
    std::vector<double> times(rowTime.size());
    for (std::size_t k = 0; k < rowTime.size(); ++k) {
        times[k] = k == 0 || rowTime[k] > times[k - 1] + 0.5 * ts ? rowTime[k] : times[k - 1] + ts;
    }
    for (std::size_t i = 0; i < sup.size(); ++i) {
        if (!lanes.empty() && std::find(lanes.begin(), lanes.end(), sup[i]) == lanes.end()) continue;
        FitLane l = std::move(all[i]);
        l.supply = sup[i];
        l.hardware = !rec.backend.empty() && rec.backend != "sim";
        l.t = times;
        rec.lanes.push_back(std::move(l));
    }
    rec.complete = r.complete;
    io::RecordingScan scan(ts);
    for (std::size_t k = 0; k < rowTime.size(); ++k) scan.addRow(rowTime[k], rowFlags[k]);
    rec.summary = scan.finish(r.complete);
    const std::size_t rows = rec.lanes.empty() ? 0 : rec.lanes[0].t.size();
    rec.duration_s = rows ? rec.lanes[0].t.back() - rec.lanes[0].t.front() + ts : 0.0;
    const auto windowRows = 2 * static_cast<std::size_t>(std::max(1.0, std::round(window_s / ts)));
    if (rows < windowRows) {
        throw std::invalid_argument(path + ": " + std::to_string(rows) + " rows (" + model::formatValue(rec.duration_s) +
                                    " s) are fewer than two fit windows of " + model::formatValue(window_s) + " s");
    }
    for (const auto& l : rec.lanes) {
        const auto kept = static_cast<std::size_t>(std::count_if(
            l.flags.begin(), l.flags.end(), [](std::uint32_t f) { return (f & experiment::kSampleTripped) == 0; }));
        if (kept < windowRows) {
            throw std::invalid_argument(path + ": lane '" + model::supplyName(l.supply) + "' has " + std::to_string(kept) +
                                        " of its " + std::to_string(rows) + " rows outside a trip, fewer than two fit " +
                                        "windows of " + model::formatValue(window_s) +
                                        " s (tripped rows are left out of a fit)");
        }
    }
    // A complete recording whose experiment rows do not add up to the length its header claims
    // is not the run it says it is (cut, concatenated or edited), unless its run ended in a trip
    // (the supervisor stopped it: shorter, its last rows tripped).
    const double claimed = rec.info.experimentDuration_s;
    // The experiment's span (dropped rows of a rig run leave it whole).
    const double held = lastExperiment >= firstExperiment ? lastExperiment - firstExperiment + ts : 0.0;
    rec.experiment_s = held;
    const bool endsTripped = !rec.summary.tripped.empty() &&
                             rec.summary.tripped.back().firstRow + rec.summary.tripped.back().rows == rec.summary.rows;
    // A rig's rows carry the times their samples were taken, which precede their ticks by a
    // period, or by a stall of the client between request and reply (bounded by the reply
    // timeout, at most 1 s): the span may come up short by that much.
    const bool hardware = std::any_of(rec.lanes.begin(), rec.lanes.end(), [](const auto& l) { return l.hardware; });
    const double slack = 2.0 * ts + (hardware ? 1.0 : 0.0);
    if (rec.complete && claimed > 0.0 && std::abs(held - claimed) > slack + 1e-9 && !(endsTripped && held < claimed)) {
        throw std::invalid_argument(path + ": its experiment rows last " + model::formatValue(held) +
                                    " s, but its header claims an experiment of " + model::formatValue(claimed) +
                                    " s (experiment_duration_s)");
    }
    for (const auto& l : rec.lanes) {
        for (std::size_t k = 0; k < kFitSignalCount; ++k) {
            const auto& v = l.measured[k];
            if (std::any_of(v.begin(), v.end(), [](double d) { return !std::isfinite(d); })) {
                throw std::invalid_argument(path + ": lane '" + model::supplyName(l.supply) + "' signal '" +
                                            std::string(kInfo[k].column) + "' has values that are not finite; a fit needs " +
                                            "x, v, p1, p2, ps, u_V and u_rv_V on every row");
            }
        }
    }
    return rec;
}

namespace {

// Seconds to the millisecond (a rig's rows carry the time of a late reply).
std::string secondsText(double s) { return model::formatValue(std::round(s * 1e3) / 1e3); }

// "at t = 1.2 s for 0.35 s (350 rows)", the first three spans, then how many more and their total.
std::string spansText(const std::vector<io::RecordingSpan>& spans, const char* what, const char* one, const char* many) {
    std::string text;
    double total = 0.0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
        total += spans[i].duration_s;
        if (i < 3) {
            text += std::string(i ? "; " : "") + what + " t = " + secondsText(spans[i].t_s) + " s for " +
                    secondsText(spans[i].duration_s) + " s (" + std::to_string(spans[i].rows) + " " + (spans[i].rows == 1 ? one : many) + ")";
        }
    }
    if (spans.size() > 3) {
        text += "; and " + std::to_string(spans.size() - 3) + " more, " + secondsText(total) + " s in all";
    }
    return text;
}

}  // namespace

std::vector<std::string> fitWarnings(const FitRecording& rec) {
    std::vector<std::string> out;
    const io::RecordingSummary& s = rec.summary;
    if (!s.tripped.empty()) {
        out.push_back(rec.path + ": tripped " + spansText(s.tripped, "at", "row", "rows") +
                      ": those rows are left out of the fit (the supervisor's safe output, not the plant under control)");
    }
    if (!s.gaps.empty()) {
        out.push_back(rec.path + ": no rows " + spansText(s.gaps, "after", "tick missing", "ticks missing") +
                      " (a communication fault or skipped ticks): kept, the model integrates over it with the last "
                      "recorded command");
    }
    if (!s.held.empty()) {
        out.push_back(rec.path + ": paused (hold) " + spansText(s.held, "at", "row", "rows") +
                      ": kept in the fit (the commands written while holding are recorded)");
    }
    const double claimed = rec.info.experimentDuration_s;
    if (!s.tripped.empty() && claimed > 0.0 && rec.experiment_s < claimed - 2.0 * rec.info.sampleTime_s - 1e-9) {
        out.push_back(rec.path + ": the run ended in its trip after " + secondsText(rec.experiment_s) + " s of its " +
                      model::formatValue(claimed) + " s experiment: the rows before the trip are fitted");
    }
    if (!rec.complete) out.push_back(rec.path + ": the recording is cut short (no end marker): its rows up to the cut are fitted");
    return out;
}

// The delay from a row's measurement to its command acting on the plant. Automatic (NaN): one
// sample time on a hardware lane, whose Modbus cycle sends a tick's command with the next tick's
// read (function 23, ModbusBackend::cycle), none on a simulated lane.
double fitCommandDelay(const FitOptions& o, const FitLane& lane, double ts) {
    if (std::isnan(o.commandDelay_s)) return lane.hardware ? ts : 0.0;
    return o.commandDelay_s;
}

void setFitModel(FitOptions& options, const std::vector<FitRecording>& recordings,
                 const std::vector<std::string>& fitKeys, const std::string& paramsFile,
                 const std::vector<std::string>& sets, bool startNominal) {
    if (recordings.empty()) throw std::invalid_argument("fit: no recording given");
    model::ParameterSet base = recordings.front().info.params;
    if (!paramsFile.empty()) base.loadFile(paramsFile);
    for (const auto& s : sets) base.assign(s);
    const model::ParameterSet nominal;
    std::vector<FitParameter> parameters;
    for (const auto& k : fitKeys) {
        parameters.push_back(parseFitParameter(k, startNominal ? nominal : base));
        if (startNominal) base.set(parameters.back().key, nominal.get(parameters.back().key));
    }
    base.validate();
    options.base = std::move(base);
    options.parameters = std::move(parameters);
}
}  // namespace ehss::calibrate
