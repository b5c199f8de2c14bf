#include "calibrate/TwinBaseline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiment/Sample.h"
#include "model/JsonFile.h"
#include "rig/TwinWatch.h"

namespace ehss::calibrate {

namespace {

static_assert(kFitSignalCount == rig::kTwinSignals,
              "FitSignal and TwinSignal are both x, v, p1, p2, ps");

// loadFitRecording's shortest recording is two fit windows; the baseline has its own test (a
// counted row), so the window it is given is below any sample time: two rows at least.
constexpr double kAnyLength_s = 1e-9;
constexpr std::uint32_t kNotCounted = experiment::kSampleNotExperiment | experiment::kSampleTripped;

std::string lanesText(const std::vector<model::SupplyKind>& lanes) {
    std::string s;
    for (const auto k : lanes) s += std::string(s.empty() ? "" : ", ") + model::supplyName(k);
    return s;
}

std::string ms(double s) { return model::formatValue(1e3 * s) + " ms"; }

// The command delay of a recording in whole sample times (see TwinBaselineOptions).
int delaySamples(const TwinBaselineOptions& o, const FitRecording& rec) {
    const double ts = rec.info.sampleTime_s;
    if (std::isnan(o.commandDelay_s)) return rec.lanes[0].hardware ? 1 : 0;
    const double n = std::round(o.commandDelay_s / ts);
    if (std::abs(n * ts - o.commandDelay_s) > 1e-6 * ts) {
        throw std::invalid_argument("--command-delay = " + ms(o.commandDelay_s) +
                                    " is not a whole number of " + rec.path + "'s sample time of " +
                                    ms(ts) + "; allowed 0, " + ms(ts) + ", " + ms(2 * ts) +
                                    ", ... up to " + ms(kBaselineDelayMax_s));
    }
    return static_cast<int>(n);
}

void checkOptions(const TwinBaselineOptions& o) {
    if (!(o.factor >= kBaselineFactorMin && o.factor <= kBaselineFactorMax)) {
        throw std::invalid_argument(
            "--factor = " + model::formatValue(o.factor) + " is out of range; allowed [" +
            model::formatValue(kBaselineFactorMin) + ", " + model::formatValue(kBaselineFactorMax) +
            "] (a factor below 1 puts a threshold under the clean run's own level)");
    }
    if (!(o.window_s >= kBaselineWindowMin_s && o.window_s <= kBaselineWindowMax_s)) {
        throw std::invalid_argument("--window = " + model::formatValue(o.window_s) +
                                    " s is out of range; allowed [" +
                                    model::formatValue(kBaselineWindowMin_s) + ", " +
                                    model::formatValue(kBaselineWindowMax_s) + "] s");
    }
    if (!std::isnan(o.commandDelay_s) &&
        !(o.commandDelay_s >= 0.0 && o.commandDelay_s <= kBaselineDelayMax_s)) {
        throw std::invalid_argument("--command-delay = " + ms(o.commandDelay_s) +
                                    " is out of range; allowed [0, " + ms(kBaselineDelayMax_s) +
                                    "]");
    }
}

// Replays one recording; raises result.largest where this recording goes higher.
TwinBaselineSource replay(const TwinBaselineRecording& in, std::size_t index,
                          const TwinBaselineOptions& o, const rig::MonitorConfig& mc,
                          TwinBaselineResult& result) {
    const FitRecording& rec = in.recording;
    const FitLane& lane = rec.lanes[0];
    const double ts = rec.info.sampleTime_s;
    TwinBaselineSource src;
    src.path = rec.path;
    src.backend = rec.backend;
    src.rows = lane.t.size();
    const int delay = delaySamples(o, rec);
    src.commandDelay_s = delay * ts;

    rig::TwinConfig tc;
    tc.params = rec.info.params;
    if (!o.twinParams.is_null()) tc.params.mergeJson(o.twinParams, "--twin-params");
    tc.params.set("control.sample_time", ts);
    tc.supply = lane.supply;
    tc.hardware = delay >= 1;  // ShadowTwin's own one-sample delay
    rig::TwinWatch watch(tc, mc);
    const auto lag =
        static_cast<std::size_t>(std::max(0, delay - 1));  // rows on top of the twin's own

    for (std::size_t k = 0; k < src.rows; ++k) {
        const model::Measurement y{lane.t[k],           lane.measured[0][k], lane.measured[1][k],
                                   lane.measured[2][k], lane.measured[3][k], lane.measured[4][k]};
        if (k == 0) {
            watch.anchor(y);
        } else {
            // The live rule (rig::TwinWatch): a recording's rows are at their measurement times.
            watch.observe(y);
            watch.judge(lane.t[k], lane.t[k], (in.flags[k] & kNotCounted) == 0);
            if (watch.counted()) {
                ++src.rowsUsed;
                const auto& rms = watch.monitor().movingRms();
                for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
                    if (rms[i] > result.largest[i]) {
                        result.largest[i] = rms[i];
                        result.largestSource[i] = index;
                        result.largestAt_s[i] = lane.t[k];
                    }
                }
            }
        }
        if (k >= lag) {
            const std::size_t c = k - lag;
            watch.command({lane.valve_V[c], lane.prv_V[c], true});
        }
    }
    if (src.rowsUsed == 0) {
        std::size_t flagged = 0;
        for (const auto f : in.flags) flagged += (f & kNotCounted) != 0 ? 1 : 0;
        throw std::invalid_argument(
            rec.path + ": no experiment row " + model::formatValue(mc.settle_s) +
            " s or more after the twin's anchor (" + std::to_string(src.rows) + " rows, " +
            std::to_string(flagged) +
            " of them approach, hold or tripped); a baseline needs a clean experiment run");
    }
    return src;
}

}  // namespace

TwinBaselineRecording loadTwinBaselineRecording(const std::string& path,
                                                std::optional<model::SupplyKind> lane) {
    TwinBaselineRecording out;
    std::vector<model::SupplyKind> want;
    if (lane) want.push_back(*lane);
    out.recording = loadFitRecording(path, want, kAnyLength_s);
    auto& lanes = out.recording.lanes;
    if (lanes.size() > 1) {
        const auto ls = std::find_if(lanes.begin(), lanes.end(), [](const FitLane& l) {
            return l.supply == model::SupplyKind::LoadSensing;
        });
        if (ls == lanes.end()) {
            throw std::invalid_argument(path + ": has several lanes (" +
                                        lanesText(out.recording.info.supplies) +
                                        ") and no load_sensing one; choose one with --lane");
        }
        FitLane keep = std::move(*ls);
        lanes.clear();
        lanes.push_back(std::move(keep));
    }
    out.flags = lanes[0].flags;
    return out;
}

TwinBaselineResult twinBaseline(const std::vector<TwinBaselineRecording>& recordings,
                                const TwinBaselineOptions& o) {
    if (recordings.empty()) throw std::invalid_argument("twin baseline: no recording given");
    checkOptions(o);
    TwinBaselineResult result;
    result.factor = o.factor;
    result.supply = recordings[0].recording.lanes.at(0).supply;
    for (const auto& r : recordings) {
        const auto& rec = r.recording;
        if (rec.lanes.size() != 1 || r.flags.size() != rec.lanes[0].t.size()) {
            throw std::invalid_argument(
                rec.path + ": not read for a twin baseline (one lane and its row flags)");
        }
        if (rec.lanes[0].supply != result.supply) {
            throw std::invalid_argument(
                rec.path + ": its lane is '" + model::supplyName(rec.lanes[0].supply) + "', " +
                recordings[0].recording.path + "'s '" + model::supplyName(result.supply) +
                "'; one baseline is for one supply (choose it with --lane)");
        }
    }
    rig::MonitorConfig mc;
    mc.window_s = o.window_s;
    for (std::size_t i = 0; i < recordings.size(); ++i) {
        result.sources.push_back(replay(recordings[i], i, o, mc, result));
        result.rowsUsed += result.sources.back().rowsUsed;
    }
    result.floor = rig::baselineThresholds({}, 1.0);  // the floor: nothing above it
    result.config = mc;
    result.config.threshold = rig::baselineThresholds(result.largest, o.factor);
    return result;
}

nlohmann::json twinBaselineResultJson(const TwinBaselineResult& r) {
    nlohmann::json j = rig::twinBaselineJson(r.config);
    j["factor"] = r.factor;
    j["lane"] = model::supplyName(r.supply);
    j["settle_s"] = r.config.settle_s;
    j["rows_used"] = r.rowsUsed;
    for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
        const std::string name = rig::twinSignalName(static_cast<rig::TwinSignal>(i));
        j["largest_moving_rms"][name] = r.largest[i];
        j["largest_at"][name] = {{"source", r.largestSource[i]}, {"t_s", r.largestAt_s[i]}};
        j["floors"][name] = r.floor[i];
        j["units"][name] = std::string(fitSignalUnit(static_cast<FitSignal>(i)));
    }
    j["sources"] = nlohmann::json::array();
    for (const auto& s : r.sources) {
        j["sources"].push_back({{"path", s.path},
                                {"backend", s.backend},
                                {"rows", s.rows},
                                {"rows_used", s.rowsUsed},
                                {"command_delay_s", s.commandDelay_s}});
    }
    return j;
}

}  // namespace ehss::calibrate
