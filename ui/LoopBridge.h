#pragma once
// The Qt adapter over a run session (core/session/Session): the session assembles the run
// (backends, supervisor, LiveRun, recording); here a QTimer (~30 Hz) drains its ring into the
// store and emits one batchArrived() per drain, so the charts redraw once per batch
// (PlotJuggler's streamer, with the race fixed). Parameter changes go the other way as
// snapshots (ExperimentRunner::submitParameters), picked up at the next tick. Nothing here
// ever waits for the loop, nor for a rig: a hardware start connects on a worker thread
// (started() / startFailed()), so the GUI thread stays responsive up to the connect timeout.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "session/SampleStore.h"
#include "experiment/LiveRun.h"
#include "rig/ResidualMonitor.h"
#include "rig/SafetySupervisor.h"
#include "session/Session.h"

namespace ehss::ui {

class LoopBridge : public QObject {
    Q_OBJECT
public:
    explicit LoopBridge(QObject* parent = nullptr);
    ~LoopBridge() override;  // stops the loop; waits for a connect still under way

    // Starts a run that drains into store (set to the lanes driven). Throws (BackendUnavailable,
    // invalid_argument) with a message for the operator when the request is refused; a
    // simulation then starts here (returns true), a rig connects on a worker thread (returns
    // false, isStarting() until started() or startFailed()). A refused or failed start changes
    // nothing: the previous run (its result, its store) stays as it was. Refused (logic_error)
    // while a run is active or starting.
    bool begin(const session::RunRequest& request, session::SampleStore& store);
    // The store of the current (or starting) run is going away: drain no more into it.
    void forgetStore(const session::SampleStore* store) {
        if (store_ == store) store_ = nullptr;
        if (pendingStore_ == store) pendingStore_ = nullptr;
    }
    bool isStarting() const { return pending_ != nullptr; }
    bool isActive() const { return session_ && !ended_; }
    bool hasRun() const { return session_ != nullptr; }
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
    bool linkStats(rig::LinkStats& out) const { return session_ && session_->backend().linkStats(out); }
    bool interlockTripped() const { return session_ && session_->supervisor().tripped(); }
    QString interlockCause() const;
    void pauseAt(double t_s);     // the loop pauses itself at this simulated time
    // Thread-safe snapshot for the next tick; returns false if no run is active.
    bool submitParameters(const model::ParameterSet& params);
    // Drain interval in ms (default 33).
    void setDrainInterval(int ms) { timer_.setInterval(ms); }
    // Drain now (also called by the timer).
    void drain();

    // The current (or last) run's session: its request (recording path) and, once ended, its
    // recording's outcome (recordError, recordedRows). nullptr before the first run.
    const session::Session* session() const { return session_.get(); }
    const experiment::RunResult* result() const { return ended_ && session_ ? &session_->result() : nullptr; }
    // Frame statistics of the current run: wall time of each drain + redraw (s).
    const std::vector<double>& frameTimes() const { return frameTimes_; }
    std::uint64_t samplesDrained() const { return drained_; }

signals:
    void started();                           // a rig's start completed (begin() returned false)
    void startFailed(const QString& message); // a rig's start failed; nothing changed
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
    // A lane's shadow twin raised an alarm (a warning, never a trip), in the drain after the
    // samples that led to it; supply: the lane's SupplyKind as int.
    void twinAlarm(int supply, const ehss::rig::TwinAlarm& alarm);

private:
    void commit(std::unique_ptr<session::Session> session, session::SampleStore* store);
    void onStartDone(bool ok, const QString& message);
    void appendToStore(const experiment::Sample* samples, std::size_t count);
    void pollTwinAlarms();

    session::SampleStore* store_ = nullptr;
    std::unique_ptr<session::Session> session_;
    // A rig's start under way on starter_: the session and the store it will drain into.
    std::unique_ptr<session::Session> pending_;
    session::SampleStore* pendingStore_ = nullptr;
    std::thread starter_;
    QTimer timer_;
    std::vector<double> frameTimes_;
    std::uint64_t drained_ = 0;
    int lastState_ = -1;
    int lastPhase_ = -1;
    std::uint64_t tripsSeen_ = 0, rearmsSeen_ = 0;
    std::vector<std::size_t> twinAlarmsSeen_;  // per lane
    bool ended_ = false;
};

}  // namespace ehss::ui
