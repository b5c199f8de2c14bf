#pragma once
// The shadow twin's alarm thresholds from clean recordings (ehss-cli twin-baseline, later the
// GUI and the Python package): the recordings are replayed through the twin and its residual
// monitor, and each signal's threshold is a factor over the largest moving RMS the clean runs
// reached (rig::baselineThresholds, with its floor).
//
// Replay, per recording lane, as experiment::ExperimentRunner drives the twin: at each row the
// twin observes the measured x, v, p1, p2, ps (rig::ShadowTwin::observe), the monitor takes the
// residuals (rig::ResidualMonitor::update), then the twin is handed the commands the row says
// were written (ShadowTwin::command). The command delay is ShadowTwin's own: a hardware lane's
// commands act from the next read (TwinConfig::hardware = true), a simulated lane's at once; a
// delay of n > 1 sample times hands the twin each command n - 1 rows late on top of that.
//
// Counted rows: the rule of the live monitor, in one place (rig::TwinWatch): experiment rows
// that did not trip, with a residual, once the twin has settled (the monitor's settle time of
// valid rows after its anchor). Approach, hold and tripped rows are replayed (the twin runs
// through them as it does live) but not judged; an irregular interval has no residual, and a gap
// of more than 20 sample times re-anchors the twin (the settle time applies again), as live.
//
// Files are read by calibrate::loadFitRecording (signals, commands, row flags, the checks a
// fit makes), once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/Calibration.h"
#include "rig/ResidualMonitor.h"

namespace ehss::calibrate {

// A recording as the baseline reads it: one lane (FitRecording::lanes has exactly one) and the
// sample flags of its rows (approach, hold, tripped).
struct TwinBaselineRecording {
    FitRecording recording;
    std::vector<std::uint32_t> flags;  // per row of recording.lanes[0]
};

// Reads one lane of a recording (CSV or MAT): lane if given, else the recording's only lane, else
// its load_sensing lane. Throws std::invalid_argument naming the file: missing or bad file, no
// such lane, several lanes and none of them load_sensing (asks for --lane), or what
// loadFitRecording refuses.
TwinBaselineRecording loadTwinBaselineRecording(
    const std::string& path, std::optional<model::SupplyKind> lane = std::nullopt);

struct TwinBaselineOptions {
    double factor = 3.0;  // threshold = factor * largest moving RMS (at least the floor)
    double window_s = rig::MonitorConfig{}.window_s;  // the monitor's moving-RMS time constant
    // Measurement to command acting (s): NaN automatic (one sample time on a hardware lane, 0 on
    // a simulated one), else 0 or a whole number of sample times.
    double commandDelay_s = std::numeric_limits<double>::quiet_NaN();
    // The twin's model: merged onto each recording's header parameters (as run --twin-params
    // merges onto the run's); null: the header parameters alone.
    nlohmann::json twinParams;
};
// Allowed ranges, also for the CLI's messages.
inline constexpr double kBaselineFactorMin = 1.0,
                        kBaselineFactorMax = 100.0;  // < 1 alarms on the clean run
inline constexpr double kBaselineWindowMin_s = 0.01, kBaselineWindowMax_s = 10.0;
inline constexpr double kBaselineDelayMax_s = 0.01;

struct TwinBaselineSource {
    std::string path, backend;
    std::size_t rows = 0, rowsUsed = 0;
    double commandDelay_s = 0.0;
};

struct TwinBaselineResult {
    rig::MonitorConfig config;  // window_s and the thresholds; the rest the monitor's defaults
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    double factor = 3.0;
    std::array<double, rig::kTwinSignals> largest{};  // largest moving RMS per signal (SI)
    std::array<double, rig::kTwinSignals> floor{};    // baselineThresholds' floor
    // Where each largest value was reached: index into sources, experiment time (s).
    std::array<std::size_t, rig::kTwinSignals> largestSource{};
    std::array<double, rig::kTwinSignals> largestAt_s{};
    std::vector<TwinBaselineSource> sources;
    std::size_t rowsUsed = 0;
};

// Replays the recordings (one supply for all of them) and sets the thresholds. Throws
// std::invalid_argument naming the option, value, unit and range (factor, window, command
// delay), or the file: recordings of different supplies, a recording without a counted row
// (no experiment row after the settle time), twin parameters the model refuses.
TwinBaselineResult twinBaseline(const std::vector<TwinBaselineRecording>& recordings,
                                const TwinBaselineOptions& options = {});

// rig::twinBaselineJson(result.config) (what rig::loadTwinBaseline reads) plus what it was
// made from: factor, floors, largest moving RMS and where, units, lane, sources, rows used.
nlohmann::json twinBaselineResultJson(const TwinBaselineResult& result);

}  // namespace ehss::calibrate
