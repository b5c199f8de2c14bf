#pragma once
// The operator and student console: toolbar (start/pause/stop/reset/step, speed, backend),
// live charts in the centre, setup and event log on the left, tuning / all parameters / alpha
// explorer on the right, the energy comparison and the runs below. The loop runs on its own
// thread (LoopBridge); this window only ever drains, draws and submits parameter snapshots.
//
// Every run (live, hardware, a sweep point) is a RunRecord in the history (the last 10): the
// charts, the energy panel and exports show one of them with its own parameters, setup and
// events, whatever the setup has become since. Run control and the run history live in
// MainWindowRun.cpp; the event log takes lines from anywhere through logEvent().
#include <QMainWindow>
#include <QPointer>
#include <functional>
#include <limits>
#include <memory>
#include <atomic>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "session/RunHistory.h"
#include "session/RunState.h"
#include "session/SampleStore.h"
#include "session/SetupFile.h"
#include "experiment/ExperimentRunner.h"

class QAction;
class QComboBox;
class QFileDialog;
class QLabel;
class QListWidget;
class QMenu;
class QProgressBar;
class QSettings;
class QTabWidget;

namespace ehss::ui {

class AboutDialog;
class AlphaExplorer;
class CalibrateDialog;
class ChartsPanel;
class ElidedLabel;
class EnergyPanel;
class HelpBrowser;
class LoopBridge;
class RigConnectionDialog;
class RunBanner;
class RunsPanel;
class SetupPanel;
class TuningPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    // settings: where layout, recent files and the last setup live (tests pass a temporary
    // file). Not owned.
    explicit MainWindow(QSettings* settings, QWidget* parent = nullptr);
    ~MainWindow() override;

    // Run control (also the toolbar actions). startRun() resumes when paused; a start that
    // fails leaves the previous run shown, intact and exportable. The first hardware start of
    // the session asks first (dialog "hardwareStartDialog", naming the rig) and returns false;
    // its Start button starts the run.
    bool startRun();
    // Skips that question for this session (tests; ehss-lab --autostart on a rig).
    void confirmHardwareStart() { hardwareConfirmed_ = true; }
    RunBanner* banner() const { return banner_; }
    void pauseRun();
    void stopRun();
    // Discards the shown run (stopping it if live) and gets ready for a new one. An unexported
    // run is only discarded after the question dialog (objectName "discardRunDialog") says so,
    // unless setDiscardOnClose(true).
    void resetRun();
    void stepRun();
    void setSpeed(double speed);  // throws std::invalid_argument
    // A hardware URL is remembered as a recent connection (the backend box offers them); the
    // window always opens on "sim", whatever the last setup used.
    bool setBackendUrl(const QString& url);
    QStringList recentBackends() const;
    // The next run pauses by itself at this simulated time (infinity: none).
    void setBreakpoint(double t_s) { breakpoint_s_ = t_s; }
    QString backendUrl() const { return backendUrl_; }
    // Register map, reply timeout and unit id of a modbus backend; false (error dialog, the
    // previous settings kept) if a field is out of range or the map does not load.
    bool setRigConnection(const session::RigConnection& connection);
    const session::RigConnection& rigConnection() const { return rig_; }
    // Opens the rig connection dialog (window-modal, returns at once); OK applies it.
    RigConnectionDialog* openRigConnectionDialog();

    // Setup. Errors open an error dialog (objectName "errorDialog") and leave the setup as it was.
    bool selectExperiment(const QString& nameOrPath);
    bool selectController(const QString& name);
    bool loadSetupFile(const QString& path);
    bool saveSetupFile(const QString& path);
    session::Setup currentSetup() const;
    bool applySetup(const session::Setup& s, const QString& source);
    const experiment::Experiment& experiment() const { return experiment_; }
    const model::ParameterSet& parameters() const { return params_; }
    // Sets values (SI) into the parameters as edits (the event log names each key old -> new,
    // a live run picks them up), with one "calibrate" line naming source. Refused (error
    // dialog, nothing changed) if one does not validate, or is structural while a run is active.
    bool applyFittedParameters(const std::vector<std::pair<std::string, double>>& values, const QString& source);
    // File > Load parameters…: a parameter file ({"key": value}, e.g. ehss-cli fit --out) applied
    // like applyFittedParameters (only the keys whose value it changes). False with an error
    // dialog naming the file and key on a bad file.
    bool loadParameterFile(const QString& path);
    // Run > Calibrate…: opens (or raises) the non-modal calibration dialog.
    CalibrateDialog* openCalibrateDialog();
    CalibrateDialog* calibrateDialog() const;  // nullptr until first opened

    // Exports the shown run (.csv or .mat) with its own parameters and events; refused with a
    // message if there is no run with samples.
    bool exportCsv(const QString& path);
    bool exportRun(int runId, const QString& path);
    // scale: 1, 2 or 4 times the on-screen resolution (chartExportScales(), the menu's entries).
    bool exportChart(int chart, const QString& path, double scale = 1.0);
    static std::vector<double> chartExportScales();

    // The runs of the session; one is shown (charts, energy), another may be overlaid.
    const session::RunHistory& runs() const { return runs_; }
    const session::RunRecord* shownRun() const { return runs_.find(shownId_); }
    bool showRun(int runId);     // refused while a live run is active
    bool overlayRun(int runId);  // 0: no overlay
    RunsPanel* runsPanel() const { return runsPanel_; }

    // One line in the event log with wall time and the experiment clock (NaN: the live run's,
    // if any; negative and labelled during the approach); it also goes to the live run's own
    // events (exported with it). The run's states (start, approach, pause, trip, stop, finish,
    // ...) come from the run state machine (LoopBridge::runEvent); other kinds: export, edit,
    // setup, record, twin (a shadow-twin alarm), ...
    void logEvent(const QString& kind, const QString& text, double t_s = std::numeric_limits<double>::quiet_NaN());
    QStringList eventLogLines() const;

    // File dialogs start in the folder last used for their kind ("setup", "reference",
    // "export", "chart"), kept in the settings. Non-blocking: done(path) runs on accept.
    QFileDialog* askForFile(const QString& kind, const QString& title, const QString& name, const QString& filter,
                            bool save, std::function<void(const QString&)> done);
    QString dialogFolder(const QString& kind) const;
    // Re-runs the sweep point alpha (a batch run into a new run's store) on a worker thread,
    // with a busy bar in the status bar, and shows it (or as the overlay) when it is done:
    // sweepRunLoaded(ok) then. Returns false if refused (a live run is active or starting, or
    // another point is loading); the GUI thread never waits for the simulation.
    bool loadSweepRun(double alpha, bool asOverlay);
    QString recordingsFolder() const;  // where rig runs are recorded (hardwareRecordingPath)
    // Run time each run keeps at full resolution for the charts (View > Full-resolution
    // history; setting charts/full_resolution_s, kFullResolutionMin_s..Max_s, default 120 s);
    // older samples are kept as a min/max history, the full rate only in a recording. Applies
    // from the next run; a value outside the range is refused (false).
    static constexpr double kFullResolutionMin_s = 10.0;
    static constexpr double kFullResolutionMax_s = 3600.0;
    double fullResolutionWindow_s() const;
    bool setFullResolutionWindow_s(double seconds);
    bool isLoadingSweepRun() const { return sweepLoad_.joinable(); }

    bool hasUnsavedRecording() const { return runs_.unexportedCount() > 0; }
    void setDiscardOnClose(bool discard) { discardOnClose_ = discard; }
    QString lastError() const { return lastError_; }
    const std::vector<session::ParameterEvent>& events() const { return events_; }

    ChartsPanel* charts() const { return charts_; }
    EnergyPanel* energy() const { return energy_; }
    TuningPanel* tuning() const { return tuning_; }
    AlphaExplorer* explorer() const { return explorer_; }
    SetupPanel* setupPanel() const { return setup_; }
    LoopBridge* bridge() const { return bridge_; }
    // The shown run's samples (an empty store with the setup's lanes before any run).
    const session::SampleStore& store() const;
    // Redraw charts and energy now (normally once per drained batch).
    void redrawNow();

    // Help (MainWindowHelp.cpp). showHelp() opens the guide on a page of HelpBrowser::pages()
    // ("index.md", "charts.md#anchor"); false if there is no such page.
    bool showHelp(const QString& page);
    HelpBrowser* helpBrowser() const { return help_; }  // nullptr until first opened
    void showAbout();
    AboutDialog* aboutDialog() const;  // nullptr until first opened (and after it closed)

signals:
    void parameterApplied(quint64 version, quint64 tick, double t_s);
    void runStateChanged(int state);
    void errorShown(const QString& text);
    void sweepRunLoaded(bool ok);

protected:
    void closeEvent(QCloseEvent* e) override;
    // Lets the window's own shortcuts (Ctrl+E) win over a focused value box's editing keys.
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    void buildActions();
    void buildDocks();
    void buildStatusBar();
    void buildHelpMenu();
    // A context-menu action "Help: <title>" on panel (and its children that have no menu of
    // their own) opening page.
    void addContextHelp(QWidget* panel, const QString& page);
    void updateActions();
    void updateStatus();
    void onBatch();
    void redrawFrame();  // one streaming frame (the energy summary may lag by <= 250 ms)
    void onParameterEdited(const QString& key, double oldValue, double newValue);
    void onApplied(quint64 version, quint64 tick, double t_s);
    // Run control internals (MainWindowRun.cpp).
    void onRunStateChanged(int state);
    // An event of the run state machine: the log line, the run's own events, the banner.
    void onRunEvent(const session::RunStateEvent& e);
    void showTrip(const QString& cause, double t_s);
    void onTwinAlarm(int supply, const rig::TwinAlarm& alarm);  // event log and status bar
    bool askHardwareStart();
    void onRunEnded(bool ok, const QString& message);
    void discardShownRun();
    void displayRun(session::RunRecord* run);  // charts, energy panel, caption (nullptr: no run)
    void refreshRuns();
    // Adds to the history; the run dropped to keep the last 10 is let go of safely first.
    session::RunRecord& addRun(std::unique_ptr<session::RunRecord> run);
    session::RunRecord* recordingRun() { return runs_.find(recordingId_); }
    void askDiscard(const QString& objectName, const QString& title, const QString& text,
                    std::function<void()> discard, std::function<void()> save = {});
    QString runCaption(const session::RunRecord& run) const;
    // Setup internals (MainWindowSetup.cpp).
    model::ParameterSet experimentDefaults() const;
    QStringList differingFromDefaults() const;
    // ownParameters: the experiment's own parameters replace the setup's (what the setup left
    // had changed is offered in the setup dock, never applied).
    bool applySetup(const session::Setup& s, const QString& source, bool ownParameters);
    // The setup dock after the parameters changed: the profile and description in force, the
    // differences from the experiment's defaults.
    void showSetupState();
    void restoreOfferedValues();  // the setup dock's offer, accepted: each value an edit
    bool applyParameterValues(const std::vector<std::pair<std::string, double>>& values, const QString& source,
                              const QString& kind);
    void rememberBackend(const QString& url);
    void rebuildBackendBox();
    void onBackendChanged();
    void onExperimentChanged();
    void onControllerChanged();
    void showError(const QString& title, const QString& text, const char* objectName = "errorDialog");
    void addRecent(const QString& path);
    void rebuildRecentMenu();
    void saveSettings();
    void restoreSettings();
    void refreshEventLog();
    experiment::RunnerConfig runnerConfig() const;

    // One event log line; edits carry their run and snapshot version to show when applied.
    struct LogLine {
        QString wallTime;  // hh:mm:ss.zzz
        double t_s;        // the experiment clock (NaN: none)
        bool approach = false;  // t_s is on the approach, before the experiment's t = 0
        QString kind;
        QString text;
        int runId = 0;
        std::uint64_t version = 0;
        double appliedAt_s = std::numeric_limits<double>::quiet_NaN();
    };
    QString logText(const LogLine& l) const;

    QSettings* settings_;
    session::RunHistory runs_;
    session::SampleStore idleStore_;  // shown before any run: the setup's lanes, no samples
    int shownId_ = 0;
    int overlayId_ = 0;
    int recordingId_ = 0;  // the live run receiving samples and events (0: none)
    int lastLiveId_ = 0;   // the last live run started (others shown are "review")
    std::vector<LogLine> log_;
    LoopBridge* bridge_ = nullptr;
    ChartsPanel* charts_ = nullptr;
    EnergyPanel* energy_ = nullptr;
    TuningPanel* tuning_ = nullptr;
    AlphaExplorer* explorer_ = nullptr;
    SetupPanel* setup_ = nullptr;
    RunsPanel* runsPanel_ = nullptr;
    QListWidget* eventLog_ = nullptr;
    QTabWidget* centralTabs_ = nullptr;
    RunBanner* banner_ = nullptr;
    bool hardwareConfirmed_ = false;
    // A rig's start under way (LoopBridge::isStarting): its record, the busy indicator.
    std::unique_ptr<session::RunRecord> pendingRun_;
    QProgressBar* connectingBar_ = nullptr;  // busy: a rig connecting, a sweep point loading
    void showConnecting(bool on);
    void showBusy(const QString& text);  // empty: hide
    // Where every rig run is recorded at full rate: the setting recordings/folder, by default
    // the application's data folder + /recordings; a new rig-run-DATE-TIME.mat in it, or empty
    // (after the error dialog) when the folder cannot be made.
    QString hardwareRecordingPath();
    // The sweep point being re-run (loadSweepRun): its worker, joined when its result is taken
    // on the GUI thread (finishSweepLoad) or by the destructor.
    std::thread sweepLoad_;
    std::atomic<bool> sweepLoadStop_{false};  // the window closes: the loading point's run ends
    void finishSweepLoad(std::shared_ptr<session::RunRecord> run, double alpha, bool asOverlay, QString error);
    void onRigStarted();
    void onRigStartFailed(const QString& message);
    void refuseStart(const QString& message, bool unavailable);
    void finishStart(std::unique_ptr<session::RunRecord> run);
    // The run being started (inside bridge_->begin(), or while a rig connects): the machine's
    // events are its own before it joins the history.
    session::RunRecord* startingRun_ = nullptr;
    bool realtimeReported_ = false;  // the live run's refused real-time request was named
    // The live run's last shadow-twin alarm: a trip within kTwinCauseWindow_s after it names it.
    static constexpr double kTwinCauseWindow_s = 5.0;
    double lastTwinAlarm_s_ = std::numeric_limits<double>::quiet_NaN();
    QString lastTwinAlarmText_;
    QComboBox* backendBox_ = nullptr;
    QComboBox* speedBox_ = nullptr;
    ElidedLabel* backendLabel_ = nullptr;
    ElidedLabel* stateLabel_ = nullptr;
    ElidedLabel* twinLabel_ = nullptr;  // the last twin alarm of the live run (hidden: none)
    QLabel* timeLabel_ = nullptr;
    QLabel* rtfLabel_ = nullptr;
    ElidedLabel* loopLabel_ = nullptr;
    QAction* startAct_ = nullptr;
    QAction* pauseAct_ = nullptr;
    QAction* stopAct_ = nullptr;
    QAction* resetAct_ = nullptr;
    QAction* stepAct_ = nullptr;
    QAction* estopAct_ = nullptr;
    QAction* rearmAct_ = nullptr;
    QAction* exportAct_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    HelpBrowser* help_ = nullptr;
    QPointer<AboutDialog> about_;
    QPointer<CalibrateDialog> calibrate_;  // a child: destroyed (its fit stopped) with the window

    nlohmann::json experimentSpec_;
    experiment::Experiment experiment_;
    model::ParameterSet params_;
    control::ControllerKind controller_ = control::ControllerKind::Absmc;
    QString backendUrl_ = "sim";
    session::RigConnection rig_;
    double speed_ = 1.0;
    double breakpoint_s_ = std::numeric_limits<double>::infinity();
    std::vector<session::ParameterEvent> events_;
    std::uint64_t submitted_ = 0;  // snapshot versions submitted to the current run
    bool discardOnClose_ = false;
    QString lastError_;
    QString currentSetupPath_;
    QString setupOrigin_;  // where the setup's parameters came from: "the last session", a file name, or empty
};

}  // namespace ehss::ui
