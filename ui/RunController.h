#pragma once
// Run control: start (a simulation at once, a rig connecting on the bridge's worker thread, the
// first hardware start of the session only after the operator confirmed it), pause, step, stop,
// reset (the question before an unexported run is discarded), the end of a run (its result,
// its recording), and where rig runs are recorded. A start that fails leaves the previous run
// shown, intact and exportable. Refused inputs are logged by the run state machine with their
// reason and also reach the status bar. Parts read: bridge, library, setupCtl, backend, setup,
// tuning, trips, status, actions, log, messages, settings, window.
#include <QObject>
#include <QString>
#include <limits>
#include <memory>

#include "WindowParts.h"

namespace ehss::session {
struct RunRecord;
}

namespace ehss::ui {

class RunController : public QObject {
    Q_OBJECT
public:
    RunController(const WindowParts& parts, QObject* parent);

    // Resumes when paused. The first hardware start of the session asks first (dialog
    // "hardwareStartDialog") and returns false; its Start button starts the run.
    bool startRun();
    void pauseRun();  // F6 toggles: a paused run resumes
    void stepRun();
    void stopRun();
    // Discards the shown run (stopping it if live); an unexported one after the question
    // dialog "discardRunDialog", unless setDiscardWithoutAsking(true).
    void resetRun();
    void confirmHardwareStart() { hardwareConfirmed_ = true; }
    void setBreakpoint(double t_s) { breakpoint_s_ = t_s; }
    void setDiscardWithoutAsking(bool discard) { discardWithoutAsking_ = discard; }
    bool discardWithoutAsking() const { return discardWithoutAsking_; }

    QString recordingsFolder() const;
    // Run time each run keeps at full resolution (setting charts/full_resolution_s).
    static constexpr double kFullResolutionMin_s = 10.0;
    static constexpr double kFullResolutionMax_s = 3600.0;
    double fullResolutionWindow_s() const;
    bool setFullResolutionWindow_s(double seconds);

signals:
    void runStateChanged(int state);

private:
    bool askHardwareStart();
    void showConnecting(bool on);
    void onRigStarted();
    void onRigStartFailed(const QString& message);
    void refuseStart(const QString& message, bool unavailable);
    void finishStart(std::unique_ptr<session::RunRecord> run);
    void onRunStateChanged(int state);
    void onRunEnded(bool ok, const QString& message);
    void discardShownRun();
    // A new rig-run-DATE-TIME.mat in the recordings folder, or empty (after the error dialog)
    // when the folder cannot be made.
    QString hardwareRecordingPath();

    const WindowParts& parts_;
    bool hardwareConfirmed_ = false;
    bool discardWithoutAsking_ = false;
    double breakpoint_s_ = std::numeric_limits<double>::infinity();
    // A rig's start under way (LoopBridge::isStarting): its record.
    std::unique_ptr<session::RunRecord> pendingRun_;
};

}  // namespace ehss::ui
