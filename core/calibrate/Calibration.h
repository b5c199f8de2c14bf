#pragma once
// Rig calibration: the plant and supply parameters that make the model reproduce a recording
// (ehss-cli fit, the GUI's Calibrate dialog, later the Python package).
//
// Formulation: output error on short windows re-initialised from the measured state.
// Replaying the recorded commands open loop over a whole run drifts in position (the cylinder
// integrates flow), and a closed-loop re-run would fit the controller as much as the plant.
// So each recording lane is cut into windows of FitOptions::window_s (0.5 s): a window starts
// from the measured x, v, p1, p2 and ps (the supply's other states at rest at that ps, the spool
// at the command), the model (the same HydraulicSystem, supply model, valve command chain and
// integrator as the simulated backend) is driven tick by tick by the valve and PRV commands the
// recording says were written, and its x, v, p1, p2, ps after each tick are compared with the
// measured ones. Drift cannot build up for longer than a window; every parameter (mechanics,
// hydraulics, supply) acts through the same simulation. Rows flagged tripped (the safety
// supervisor's safe output, often after a fault of the rig or its sensors) are left out: no
// window starts on or spans one, the windows restart at the first row after the trip. Holds
// and ticks without rows stay in (fitWarnings says so).
//
// Cost: the mean over every compared value of weight * ((model - measured) / scale)^2, scales
// 1 mm, 10 mm/s and 1 bar. Windows are independent simulations: they run in parallel on
// FitOptions::jobs threads, each writes its own slot, and the sum is taken in window order, so
// the result does not depend on the number of jobs.
//
// Optimiser: NLopt, bounded and derivative free, in coordinates scaled to [0, 1] over the bounds
// (logarithmic where the bounds span more than a factor of 100): BOBYQA for Method::Local;
// for Method::Global, CRS2 with local mutation over the whole box, then BOBYQA from its best.
//
// Confidence: the Jacobian J of the normalised residuals r at the optimum (forward differences).
// Two covariance estimates, the larger variance of the two taken per parameter: s^2 (J^T J)^-1
// with s^2 = SSR / (N - P) inflated by (1 + rho) / (1 - rho) for the lag-1 autocorrelation rho
// of the residuals (1 kHz residuals are far from independent), and the clustered sandwich
// (J^T J)^-1 (sum over clusters c of J_c^T r_c r_c^T J_c) (J^T J)^-1 C / (C - P), clusters being
// the windows of 2 s of one lane, which holds for any correlation inside a cluster (a rig's
// timing jitter and drift), scaled so that the interval uses Student's t with C - P degrees of
// freedom; 95 % interval = value +- 1.96 sigma with that sigma. A parameter whose Jacobian column is flat (the data do not
// change with it) or whose interval is wider than its bounds is reported as not identifiable.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/Recording.h"
#include "model/Parameters.h"
#include "sim/Integrator.h"

namespace ehss::calibrate {

enum class FitSignal : int { Position, Velocity, P1, P2, Ps };
inline constexpr std::size_t kFitSignalCount = 5;
// "x", "v", "p1", "p2", "ps"; the recording column ("x_m", ...); SI unit; residual scale.
std::string_view fitSignalName(FitSignal s);
std::string_view fitSignalColumn(FitSignal s);
std::string_view fitSignalUnit(FitSignal s);
double fitSignalScale(FitSignal s);
// "x,p1,p2,ps" -> signals; throws std::invalid_argument naming the unknown one.
std::vector<FitSignal> parseFitSignals(std::string_view list);

// A parameter to estimate with its bounds (SI, within the parameter's range).
struct FitParameter {
    std::string key;
    double lo = 0.0, hi = 0.0;
    bool logScale = false;  // set by parseFitParameter/checkFitParameter: bounds > 0 spanning > 100x
};
// "KEY" (bounds: nominal / 3 .. nominal * 3 within the parameter's range; the range where the
// nominal is 0) or "KEY=LO:HI". Throws std::invalid_argument naming the key, value, unit and
// range: unknown key, a choice parameter, bounds outside the range, LO >= HI.
FitParameter parseFitParameter(std::string_view text, const model::ParameterSet& nominal);
void checkFitParameter(FitParameter& p);

// One recording as a fit reads it: the compared signals and the commands, per lane.
struct FitLane {
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    bool hardware = false;  // from a hardware backend (the header's run.backend)
    std::vector<double> t;  // backend time of each row: row index * sample time
    std::array<std::vector<double>, kFitSignalCount> measured;
    std::vector<double> valve_V, prv_V;
    std::vector<std::uint32_t> flags;  // each row's sample flags (approach, hold, tripped, twin)
};
struct FitRecording {
    std::string path;
    io::RecordingInfo info;
    std::string backend;  // "sim" or the rig's URL (header run.backend), "" if not recorded
    double duration_s = 0.0;
    double experiment_s = 0.0;  // the span of its experiment rows (shorter than claimed: ended in a trip)
    bool complete = true;
    std::vector<FitLane> lanes;
    io::RecordingSummary summary;  // its trips, holds and gaps (all lanes)
};
// Reads a recording (CSV or MAT). lanes: the supplies to keep (empty: every lane); a lane the
// recording does not have, a recording shorter than 2 windows (not counting a lane's tripped
// rows, which the fit leaves out) or whose rows do not match the duration its header claims
// (shorter is accepted where the run ended in a trip), or without the columns a fit needs,
// throws std::invalid_argument naming the file.
FitRecording loadFitRecording(const std::string& path, const std::vector<model::SupplyKind>& lanes = {},
                              double window_s = 0.5);

// What a fit of this recording should be told: each trip (its rows are left out of the fit:
// the supervisor's safe output, not the plant under control), each run of ticks without rows
// (a communication fault or skipped ticks: the model integrates over it with the last recorded
// command) and each hold (kept: the commands written while paused are recorded), naming the
// file and the time span. Empty for a clean recording.
std::vector<std::string> fitWarnings(const FitRecording& recording);

enum class FitMethod { Local, Global };

struct FitOptions {
    std::vector<FitParameter> parameters;
    // The signals the cost compares (--signals; not named "signals": a Qt keyword).
    std::vector<FitSignal> compared{FitSignal::Position, FitSignal::P1, FitSignal::P2, FitSignal::Ps};
    std::array<double, kFitSignalCount> weights{1.0, 1.0, 1.0, 1.0, 1.0};  // by FitSignal
    double window_s = 0.5;
    // Time from a row's measurement to its command acting on the plant (the rig's transport
    // delay). NaN: automatic, one sample time for a hardware lane (ehss-lab's Modbus cycle sends
    // a tick's command with the next tick's read), 0 for a simulated one.
    double commandDelay_s = std::numeric_limits<double>::quiet_NaN();
    // Fit the delay too (--command-delay fit[:LO:HI]): one continuous coordinate for every lane,
    // from commandDelay_s (or the automatic value) within [commandDelayLo_s, commandDelayHi_s]
    // (NaN: 4 sample times of the first recording). Its value and interval are
    // FitResult::commandDelay; every parameter's interval then carries its uncertainty.
    bool fitCommandDelay = false;
    double commandDelayLo_s = 0.0;
    double commandDelayHi_s = std::numeric_limits<double>::quiet_NaN();
    FitMethod method = FitMethod::Local;
    int jobs = 0;             // threads; 0 = every core
    int maxEvaluations = 0;   // 0: 100 per parameter + 100 (local), 400 more per parameter (global)
    double xtolRel = 1e-4;    // on the scaled coordinates
    sim::IntegratorConfig integrator;
    // The model: every parameter that is not fitted, and the start of those that are.
    model::ParameterSet base;
};

// The delay from a row's measurement to its command acting on the plant (FitOptions::
// commandDelay_s, or automatic: one sample time ts on a hardware lane, none on a simulated one).
double fitCommandDelay(const FitOptions& options, const FitLane& lane, double ts);

// The model of a fit as ehss-cli fit and ehss.fit assemble it: the first recording's
// parameters, then the parameter file (empty: none), then each "key=value" of sets; the fitted
// keys (parseFitParameter forms) start from those values, or from their defaults with
// startNominal. Fills options.parameters and options.base (validated). Throws
// std::invalid_argument / model::ParameterError naming the bad key, value or file.
void setFitModel(FitOptions& options, const std::vector<FitRecording>& recordings,
                 const std::vector<std::string>& fitKeys, const std::string& paramsFile,
                 const std::vector<std::string>& sets, bool startNominal);

// The name the fitted command delay is reported under (not a model parameter: it is how the
// recording's commands are replayed).
inline constexpr const char* kCommandDelayKey = "rig.command_delay";

struct FitProgress {
    std::size_t evaluation = 0;
    double cost = 0.0, bestCost = 0.0;
    const char* phase = "";  // "global", "local", "confidence"
};

struct FittedParameter {
    std::string key, unit;
    double start = 0.0, value = 0.0, lo = 0.0, hi = 0.0;
    double stderr_ = 0.0;                  // standard error (SI), infinite if not determined
    double ci95Lo = 0.0, ci95Hi = 0.0;     // 95 % interval, clipped to the bounds
    bool identifiable = true;
    bool atBound = false;
    std::string note;  // why it is not identifiable, or that it ended on a bound
};

// RMS of model - measured per signal (SI), per recording lane; NaN for a signal not compared.
struct LaneResidual {
    std::string recording;
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    std::array<double, kFitSignalCount> before{}, after{};
};

struct FitResult {
    std::vector<FittedParameter> parameters;
    model::ParameterSet fitted;  // base with the fitted values
    double costBefore = 0.0, costAfter = 0.0;
    std::vector<LaneResidual> residuals;   // of the recordings fitted
    std::vector<LaneResidual> validation;  // of recordings only evaluated (cross-validation)
    std::vector<double> costHistory;       // best cost after each evaluation
    std::size_t simulations = 0;           // window simulations
    std::size_t evaluations = 0;           // cost evaluations
    std::size_t residualCount = 0;         // compared values per evaluation
    std::size_t windowCount = 0;           // windows (simulations) per evaluation
    std::size_t excludedWindows = 0;       // left out of the intervals: their simulation failed (warnings name them)
    double wall_s = 0.0, simulation_s = 0.0, optimizer_s = 0.0;  // simulation_s: thread time summed
    std::string algorithm;
    bool converged = false;
    bool interrupted = false;  // stopped by the stop flag: the best point so far
    std::string reason;        // NLopt's (or the stop's) reason
    std::vector<std::string> warnings;  // fitWarnings of the recordings, then of the validation ones
    // The command delay the fit used (key kCommandDelayKey, unit s): fitted with its interval
    // when commandDelayFitted, else the fixed (or automatic, first lane's) value.
    FittedParameter commandDelay;
    bool commandDelayFitted = false;
};

// Runs the fit. stop (may be null): set from another thread (Ctrl-C, Cancel) ends it at the
// next evaluation with the best point so far. progress (may be empty) is called from the
// calling thread after each evaluation. Throws std::invalid_argument for bad options (no
// recording, a bound outside the range, an unknown key).
FitResult fit(const std::vector<FitRecording>& recordings, const FitOptions& options,
              const std::atomic<bool>* stop = nullptr, const std::function<void(const FitProgress&)>& progress = {},
              const std::vector<FitRecording>& validation = {});

// The model's traces for one lane at params (the windows one after another), beside the
// measured ones: for the overlay charts and tests.
struct LaneTrace {
    std::vector<double> t;
    std::array<std::vector<double>, kFitSignalCount> measured, model;
};
LaneTrace simulateLane(const FitLane& lane, const model::ParameterSet& params, const FitOptions& options);

// The fit as JSON (ehss-cli fit --json): parameters, costs, residuals, figures.
nlohmann::json fitResultJson(const FitResult& result, const FitOptions& options,
                             const std::vector<FitRecording>& recordings);
// The fitted values only, as a parameter file (run --params, the virtual rig, the GUI).
nlohmann::json fittedParameterFile(const FitResult& result);

}  // namespace ehss::calibrate
