#pragma once
// The parts of the main window and who owns what (MainWindow composes them; each class header
// says which parts it reads). The panels are widgets; the others own one responsibility each
// and observe the run state machine through the LoopBridge's runEvent() / stateChanged():
//
//   WindowMessages   error dialogs, status-bar messages, file dialogs, the discard question
//   EventLog         the event log: its lines, the dock's list, logEvent()
//   StatusView       the status bar's labels and the busy bar
//   TripDisplay      the banner (trip, approach, hold) and the shadow twin's alarms
//   RunLibrary       the run history: which run is shown or overlaid, its display, the chart redraws
//   RunExporter      exports of runs and charts, their default names, the quit question's text
//   SweepLoader      an alpha-explorer point re-run as a run on a worker thread
//   RunActions       the run toolbar's actions and what the run state enables
//   RunController    start / pause / step / stop / reset, a rig's connect, its recording
//   BackendSettings  the backend URL, the rig connection, the backend box, recent connections
//   SetupController  experiment, controller, parameters and their edits, the setup dock's offers
//   SetupFiles       setup files, recent setups, the last session's setup
//   TwinCommissioning  the shadow twin's baseline per rig, the commissioning dialog
//
// Filled by MainWindow before any part is used; a part never outlives the window.
class QMainWindow;
class QSettings;
class QTabWidget;

namespace ehss::ui {

class AlphaExplorer;
class BackendSettings;
class ChartsPanel;
class EnergyPanel;
class EventLog;
class LoopBridge;
class RunActions;
class RunBanner;
class RunController;
class RunExporter;
class RunLibrary;
class RunsPanel;
class SetupController;
class SetupFiles;
class SetupPanel;
class StatusView;
class SweepLoader;
class TripDisplay;
class TuningPanel;
class TwinCommissioning;
class WindowMessages;

struct WindowParts {
    QMainWindow* window = nullptr;
    QSettings* settings = nullptr;
    LoopBridge* bridge = nullptr;
    // Widgets.
    ChartsPanel* charts = nullptr;
    EnergyPanel* energy = nullptr;
    TuningPanel* tuning = nullptr;
    AlphaExplorer* explorer = nullptr;
    SetupPanel* setup = nullptr;
    RunsPanel* runsPanel = nullptr;
    QTabWidget* centralTabs = nullptr;
    RunBanner* banner = nullptr;
    // Responsibilities.
    WindowMessages* messages = nullptr;
    EventLog* log = nullptr;
    StatusView* status = nullptr;
    TripDisplay* trips = nullptr;
    RunLibrary* library = nullptr;
    RunExporter* exporter = nullptr;
    SweepLoader* sweep = nullptr;
    RunActions* actions = nullptr;
    RunController* control = nullptr;
    BackendSettings* backend = nullptr;
    SetupController* setupCtl = nullptr;
    SetupFiles* setupFiles = nullptr;
    TwinCommissioning* twin = nullptr;
};

}  // namespace ehss::ui
