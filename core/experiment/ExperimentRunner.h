#pragma once
// The one tick loop for every mode (batch, paced live, hardware):
//
//   backend.read(t) -> measured signals -> reference(t) -> VSPC + controller -> backend.write()
//                                       \-> sample -> metrics, energy ledger, sinks (recorder, GUI)
//
// One lane per supply architecture: a backend, its own controller instance and the VSPC.
// The lanes are ticked in a fixed order, so a run is deterministic (same inputs, bit-identical
// outputs). tick() never allocates, throws or blocks; parameter snapshots handed in from other
// threads are picked up with try_lock at the start of the next tick.
#include <atomic>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "control/Controller.h"
#include "control/Vspc.h"
#include "experiment/Experiment.h"
#include "experiment/Metrics.h"
#include "experiment/Sample.h"
#include "rig/Backend.h"
#include "rig/ResidualMonitor.h"
#include "rig/ShadowTwin.h"
#include "rig/TwinWatch.h"
#include "rig/TickGuard.h"
#include "sim/Integrator.h"

namespace ehss::experiment {

// The shadow twin of each lane (rig/ShadowTwin.h): the model beside the backend, its residuals
// watched by a ResidualMonitor (warnings, never trips).
struct TwinOptions {
    bool enabled = false;
    std::optional<model::ParameterSet> params;  // the calibrated model; else the run's parameters
    rig::MonitorConfig monitor;
    // Where monitor's thresholds come from: a twin baseline of this rig (its file, or what the
    // setup kept); empty: the built-in ones (rig::MonitorConfig's), which fit only a rig that is
    // the model: the twin is uncommissioned and says so.
    std::string baseline;
};

struct RunnerConfig {
    TwinOptions twin;
    Experiment experiment;
    model::ParameterSet params;  // the user's set; the experiment's overrides are applied on top
    control::ControllerKind controller = control::ControllerKind::Absmc;
    std::vector<model::SupplyKind> supplies = {model::SupplyKind::Fixed, model::SupplyKind::Vspc,
                                               model::SupplyKind::LoadSensing};
};

struct LaneResult {
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    std::string backend;
    LaneMetrics metrics;
    bool exactEnergy = false;    // from the backend's quadratures (simulated)
    rig::EnergyTruth energy;     // at the end of the run
    double energy_J = 0.0;       // supply energy (exact, or paper-style for hardware)
    sim::IntegratorStats solver;
    // The shadow twin, when the run had one: residual figures (SI, x v p1 p2 ps) and alarms.
    bool twin = false;
    double twinCommandDelay_s = 0.0;
    std::string twinBaseline;  // TwinOptions::baseline (empty: uncommissioned)
    std::array<double, rig::kTwinSignals> twinThresholds{};
    rig::ResidualStats twinStats;
    std::vector<rig::TwinAlarm> twinAlarms;
    std::uint64_t twinAlarmsDropped = 0;
};

struct RunResult {
    std::string experiment;
    std::string controller;
    double alpha = 0.0;
    double duration_s = 0.0;
    double wallTime_s = 0.0;
    std::uint64_t ticks = 0;
    std::vector<LaneResult> lanes;
    // Paper-style accounting from one run's ps trace (the load-sensing lane if present):
    // E_fixed = p_fix Q_fix T, E_vspc = Q_fix integral(ps dt).
    double paperFixed_J = 0.0;
    double paperVspc_J = 0.0;
    bool ok = true;
    std::string error;
    // The whole experiment ran (not stopped, tripped, failed or ended in its approach). Every
    // figure above (energies, metrics, the paper-style estimates) covers the experiment clock
    // 0..duration_s of what ran, the same interval for every supply; planned: its duration.
    bool complete = true;
    double plannedDuration_s = 0.0;
    bool tripped = false;             // a safety trip ended it (its clock stopped at the trip)
    std::string incompleteReason;     // plain words (the run state machine's), empty if complete

    const LaneResult* lane(model::SupplyKind kind) const;
};

enum class TickStatus { Running, Finished, Failed };

// Where a run is. Experiment: the experiment clock runs and the metrics count. Approach: the
// actuator rests more than safety.approach_tolerance from x_d(0) (a hardware rig after a stop),
// so it first moves there on a quintic of bounded speed and acceleration and settles
// (safety.approach_*), with the experiment clock at -T_approach..0. Hold: a paused hardware run;
// the loop keeps running (heartbeat, fresh commands) while the experiment clock slows to a stop
// over safety.hold_ramp and stands still, so the reference stops on its own path and the
// actuator is held there; on resume the clock speeds up again over the same ramp. Time scaling
// keeps the reference continuous in position and velocity: x_r(t) = x_d(te(t)) with
// dte/dt = s(t) in [0, 1], so v_r = s v_d, a_r = s^2 a_d + (ds/dt) v_d, j_r ~ s^3 j_d + 3 s (ds/dt) a_d.
// Tripped: a tick guard latched a trip; the experiment clock stands still and no sample is
// pushed (the run has ended) while the loop holds the safe output, until the guard re-arms.
enum class RunPhase : int { Approach = 0, Experiment = 1, Hold = 2, Tripped = 3 };
const char* runPhaseName(RunPhase phase);

class ExperimentRunner {
public:
    // One backend per entry of config.supplies, in the same order.
    ExperimentRunner(const RunnerConfig& config, std::vector<std::unique_ptr<rig::Backend>> backends);
    ~ExperimentRunner();

    void addSink(SampleSink* sink) { sinks_.push_back(sink); }

    // Activates the backends, reads the rest state and resets the controllers (bumpless).
    // Throws std::runtime_error naming the lane and the reason when the tick guard refuses the
    // start (position unknown or outside the soft limits); plans the approach to x_d(0).
    void start();
    // One control tick at loop time t_s (k * Ts in batch runs; the true clock in live runs).
    // The loop clock runs through the approach and paused holds; the experiment clock (the
    // samples' t_s, the reference's argument) is the loop clock less their durations.
    TickStatus tick(double t_s) noexcept;
    // Nominal loop time of tick k.
    double tickTime(std::uint64_t k) const { return static_cast<double>(k) * sampleTime_; }
    std::uint64_t ticksDone() const { return tick_; }
    // Ticks of the whole run: the experiment's, plus the approach and the holds so far (grows
    // while holding). Thread-safe.
    std::uint64_t totalTicks() const { return totalTicks_.load(std::memory_order_acquire); }
    // Loop thread (LiveRun): hold (pause on hardware) from the next tick on, or resume.
    void setHold(bool hold) noexcept { holdRequested_ = hold; }
    // Thread-safe: the phase and the experiment clock of the last tick; the approach planned by
    // start() (0 when the actuator rested at x_d(0)).
    RunPhase phase() const { return static_cast<RunPhase>(phase_.load(std::memory_order_acquire)); }
    double experimentTime_s() const { return experimentTime_.load(std::memory_order_acquire); }
    double approachDuration_s() const { return approach_s_; }
    double sampleTime_s() const { return sampleTime_; }
    // Final read at the end time, energies and metrics. Safe output is written.
    RunResult finish();

    // Thread-safe: the snapshot takes effect at the next tick (validated by the caller).
    void submitParameters(const model::ParameterSet& params);
    std::uint64_t appliedParameterVersion() const { return appliedVersion_.load(); }
    const model::ParameterSet& activeParameters() const { return active_; }

    const RunnerConfig& config() const { return config_; }
    rig::Backend& backend(std::size_t lane) { return *lanes_[lane].backend; }
    // The residual monitor of a lane's shadow twin (nullptr: no twin); after start(). Its
    // alarms may be read from any thread while the loop runs (ResidualMonitor.h).
    const rig::ResidualMonitor* twinMonitor(std::size_t lane) const {
        return lanes_[lane].twin ? &lanes_[lane].twin->monitor() : nullptr;
    }
    std::size_t laneCount() const { return lanes_.size(); }
    const std::string& failure() const { return failure_; }

    // Safe output on every lane: valve centred, PRV to zero, enable off.
    void writeSafeOutput() noexcept;

    // Optional safety hook (not owned; e.g. rig::SafetySupervisor), set before start(). When
    // set, it is consulted after each read() and before each write(): its verdict may hold the
    // last command (transient comm failure), force the safe output (tripped; the run goes on
    // with the safe output until its operator reset) or re-arm (controller reset from the
    // measured state, reference blended from the measured position). A failed read() then no
    // longer ends the run; the guard decides.
    void setTickGuard(rig::TickGuard* guard) { guard_ = guard; }
    // A guard's trip stopped the experiment clock: the run has ended (its loop stops it).
    bool tripped() const { return frozen_; }
    rig::TickGuard* tickGuard() const { return guard_; }

private:
    struct Lane {
        model::SupplyKind supply;
        std::unique_ptr<rig::Backend> backend;
        std::unique_ptr<control::Controller> controller;
        LaneMetrics metrics;
        double lastValve_V = 0.0;
        model::ActuatorCommands lastCmd{0.0, 0.0, false};  // for a guard's Hold verdict
        double estimatedSupply_J = 0.0;  // hardware: integral(ps QP dt), QP from eq (1)
        double lastTime_s = 0.0;         // the time this lane last worked at (its dt)
        double lastSampleTime_s = 0.0;   // the time of its last experiment sample (energy estimate)
        bool haveSample = false;
        double rest_m = 0.0;             // measured at start(): where the approach begins
        // The energies when a trip stopped the clock: the run's figures end there.
        rig::EnergyTruth truthAtTrip;
        bool haveTruthAtTrip = false;
        std::unique_ptr<rig::TwinWatch> twin;  // the twin and its monitor, when config.twin.enabled
    };
    void applyPending() noexcept;
    // The reference of lane at experiment time te (the approach quintic before 0, then the
    // experiment's), time-scaled by the clock rate s = rate and its derivative rateDot.
    ReferenceSample referenceAt(const Lane& lane, double te, double rate = 1.0, double rateDot = 0.0) const noexcept;

    RunnerConfig config_;
    model::ParameterSet active_;
    control::Vspc vspc_;
    std::vector<Lane> lanes_;
    std::vector<SampleSink*> sinks_;
    double sampleTime_ = 1e-3;
    std::uint64_t experimentTicks_ = 0;  // the experiment's own (duration / Ts)
    std::atomic<std::uint64_t> totalTicks_{0};
    std::uint64_t tick_ = 0;              // loop ticks done
    std::uint64_t experimentTicksDone_ = 0;
    double lastExperimentTime_ = 0.0;     // experiment clock of the last experiment tick
    // Approach and holds: loop clock - experiment clock.
    double approach_s_ = 0.0, approachMove_s_ = 0.0;
    double offset_s_ = 0.0;
    bool holdRequested_ = false;
    double rate_ = 1.0;          // experiment clock / loop clock (1 but for a hold and its ramps)
    double holdRamp_s_ = 0.1;    // safety.hold_ramp
    double lastLoopTime_s_ = 0.0;
    bool frozen_ = false;        // a guard's trip stopped the experiment clock (RunPhase::Tripped)
    std::atomic<int> phase_{static_cast<int>(RunPhase::Experiment)};
    std::atomic<double> experimentTime_{0.0};
    std::string failure_;
    rig::TickGuard* guard_ = nullptr;
    double valveCoeff_ = 0.0;  // c = kq kx sqrt(2 / rho), for the hardware pump-flow estimate
    double valveMax_V = 10.0;

    std::mutex pendingMutex_;
    model::ParameterSet pending_;
    std::atomic<bool> hasPending_{false};
    std::uint64_t pendingVersion_ = 0;
    std::atomic<std::uint64_t> appliedVersion_{0};
};

// A batch run on simulated backends, as fast as possible. stop (may be null): set from another
// thread, the run ends at the next tick (ok = false, error "stopped"). guard (may be null): the
// tick guard a live run has (session::Session passes its SafetySupervisor, so a batch run trips
// where a live one would; the run then ends frozen, RunResult::tripped).
RunResult runSimulation(const RunnerConfig& config, const sim::IntegratorConfig& integrator,
                        std::vector<SampleSink*> sinks = {}, const std::atomic<bool>* stop = nullptr,
                        rig::TickGuard* guard = nullptr);

}  // namespace ehss::experiment
