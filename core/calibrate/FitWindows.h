#pragma once
// The fit's windows (calibrate/Calibration.cpp, FitWindows.cpp; internal to the calibration):
// each recording lane cut into windows of about window_s, every window simulated from the
// measured state at its first row with the recorded commands, the model compared with the
// measurement at the rows after it.
#include <array>
#include <chrono>
#include <cstddef>
#include <vector>

#include "calibrate/Calibration.h"

namespace ehss::calibrate::detail {

// A window whose simulation fails (solver failure, a state that is not finite) costs this per
// compared value: far above any fit, finite so that the optimiser steps back.
inline constexpr double kFailedResidual = 1e4;

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One window: rows [begin, end] of a lane; the state at begin is measured, begin+1..end compared.
struct Window {
    std::size_t recording = 0, lane = 0, begin = 0, end = 0;
    std::size_t residualOffset = 0;  // into the residual vector: compared signals x rows
};

// The windows of every lane of the recordings (a tail shorter than 20 rows joins the window
// before it). Rows flagged kSampleTripped are left out: each run of rows between trips is cut
// on its own (a run shorter than 20 rows gives no window).
std::vector<Window> makeWindows(const std::vector<FitRecording>& recs, double window_s);

// What one window's simulation gives.
struct WindowOut {
    double cost = 0.0;                             // sum of weight * (residual / scale)^2, compared signals
    std::array<double, kFitSignalCount> sq{};      // sum of residual^2 (SI), every signal
    std::size_t rows = 0;
    bool failed = false;
    double seconds = 0.0;
};

// Simulates rows [w.begin, w.end] of the lane at params. residuals (may be null): the compared
// signals' normalised residuals, signal-major (for the Jacobian); trace (may be null): the model
// values of every signal at rows begin+1..end.
void simulateWindow(const FitLane& lane, const Window& w, const model::ParameterSet& params, double ts,
                    const FitOptions& o, WindowOut& out, double* residuals,
                    std::array<std::vector<double>, kFitSignalCount>* trace);

}  // namespace ehss::calibrate::detail
