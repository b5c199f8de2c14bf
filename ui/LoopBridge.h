#pragma once
// The Qt adapter over a run session (core/session/Session): the session assembles the run
// (backends, supervisor, LiveRun, recording); here a QTimer (~30 Hz) drains its ring into the
// store and emits one batchArrived() per drain, so the charts redraw once per batch
// (PlotJuggler's streamer, with the race fixed). Parameter changes go the other way as
// snapshots (ExperimentRunner::submitParameters), picked up at the next tick. Nothing here
// ever waits for the loop, nor for a rig: a hardware start connects on a worker thread
// (started() / startFailed()), so the GUI thread stays responsive up to the connect timeout.
// The run's state is the core's run state machine (session/RunState.h), which this adapter
// only holds and forwards to; the window renders it.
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
#include "session/Session.h"

namespace ehss::ui {

class LoopBridge : public QObject {
    Q_OBJECT
public:
    explicit LoopBridge(QObject* parent = nullptr);
    ~LoopBridge() override;  // stops the loop; waits for a connect still under way

    // The run state: the core's machine (session/RunState.h), one for the window's lifetime so
    // that an emergency stop with no run latches and a trip stays latched after its run ended.
    // Every front-end decision reads it; every event it logs comes out of runEvent().
    const session::RunStateMachine& machine() const { return machine_; }
    session::RunState runState() const { return machine_.state(); }

    // Starts a run that drains into store (set to the lanes driven): the machine's Start, then
    // the session. Throws (BackendUnavailable, invalid_argument, logic_error with the machine's
    // reason) with a message for the operator when the request is refused; a simulation then
    // starts here (returns true), a rig connects on a worker thread (returns false, isStarting()
    // until started() or startFailed()). A refused or failed start changes nothing: the previous
    // run (its result, its store) stays as it was. describe: the start event's text.
    bool begin(const session::RunRequest& request, session::SampleStore& store, const std::string& describe);
    // The store of the current (or starting) run is going away: drain no more into it.
    void forgetStore(const session::SampleStore* store) {
        if (store_ == store) store_ = nullptr;
        if (pendingStore_ == store) pendingStore_ = nullptr;
    }
    bool isStarting() const { return pending_ != nullptr; }
    // A loop exists and has not been joined (it may be tripped, or stopping).
    bool isActive() const { return session_ && !session_->ended(); }
    bool hasRun() const { return session_ != nullptr; }
    experiment::LiveStatus status() const;

    // Operator inputs, checked by the machine first: a refused one changes nothing and is
    // logged (runEvent "refused") with its reason, which is returned (empty: accepted).
    QString pause();
    QString resume();
    QString step();
    QString stop();
    QString setSpeed(double speed);  // throws std::invalid_argument on a bad value
    // Emergency stop, accepted in every state: with a loop the supervisor forces the safe
    // output (valve centred, PRV to minimum, enable off) at the next tick; while a rig connects
    // it is latched so that activation ends tripped without a control command; with no run it
    // latches the console. Never waits for the loop.
    void emergencyStop();
    // Re-arm: a tripped run ends (incomplete), a latched trip or e-stop is acknowledged.
    QString rearm();
    // A trip or emergency stop latched and not yet acknowledged (the banner, "TRIPPED").
    bool interlockTripped() const { return machine_.tripLatched(); }
    QString interlockCause() const {
        return machine_.tripLatched() ? QString::fromStdString(machine_.tripCause()) : QString();
    }
    // Fieldbus figures of the current run's backend (thread-safe); false for the simulation.
    bool linkStats(rig::LinkStats& out) const {
        return session_ && session_->started() && session_->backend().linkStats(out);
    }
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
    const experiment::RunResult* result() const { return session_ && session_->ended() ? &session_->result() : nullptr; }
    // Frame statistics of the current run: wall time of each drain + redraw (s).
    const std::vector<double>& frameTimes() const { return frameTimes_; }
    std::uint64_t samplesDrained() const { return drained_; }

signals:
    void started();                           // a rig's start completed (begin() returned false)
    void startFailed(const QString& message); // a rig's start failed; nothing changed
    void batchArrived(int samples);
    void parametersApplied(quint64 version, quint64 tick, double t_s);
    // The machine's events (transitions, refusals, faults) and its state after each change
    // (session::RunState as int).
    void runEvent(const ehss::session::RunStateEvent& event);
    void stateChanged(int state);
    void statusUpdated();
    void runEnded(bool ok, const QString& message);
    // A lane's shadow twin raised an alarm (a warning, never a trip), in the drain after the
    // samples that led to it; supply: the lane's SupplyKind as int.
    void twinAlarm(int supply, const ehss::rig::TwinAlarm& alarm);

private:
    void commit(std::unique_ptr<session::Session> session, session::SampleStore* store);
    void onStartDone(bool ok, const QString& message);
    void appendToStore(const experiment::Sample* samples, std::size_t count);
    void pollTwinAlarms();
    session::Session* liveSession();  // the session the operator's inputs go to (pending first)

    session::RunStateMachine machine_;
    session::SampleStore* store_ = nullptr;
    std::unique_ptr<session::Session> session_;
    // A rig's start under way on starter_: the session and the store it will drain into.
    std::unique_ptr<session::Session> pending_;
    session::SampleStore* pendingStore_ = nullptr;
    std::thread starter_;
    QTimer timer_;
    std::vector<double> frameTimes_;
    std::uint64_t drained_ = 0;
    std::vector<std::size_t> twinAlarmsSeen_;  // per lane
    bool endSeen_ = false;
};

}  // namespace ehss::ui
