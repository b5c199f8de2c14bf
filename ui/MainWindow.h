#pragma once
// The operator and student console: toolbar (start/pause/stop/reset/step, speed, backend),
// live charts in the centre, setup and event log on the left, tuning / all parameters / alpha
// explorer on the right, the energy comparison and the runs below. The loop runs on its own
// thread (LoopBridge); this window only ever drains, draws and submits parameter snapshots.
//
// Every run (live, hardware, a sweep point) is a RunRecord in the history (the last 10): the
// charts, the energy panel and exports show one of them with its own parameters, setup and
// events, whatever the setup has become since. The window composes its parts (WindowParts.h:
// run control, the run history, exports, the event log, the status bar, the trip display, the
// setup); it builds the docks, menus and toolbar and forwards its public API to them.
#include <QMainWindow>
#include <QPointer>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "RunController.h"
#include "WindowParts.h"
#include "session/RunHistory.h"
#include "session/SampleStore.h"
#include "session/SetupFile.h"
#include "experiment/ExperimentRunner.h"

class QAction;
class QFileDialog;
class QMenu;
class QSettings;

namespace ehss::ui {

class AboutDialog;
class AlphaExplorer;
class CalibrateDialog;
class ChartsPanel;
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
    void confirmHardwareStart();
    RunBanner* banner() const { return parts_.banner; }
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
    void setBreakpoint(double t_s);
    QString backendUrl() const;
    // Register map, reply timeout and unit id of a modbus backend; false (error dialog, the
    // previous settings kept) if a field is out of range or the map does not load.
    bool setRigConnection(const session::RigConnection& connection);
    const session::RigConnection& rigConnection() const;
    // Opens the rig connection dialog (window-modal, returns at once); OK applies it.
    RigConnectionDialog* openRigConnectionDialog();

    // Setup. Errors open an error dialog (objectName "errorDialog") and leave the setup as it was.
    bool selectExperiment(const QString& nameOrPath);
    bool selectController(const QString& name);
    bool loadSetupFile(const QString& path);
    bool saveSetupFile(const QString& path);
    session::Setup currentSetup() const;
    bool applySetup(const session::Setup& s, const QString& source);
    const experiment::Experiment& experiment() const;
    const model::ParameterSet& parameters() const;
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
    // message if there is no run with samples. The File menu's dialogs offer a name with the
    // run's experiment, alpha, number and start time (RunExporter::defaultFileName).
    bool exportCsv(const QString& path);
    bool exportRun(int runId, const QString& path);
    // scale: 1, 2 or 4 times the on-screen resolution (chartExportScales(), the menu's entries).
    bool exportChart(int chart, const QString& path, double scale = 1.0);
    static std::vector<double> chartExportScales();

    // The runs of the session; one is shown (charts, energy), another may be overlaid.
    const session::RunHistory& runs() const;
    const session::RunRecord* shownRun() const;
    bool showRun(int runId);     // refused while a live run is active
    bool overlayRun(int runId);  // 0: no overlay
    RunsPanel* runsPanel() const { return parts_.runsPanel; }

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
    static constexpr double kFullResolutionMin_s = RunController::kFullResolutionMin_s;
    static constexpr double kFullResolutionMax_s = RunController::kFullResolutionMax_s;
    double fullResolutionWindow_s() const;
    bool setFullResolutionWindow_s(double seconds);
    bool isLoadingSweepRun() const;

    bool hasUnsavedRecording() const;
    // Quit with unexported runs asks first (dialog "unsavedDialog", naming each such run: its
    // number, experiment, alpha and start time; Save exports the shown run); true: never asks
    // (neither does Reset).
    void setDiscardOnClose(bool discard);
    QString lastError() const;
    const std::vector<session::ParameterEvent>& events() const;

    ChartsPanel* charts() const { return parts_.charts; }
    EnergyPanel* energy() const { return parts_.energy; }
    TuningPanel* tuning() const { return parts_.tuning; }
    AlphaExplorer* explorer() const { return parts_.explorer; }
    SetupPanel* setupPanel() const { return parts_.setup; }
    LoopBridge* bridge() const { return parts_.bridge; }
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
    // A narrower window takes the width from the side docks (down to their minimum) before the
    // charts get less than their row needs (QMainWindow alone shrinks the centre first).
    void resizeEvent(QResizeEvent* e) override;
    // Lets the window's own shortcuts (Ctrl+E) win over a focused value box's editing keys.
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    void buildDocks();
    void buildActions();
    void buildHelpMenu();
    // A context-menu action "Help: <title>" on panel (and its children that have no menu of
    // their own) opening page.
    void addContextHelp(QWidget* panel, const QString& page);
    void saveSettings();
    void restoreSettings();

    QSettings* settings_;
    WindowParts parts_;
    QAction* exportAct_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    HelpBrowser* help_ = nullptr;
    QPointer<AboutDialog> about_;
    QPointer<CalibrateDialog> calibrate_;  // a child: destroyed (its fit stopped) with the window
};

}  // namespace ehss::ui
