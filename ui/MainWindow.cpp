#include "MainWindow.h"
#include "ParameterUndo.h"

#include <QResizeEvent>

#include <QTimer>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QToolBar>
#include <QUrl>
#include <QVBoxLayout>
#include <algorithm>

#include "AlphaExplorer.h"
#include "BackendSettings.h"
#include "CalibrateDialog.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "EventLog.h"
#include "HelpBrowser.h"
#include "LoopBridge.h"
#include "RunActions.h"
#include "RunBanner.h"
#include "RunExporter.h"
#include "RunLibrary.h"
#include "RunsPanel.h"
#include "SetupController.h"
#include "SetupFiles.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "SweepLoader.h"
#include "TripDisplay.h"
#include "TuningPanel.h"
#include "TwinCommissioning.h"
#include "WindowMessages.h"

static void initEhssResources() { Q_INIT_RESOURCE(ehss_lab); }

namespace ehss::ui {

namespace {
namespace keys {
const char* kGeometry = "window/geometry";
const char* kState = "window/state";
const char* kChartWindow = "charts/window_s";
const char* kChartsShown = "charts/shown";  // chart names, default ChartsPanel::defaultShownCharts()
}  // namespace keys
}  // namespace

MainWindow::MainWindow(QSettings* settings, QWidget* parent) : QMainWindow(parent), settings_(settings) {
    initEhssResources();
    setObjectName("mainWindow");
    setWindowTitle(tr("EHSS Lab — energy-saving electro-hydraulic servo"));
    setWindowIcon(QIcon(":/icons/ehss-lab.svg"));
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);
    WindowParts& p = parts_;
    p.window = this;
    p.settings = settings;
    p.bridge = new LoopBridge(this);
    p.charts = new ChartsPanel;
    p.explorer = new AlphaExplorer;
    p.setup = new SetupPanel;
    p.tuning = new TuningPanel;
    p.energy = new EnergyPanel;
    p.runsPanel = new RunsPanel;
    p.banner = new RunBanner;
    // The parts; each connects to the bridge itself (in this order: an event of the run state
    // machine is logged before the banner shows it).
    p.messages = new WindowMessages(this, settings);
    p.library = new RunLibrary(p, this);
    p.log = new EventLog(p, this);
    p.status = new StatusView(p, statusBar());
    p.trips = new TripDisplay(p, p.status->twinLabel(), this);
    p.exporter = new RunExporter(p, this);
    p.sweep = new SweepLoader(p, this);
    p.actions = new RunActions(p, this);
    p.control = new RunController(p, this);
    p.backend = new BackendSettings(p, this);
    p.setupCtl = new SetupController(p, this);
    p.setupFiles = new SetupFiles(p, this);
    p.twin = new TwinCommissioning(p, this);
    buildDocks();
    buildActions();
    connect(p.banner, &RunBanner::rearmRequested, p.actions->rearm(), &QAction::trigger);
    connect(p.control, &RunController::runStateChanged, this, &MainWindow::runStateChanged);
    connect(p.setupCtl, &SetupController::parameterApplied, this, &MainWindow::parameterApplied);
    connect(p.messages, &WindowMessages::errorShown, this, &MainWindow::errorShown);
    connect(p.sweep, &SweepLoader::loaded, this, &MainWindow::sweepRunLoaded);

    // Ready to run: harmonic, ABSMC, all three supplies, simulated backend.
    session::Setup defaults;
    applySetup(defaults, tr("defaults"));
    restoreSettings();
    p.library->displayRun(nullptr);
    p.actions->update();
    p.status->update();
    // Ctrl+E and friends while a value box has focus (eventFilter).
    qApp->installEventFilter(this);
}

MainWindow::~MainWindow() {
    // A sweep point still loading: its worker owns its run; stop it at its next tick and wait.
    parts_.sweep->stop();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* e) {
    // The banner's height comes out of the charts' minimum (they scroll) rather than making the
    // window taller than the screen or the charts overlap.
    RunBanner* banner = parts_.banner;
    if (watched == banner && (e->type() == QEvent::Show || e->type() == QEvent::Hide || e->type() == QEvent::Resize)) {
        parts_.charts->yieldHeight(banner->isVisible() ? banner->height() : 0);
    }
    // A QLineEdit claims Ctrl+E (end of line, emacs style) through ShortcutOverride, so the
    // export shortcut would never fire from a tuning box or the table's editor. For the
    // window's own run shortcuts the override is declined: the shortcut wins, the box keeps
    // its text.
    if (e->type() == QEvent::ShortcutOverride) {
        // In the user guide Esc closes the guide: the emergency stop declines it there (the
        // key goes to the guide as a key press).
        if (auto* w = qobject_cast<QWidget*>(watched); w && help_ && w->window() == help_ &&
                                                       static_cast<QKeyEvent*>(e)->key() == Qt::Key_Escape) {
            e->accept();
            return false;
        }
        auto* edit = qobject_cast<QLineEdit*>(watched);
        if (edit && isAncestorOf(edit)) {
            const QKeySequence pressed(static_cast<QKeyEvent*>(e)->keyCombination());
            for (const QAction* a : {exportAct_}) {
                if (a && a->isEnabled() && a->shortcut() == pressed) {
                    e->ignore();
                    return true;
                }
            }
        }
    }
    return QMainWindow::eventFilter(watched, e);
}

void MainWindow::buildDocks() {
    auto dock = [this](const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
        addDockWidget(area, d);
        return d;
    };
    // Centre: the live charts, and the alpha explorer as a second page (it needs room).
    auto* tabs = parts_.centralTabs = new QTabWidget;
    tabs->setObjectName("centralTabs");
    tabs->setDocumentMode(true);
    tabs->addTab(parts_.charts, tr("Live charts"));
    // The explorer scrolls when the window is short (it needs ~480 px; 1024x700 must fit).
    auto* explorerScroll = new QScrollArea;
    explorerScroll->setObjectName("explorerScroll");
    explorerScroll->setWidget(parts_.explorer);
    explorerScroll->setWidgetResizable(true);
    explorerScroll->setFrameShape(QFrame::NoFrame);
    tabs->addTab(explorerScroll, tr("Alpha explorer"));
    // The runs table needs the width, not more height under the charts.
    tabs->addTab(parts_.runsPanel, tr("Runs"));
    // The banner above the pages: a trip nobody can miss, and the approach / hold of a rig.
    auto* centre = new QWidget;
    auto* centreLayout = new QVBoxLayout(centre);
    centreLayout->setContentsMargins(0, 0, 0, 0);
    centreLayout->setSpacing(0);
    centreLayout->addWidget(parts_.banner);
    centreLayout->addWidget(tabs, 1);
    setCentralWidget(centre);
    auto* dSetup = dock(tr("Setup"), "dockSetup", parts_.setup, Qt::LeftDockWidgetArea);
    auto* dTune = dock(tr("Live tuning"), "dockTuning", parts_.tuning, Qt::RightDockWidgetArea);
    auto* dAll = dock(tr("All parameters"), "dockAllParameters", parts_.tuning->allParametersWidget(), Qt::RightDockWidgetArea);
    auto* dLog = dock(tr("Event log"), "dockEvents", parts_.log->widget(), Qt::RightDockWidgetArea);
    auto* dEnergy = dock(tr("Energy comparison"), "dockEnergy", parts_.energy, Qt::BottomDockWidgetArea);

    splitDockWidget(dTune, dLog, Qt::Vertical);
    tabifyDockWidget(dTune, dAll);
    // QMainWindow elides dock tab titles when their column is narrower than the tabs (the
    // German ones at the first-start size): keep the column as wide as both tab titles.
    const int tabFrame = style()->pixelMetric(QStyle::PM_TabBarTabHSpace);
    int tabsWidth = 0;
    for (const QDockWidget* d : {dTune, dAll}) {
        tabsWidth += fontMetrics().size(Qt::TextShowMnemonic, d->windowTitle()).width() + tabFrame;
    }
    dTune->setMinimumWidth(std::max(dTune->minimumSizeHint().width(), tabsWidth));
    dTune->raise();
    // The energy comparison spans under the setup column; the right column runs full height.
    setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    resizeDocks({dSetup}, {240}, Qt::Horizontal);
    resizeDocks({dTune}, {350}, Qt::Horizontal);  // one-line tuning rows at the default size
    resizeDocks({dEnergy}, {210}, Qt::Vertical);
    resizeDocks({dTune, dLog}, {520, 200}, Qt::Vertical);
    viewMenu_ = new QMenu(tr("&View"), this);
    for (auto* d : {dSetup, dTune, dAll, dLog, dEnergy}) viewMenu_->addAction(d->toggleViewAction());
    viewMenu_->addSeparator();
    viewMenu_->addMenu(parts_.charts->chartMenu());
    auto* fullRes = viewMenu_->addAction(tr("Full-resolution &history…"), this, [this] {
        bool ok = false;
        const double s = QInputDialog::getDouble(
            this, tr("Full-resolution history"),
            tr("Run time the charts keep at full resolution (older samples as a min/max history; the full "
               "rate of a rig run is in its recording). From the next run:"),
            fullResolutionWindow_s(), kFullResolutionMin_s, kFullResolutionMax_s, 0, &ok);
        if (ok) setFullResolutionWindow_s(s);
    });
    fullRes->setObjectName("actionFullResolution");
}

void MainWindow::buildActions() {
    RunActions& actions = *parts_.actions;
    auto* tb = addToolBar(tr("Run"));
    tb->setObjectName("runToolBar");
    tb->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    for (QAction* a : actions.runGroup()) tb->addAction(a);
    tb->addSeparator();
    for (QAction* a : actions.safetyGroup()) tb->addAction(a);
    // Start becomes Resume: one width for both texts, so nothing right of it (the emergency
    // stop) ever moves.
    if (auto* b = tb->widgetForAction(actions.start())) {
        int w = 0;
        for (bool paused : {true, false}) {
            actions.start()->setText(RunActions::startText(paused));
            w = std::max(w, b->sizeHint().width());
        }
        b->setFixedWidth(w);
    }
    tb->addSeparator();
    tb->addWidget(new QLabel(tr(" Backend ")));
    tb->addWidget(parts_.backend->backendBox());
    auto* rigAct = tb->addAction(tr("Connection…"), this, [this] { openRigConnectionDialog(); });
    rigAct->setObjectName("rigConnectionAction");
    rigAct->setToolTip(tr("Rig connection: host, port, unit id, reply timeout, register map"));

    auto* file = menuBar()->addMenu(tr("&File"));
    parts_.setupFiles->addMenuEntries(file);
    // Where every rig run is recorded (setting recordings/folder); Calibrate's Add… starts there.
    auto* recordingsAct = file->addAction(tr("Open &recordings folder"), this, [this] {
        const QString dir = recordingsFolder();
        if (!QDir().mkpath(dir)) {
            parts_.messages->showError(tr("Recordings folder"),
                                       tr("The recordings folder %1 cannot be created (setting recordings/folder).").arg(dir));
        } else if (!QDesktopServices::openUrl(QUrl::fromLocalFile(dir))) {
            parts_.messages->showError(tr("Recordings folder"),
                                       tr("The recordings are in %1; no file manager could be started to show it.").arg(dir));
        }
    });
    recordingsAct->setObjectName("actionOpenRecordingsFolder");
    recordingsAct->setToolTip(tr("Show the folder the rig runs are recorded to in the file manager"));
    exportAct_ = parts_.exporter->addMenuEntries(file);
    file->addSeparator();
    auto* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);
    // Parameter edits undo and redo (Ctrl+Z, Ctrl+Shift+Z), whichever panel made them.
    auto* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(tuning()->undoHistory()->undoAction());
    edit->addAction(tuning()->undoHistory()->redoAction());
    auto* run = menuBar()->addMenu(tr("&Run"));
    for (QAction* a : actions.runGroup()) run->addAction(a);
    run->addSeparator();
    for (QAction* a : actions.safetyGroup()) run->addAction(a);
    run->addSeparator();
    auto* calibrate = run->addAction(tr("&Calibrate…"), this, [this] { openCalibrateDialog(); });
    auto* commission = run->addAction(tr("Commission &twin…"), this, [this] { parts_.twin->openDialog(); });
    commission->setObjectName("commissionTwinAction");
    commission->setToolTip(tr("The shadow twin's alarm thresholds from clean runs recorded on the rig in force"));
    calibrate->setObjectName("actionCalibrate");
    calibrate->setToolTip(tr("Fit plant and supply parameters to recordings and apply them to the model"));
    menuBar()->addMenu(viewMenu_);
    buildHelpMenu();
}

void MainWindow::resizeEvent(QResizeEvent* e) {
    QMainWindow::resizeEvent(e);
    if (e->oldSize().isValid() && e->size().width() >= e->oldSize().width()) return;  // (first show: check too)
    QTimer::singleShot(0, this, [this] {
        QWidget* centre = centralWidget();
        int deficit = centre ? charts()->sizeHint().width() - centre->width() : 0;
        for (const char* name : {"dockTuning", "dockSetup"}) {
            auto* d = findChild<QDockWidget*>(name);
            if (deficit <= 0 || !d || !d->isVisible() || d->isFloating()) continue;
            const int give = std::min(deficit, d->width() - d->minimumSizeHint().width());
            if (give <= 0) continue;
            resizeDocks({d}, {d->width() - give}, Qt::Horizontal);
            deficit -= give;
        }
    });
}

void MainWindow::closeEvent(QCloseEvent* e) {
    const QStringList unexported = parts_.exporter->unexportedRuns();
    if (!unexported.isEmpty() && !parts_.control->discardWithoutAsking()) {
        e->ignore();
        const session::RunRecord* shown = shownRun();
        auto quit = [this] {
            setDiscardOnClose(true);
            close();
        };
        // Each run that would be lost, by name: number, experiment, alpha, start time.
        parts_.messages->askDiscard(
            QStringLiteral("unsavedDialog"), tr("Unexported runs"),
            tr("%n run(s) of this session have not been exported:", "", static_cast<int>(unexported.size())) +
                QStringLiteral("\n\n• ") + unexported.join(QStringLiteral("\n• ")) + QStringLiteral("\n\n") +
                tr("Export the shown run before quitting?"),
            quit,
            shown && shown->hasSamples()
                ? std::function<void()>([this, quit] { parts_.exporter->askExportShown(tr("Export run"), quit); })
                : std::function<void()>());
        return;
    }
    parts_.bridge->stop();
    saveSettings();
    e->accept();
}

void MainWindow::saveSettings() {
    settings_->setValue(keys::kGeometry, saveGeometry());
    settings_->setValue(keys::kState, saveState());
    parts_.setupFiles->saveLastSetup();
    settings_->setValue(keys::kChartWindow, parts_.charts->window());
    settings_->sync();
}

void MainWindow::restoreSettings() {
    if (!restoreGeometry(settings_->value(keys::kGeometry).toByteArray()) && screen()) {
        // First launch: the natural size, but never larger than the screen (status bar visible).
        const QRect avail = screen()->availableGeometry();
        const QSize hint = sizeHint();
        resize(std::min(hint.width(), avail.width()), std::min(hint.height(), avail.height()));
    }
    restoreState(settings_->value(keys::kState).toByteArray());
    ChartsPanel* charts = parts_.charts;
    charts->setWindow(settings_->value(keys::kChartWindow, 20.0).toDouble());
    charts->setShownCharts(settings_->value(keys::kChartsShown, ChartsPanel::defaultShownCharts()).toStringList());
    connect(charts, &ChartsPanel::shownChartsChanged, this,
            [this, charts] { settings_->setValue(keys::kChartsShown, charts->shownCharts()); });
    parts_.setupFiles->restoreLastSetup();
}

CalibrateDialog* MainWindow::calibrateDialog() const { return calibrate_; }

CalibrateDialog* MainWindow::openCalibrateDialog() {
    if (!calibrate_) calibrate_ = new CalibrateDialog(this);
    calibrate_->show();
    calibrate_->raise();
    calibrate_->activateWindow();
    return calibrate_;
}

// The public API, forwarded to the part that owns it.
bool MainWindow::startRun() { return parts_.control->startRun(); }
void MainWindow::confirmHardwareStart() { parts_.control->confirmHardwareStart(); }
void MainWindow::pauseRun() { parts_.control->pauseRun(); }
void MainWindow::stopRun() { parts_.control->stopRun(); }
void MainWindow::resetRun() { parts_.control->resetRun(); }
void MainWindow::stepRun() { parts_.control->stepRun(); }
void MainWindow::setBreakpoint(double t_s) { parts_.control->setBreakpoint(t_s); }
void MainWindow::setDiscardOnClose(bool discard) { parts_.control->setDiscardWithoutAsking(discard); }
QString MainWindow::recordingsFolder() const { return parts_.control->recordingsFolder(); }
double MainWindow::fullResolutionWindow_s() const { return parts_.control->fullResolutionWindow_s(); }
bool MainWindow::setFullResolutionWindow_s(double seconds) { return parts_.control->setFullResolutionWindow_s(seconds); }
void MainWindow::setSpeed(double speed) { parts_.setupCtl->setSpeed(speed); }
bool MainWindow::setBackendUrl(const QString& url) { return parts_.backend->setUrl(url); }
QStringList MainWindow::recentBackends() const { return parts_.backend->recentBackends(); }
QString MainWindow::backendUrl() const { return parts_.backend->url(); }
bool MainWindow::setRigConnection(const session::RigConnection& c) { return parts_.backend->setRigConnection(c); }
const session::RigConnection& MainWindow::rigConnection() const { return parts_.backend->rig(); }
RigConnectionDialog* MainWindow::openRigConnectionDialog() { return parts_.backend->openRigConnectionDialog(); }
bool MainWindow::selectExperiment(const QString& nameOrPath) { return parts_.setupCtl->selectExperiment(nameOrPath); }
bool MainWindow::selectController(const QString& name) { return parts_.setupCtl->selectController(name); }
bool MainWindow::loadSetupFile(const QString& path) { return parts_.setupFiles->loadSetupFile(path); }
bool MainWindow::saveSetupFile(const QString& path) { return parts_.setupFiles->saveSetupFile(path); }
session::Setup MainWindow::currentSetup() const { return parts_.setupCtl->currentSetup(); }
bool MainWindow::applySetup(const session::Setup& s, const QString& source) { return parts_.setupCtl->applySetup(s, source); }
const experiment::Experiment& MainWindow::experiment() const { return parts_.setupCtl->experiment(); }
const model::ParameterSet& MainWindow::parameters() const { return parts_.setupCtl->parameters(); }
const std::vector<session::ParameterEvent>& MainWindow::events() const { return parts_.setupCtl->events(); }
bool MainWindow::applyFittedParameters(const std::vector<std::pair<std::string, double>>& values, const QString& source) {
    return parts_.setupCtl->applyFittedParameters(values, source);
}
bool MainWindow::loadParameterFile(const QString& path) { return parts_.setupCtl->loadParameterFile(path); }
bool MainWindow::exportCsv(const QString& path) { return parts_.exporter->exportShown(path); }
bool MainWindow::exportRun(int runId, const QString& path) { return parts_.exporter->exportRun(runId, path); }
bool MainWindow::exportChart(int chart, const QString& path, double scale) {
    return parts_.exporter->exportChart(chart, path, scale);
}
std::vector<double> MainWindow::chartExportScales() { return RunExporter::chartExportScales(); }
const session::RunHistory& MainWindow::runs() const { return parts_.library->runs(); }
const session::RunRecord* MainWindow::shownRun() const { return parts_.library->shownRun(); }
bool MainWindow::showRun(int runId) { return parts_.library->showRun(runId); }
bool MainWindow::overlayRun(int runId) { return parts_.library->overlayRun(runId); }
const session::SampleStore& MainWindow::store() const { return parts_.library->store(); }
void MainWindow::redrawNow() { parts_.library->redrawNow(); }
bool MainWindow::hasUnsavedRecording() const { return parts_.library->runs().unexportedCount() > 0; }
void MainWindow::logEvent(const QString& kind, const QString& text, double t_s) { parts_.log->logEvent(kind, text, t_s); }
QStringList MainWindow::eventLogLines() const { return parts_.log->lines(); }
QFileDialog* MainWindow::askForFile(const QString& kind, const QString& title, const QString& name,
                                    const QString& filter, bool save, std::function<void(const QString&)> done) {
    return parts_.messages->askForFile(kind, title, name, filter, save, std::move(done));
}
QString MainWindow::dialogFolder(const QString& kind) const { return parts_.messages->dialogFolder(kind); }
QString MainWindow::lastError() const { return parts_.messages->lastError(); }
bool MainWindow::loadSweepRun(double alpha, bool asOverlay) { return parts_.sweep->load(alpha, asOverlay); }
bool MainWindow::isLoadingSweepRun() const { return parts_.sweep->isLoading(); }

}  // namespace ehss::ui
