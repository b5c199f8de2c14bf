#pragma once
// The bridge between the GUI thread and the loop thread (PlotJuggler's streamer, with the
// race fixed): a LiveRun ticks the runner on its own thread and pushes samples into a
// lock-free ring; here a QTimer (~30 Hz) drains the ring into the full-resolution store and
// emits one batchArrived() per drain, so the charts redraw once per batch. Parameter changes
// go the other way as snapshots (ExperimentRunner::submitParameters), picked up at the next
// tick. Nothing here ever waits for the loop.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "BackendFactory.h"
#include "SampleStore.h"
#include "experiment/LiveRun.h"
#include "rig/SafetySupervisor.h"

namespace ehss::ui {

struct LiveRequest {
    experiment::RunnerConfig runner;  // params = effective set; the experiment overrides are
                                      // applied on top by the runner (keep them consistent)
    std::string backendUrl = "sim";
    RigConnection rig;                // register map, reply timeout, unit id (modbus)
    double speed = 1.0;               // experiment::kAsFastAsPossible or [0.1, 10]
    sim::IntegratorConfig integrator = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    bool realtimePriority = false;
    bool lockMemory = false;
    double pauseAt_s = std::numeric_limits<double>::infinity();  // breakpoint (LiveRun::pauseAt)
};

class LoopBridge : public QObject {
    Q_OBJECT
public:
    explicit LoopBridge(QObject* parent = nullptr);
    ~LoopBridge() override;

    // Builds the backends and starts the loop, draining into store (set to the lanes driven);
    // throws (BackendUnavailable, invalid_argument, runtime_error) with a message for the
    // operator. A start that throws changes nothing: the previous run (its result, its store)
    // stays as it was. Refused (logic_error) while a run is active.
    void begin(const LiveRequest& request, SampleStore& store);
    // The store of the current run is going away: drain no more into it.
    void forgetStore(const SampleStore* store) {
        if (store_ == store) store_ = nullptr;
    }
    bool isActive() const { return live_ && !ended_; }
    bool hasRun() const { return live_ != nullptr; }
    experiment::LiveState state() const;
    experiment::LiveStatus status() const;

    void pause();
    void resume();
    void step();
    void stop();
    void setSpeed(double speed);  // throws std::invalid_argument
    // Emergency stop: the supervisor forces the safe output (valve centred, PRV to minimum,
    // enable off) at the next tick and latches; resetInterlock() re-arms from the measured
    // position at the next clean reading. Both are thread-safe and never wait for the loop.
    void emergencyStop();
    void resetInterlock();
    // Fieldbus figures of the current run's backend (thread-safe); false for the simulation.
    bool linkStats(rig::LinkStats& out) const { return backend_ && backend_->linkStats(out); }
    bool interlockTripped() const { return supervisor_ && supervisor_->tripped(); }
    QString interlockCause() const;
    void pauseAt(double t_s);     // the loop pauses itself at this simulated time
    // Thread-safe snapshot for the next tick; returns false if no run is active.
    bool submitParameters(const model::ParameterSet& params);
    // Drain interval in ms (default 33).
    void setDrainInterval(int ms) { timer_.setInterval(ms); }
    // Drain now (also called by the timer).
    void drain();

    const experiment::RunResult* result() const { return ended_ && live_ ? &live_->result() : nullptr; }
    // Frame statistics of the current run: wall time of each drain + redraw (s).
    const std::vector<double>& frameTimes() const { return frameTimes_; }
    std::uint64_t samplesDrained() const { return drained_; }

signals:
    void batchArrived(int samples);
    void parametersApplied(quint64 version, quint64 tick, double t_s);
    void stateChanged(int state);  // experiment::LiveState as int
    void statusUpdated();
    void runEnded(bool ok, const QString& message);
    // The supervisor tripped (its cause, as TripInfo::describe() words it, at experiment time
    // t_s) or was re-armed; the run went into or out of its approach or hold (RunPhase as int).
    void tripped(const QString& cause, double t_s);
    void rearmed(double t_s);
    void phaseChanged(int phase);

private:
    SampleStore* store_ = nullptr;
    // Declared before live_: the loop thread uses the supervisor until live_ is destroyed.
    std::unique_ptr<rig::SafetySupervisor> supervisor_;
    std::unique_ptr<experiment::LiveRun> live_;
    const rig::Backend* backend_ = nullptr;  // lane 0's, owned by live_'s runner
    QTimer timer_;
    std::vector<experiment::Sample> buffer_;
    std::vector<double> frameTimes_;
    std::uint64_t drained_ = 0;
    int lastState_ = -1;
    int lastPhase_ = -1;
    std::uint64_t tripsSeen_ = 0, rearmsSeen_ = 0;
    bool ended_ = false;
};

}  // namespace ehss::ui
