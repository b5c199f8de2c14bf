#include "MainWindow.h"

#include <QAction>
#include <cstring>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLineEdit>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QToolBar>
#include <QUrl>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "AlphaExplorer.h"
#include "CalibrateDialog.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "HelpBrowser.h"
#include "LoopBridge.h"
#include "RigConnectionDialog.h"
#include "RunBanner.h"
#include "ElidedLabel.h"
#include "RunsPanel.h"
#include "SetupPanel.h"
#include "TuningPanel.h"

static void initEhssResources() { Q_INIT_RESOURCE(ehss_lab); }

namespace ehss::ui {

namespace {

QString us(double s) { return QString::number(s * 1e6, 'f', 0) + QStringLiteral(" µs"); }
}  // namespace

MainWindow::MainWindow(QSettings* settings, QWidget* parent) : QMainWindow(parent), settings_(settings) {
    initEhssResources();
    setObjectName("mainWindow");
    setWindowTitle(tr("EHSS Lab — energy-saving electro-hydraulic servo"));
    setWindowIcon(QIcon(":/icons/ehss-lab.svg"));
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);
    bridge_ = new LoopBridge(this);
    charts_ = new ChartsPanel;
    charts_->setStore(&idleStore_);
    explorer_ = new AlphaExplorer;
    buildDocks();
    buildActions();
    connect(banner_, &RunBanner::rearmRequested, rearmAct_, &QAction::trigger);
    buildStatusBar();

    connect(bridge_, &LoopBridge::batchArrived, this, [this](int) { onBatch(); });
    connect(bridge_, &LoopBridge::parametersApplied, this, &MainWindow::onApplied);
    connect(bridge_, &LoopBridge::stateChanged, this, &MainWindow::onRunStateChanged);
    connect(bridge_, &LoopBridge::statusUpdated, this, &MainWindow::updateStatus);
    connect(bridge_, &LoopBridge::runEnded, this, &MainWindow::onRunEnded);
    connect(bridge_, &LoopBridge::runEvent, this, &MainWindow::onRunEvent);
    connect(bridge_, &LoopBridge::twinAlarm, this, &MainWindow::onTwinAlarm);
    connect(bridge_, &LoopBridge::started, this, &MainWindow::onRigStarted);
    connect(bridge_, &LoopBridge::startFailed, this, &MainWindow::onRigStartFailed);
    connect(runsPanel_, &RunsPanel::showRequested, this, &MainWindow::showRun);
    connect(runsPanel_, &RunsPanel::overlayRequested, this, &MainWindow::overlayRun);
    connect(runsPanel_, &RunsPanel::overlayCleared, this, [this] { overlayRun(0); });
    connect(tuning_, &TuningPanel::parameterEdited, this, &MainWindow::onParameterEdited);
    connect(tuning_, &TuningPanel::parameterEdited, this, &MainWindow::showSetupState);  // after the edit
    connect(setup_, &SetupPanel::restoreRequested, this, &MainWindow::restoreOfferedValues);
    connect(setup_, &SetupPanel::experimentChanged, this, &MainWindow::onExperimentChanged);
    connect(setup_, &SetupPanel::controllerChanged, this, &MainWindow::onControllerChanged);
    connect(setup_, &SetupPanel::speedChanged, this, [this](double s) { setSpeed(s); });
    connect(setup_, &SetupPanel::profileChanged, this, [this] {
        try {
            applyPlantProfile(params_, setup_->profile());
        } catch (const std::exception& e) {
            showError(tr("Profile"), QString::fromStdString(e.what()));
            return;
        }
        tuning_->setParameters(params_);
        tuning_->setDefaults(experimentDefaults());
        showSetupState();
        statusBar()->showMessage(tr("plant profile: %1").arg(QString::fromStdString(setup_->profile())), 5000);
    });
    connect(explorer_, &AlphaExplorer::loadRequested, this, [this](double a, bool ov) { loadSweepRun(a, ov); });
    explorer_->setConfigProvider([this] { return runnerConfig(); });
    connect(explorer_, &AlphaExplorer::experimentRequested, this, [this](const QString& id) {
        if (selectExperiment(id)) explorer_->startSweep();
    });

    // Ready to run: harmonic, ABSMC, all three supplies, simulated backend.
    session::Setup defaults;
    applySetup(defaults, tr("defaults"));
    restoreSettings();
    displayRun(nullptr);
    updateActions();
    updateStatus();
    // Ctrl+E and friends while a value box has focus (eventFilter).
    qApp->installEventFilter(this);
}

MainWindow::~MainWindow() {
    // A sweep point still loading: its worker owns its run; stop it at its next tick and wait.
    sweepLoadStop_ = true;
    if (sweepLoad_.joinable()) sweepLoad_.join();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* e) {
    // The banner's height comes out of the charts' minimum (they scroll) rather than making the
    // window taller than the screen or the charts overlap.
    if (watched == banner_ && (e->type() == QEvent::Show || e->type() == QEvent::Hide || e->type() == QEvent::Resize)) {
        charts_->yieldHeight(banner_->isVisible() ? banner_->height() : 0);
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
    setup_ = new SetupPanel;
    tuning_ = new TuningPanel;
    energy_ = new EnergyPanel;
    eventLog_ = new QListWidget;
    eventLog_->setObjectName("eventLog");
    // Readable at the dock's width: lines wrap (the full line is also the item's tooltip).
    eventLog_->setWordWrap(true);
    eventLog_->setTextElideMode(Qt::ElideNone);
    eventLog_->setResizeMode(QListView::Adjust);
    eventLog_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    auto dock = [this](const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
        addDockWidget(area, d);
        return d;
    };
    // Centre: the live charts, and the alpha explorer as a second page (it needs room).
    centralTabs_ = new QTabWidget;
    centralTabs_->setObjectName("centralTabs");
    centralTabs_->setDocumentMode(true);
    centralTabs_->addTab(charts_, tr("Live charts"));
    // The explorer scrolls when the window is short (it needs ~480 px; 1024x700 must fit).
    auto* explorerScroll = new QScrollArea;
    explorerScroll->setObjectName("explorerScroll");
    explorerScroll->setWidget(explorer_);
    explorerScroll->setWidgetResizable(true);
    explorerScroll->setFrameShape(QFrame::NoFrame);
    centralTabs_->addTab(explorerScroll, tr("Alpha explorer"));
    // The runs table needs the width, not more height under the charts.
    runsPanel_ = new RunsPanel;
    centralTabs_->addTab(runsPanel_, tr("Runs"));
    // The banner above the pages: a trip nobody can miss, and the approach / hold of a rig.
    banner_ = new RunBanner;
    auto* centre = new QWidget;
    auto* centreLayout = new QVBoxLayout(centre);
    centreLayout->setContentsMargins(0, 0, 0, 0);
    centreLayout->setSpacing(0);
    centreLayout->addWidget(banner_);
    centreLayout->addWidget(centralTabs_, 1);
    setCentralWidget(centre);
    auto* dSetup = dock(tr("Setup"), "dockSetup", setup_, Qt::LeftDockWidgetArea);
    auto* dTune = dock(tr("Live tuning"), "dockTuning", tuning_, Qt::RightDockWidgetArea);
    auto* dAll = dock(tr("All parameters"), "dockAllParameters", tuning_->allParametersWidget(), Qt::RightDockWidgetArea);
    auto* dLog = dock(tr("Event log"), "dockEvents", eventLog_, Qt::RightDockWidgetArea);
    auto* dEnergy = dock(tr("Energy comparison"), "dockEnergy", energy_, Qt::BottomDockWidgetArea);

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
    viewMenu_->addMenu(charts_->chartMenu());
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
    auto* st = style();
    startAct_ = new QAction(st->standardIcon(QStyle::SP_MediaPlay), tr("&Start"), this);
    startAct_->setObjectName("actionStart");
    startAct_->setShortcut(Qt::Key_F5);
    startAct_->setToolTip(tr("Start or resume the run (F5)"));
    pauseAct_ = new QAction(st->standardIcon(QStyle::SP_MediaPause), tr("&Pause"), this);
    pauseAct_->setObjectName("actionPause");
    pauseAct_->setShortcut(Qt::Key_F6);
    pauseAct_->setToolTip(tr("Pause the run, or resume a paused one; the charts keep what was recorded (F6)"));
    stepAct_ = new QAction(st->standardIcon(QStyle::SP_MediaSeekForward), tr("S&tep"), this);
    stepAct_->setObjectName("actionStep");
    stepAct_->setShortcut(Qt::Key_F10);
    stepAct_->setToolTip(tr("One control tick while paused (F10)"));
    stopAct_ = new QAction(st->standardIcon(QStyle::SP_MediaStop), tr("St&op"), this);
    stopAct_->setObjectName("actionStop");
    stopAct_->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_F5));
    stopAct_->setToolTip(tr("Stop the run, safe output (Shift+F5)"));
    resetAct_ = new QAction(st->standardIcon(QStyle::SP_BrowserReload), tr("&Reset"), this);
    resetAct_->setObjectName("actionReset");
    resetAct_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    resetAct_->setToolTip(tr("Discard the run and get ready for a new one (Ctrl+R)"));
    estopAct_ = new QAction(st->standardIcon(QStyle::SP_BrowserStop), tr("&Emergency stop"), this);
    estopAct_->setObjectName("actionEmergencyStop");
    estopAct_->setShortcut(Qt::Key_Escape);
    // Esc from every window of the console but the user guide (there it closes the guide:
    // eventFilter).
    estopAct_->setShortcutContext(Qt::ApplicationShortcut);
    estopAct_->setToolTip(tr("Safe output now: valve centred, PRV to minimum, enable off; latches (Esc)"));
    rearmAct_ = new QAction(st->standardIcon(QStyle::SP_DialogResetButton), tr("Re-&arm"), this);
    rearmAct_->setObjectName("actionRearm");
    rearmAct_->setToolTip(tr("Acknowledge a trip or emergency stop: a tripped run ends, the next run can start"));
    // Both are logged by the run state machine (onRunEvent), in every state.
    connect(estopAct_, &QAction::triggered, this, [this] {
        bridge_->emergencyStop();
        statusBar()->showMessage(tr("EMERGENCY STOP: safe output latched; Re-arm acknowledges it"), 10000);
        updateActions();
        updateStatus();
    });
    connect(rearmAct_, &QAction::triggered, this, [this] {
        const QString why = bridge_->rearm();
        if (!why.isEmpty()) statusBar()->showMessage(tr("Re-arm: %1").arg(why), 8000);
        updateActions();
    });
    connect(startAct_, &QAction::triggered, this, [this] { startRun(); });
    connect(pauseAct_, &QAction::triggered, this, &MainWindow::pauseRun);
    connect(stepAct_, &QAction::triggered, this, &MainWindow::stepRun);
    connect(stopAct_, &QAction::triggered, this, &MainWindow::stopRun);
    connect(resetAct_, &QAction::triggered, this, &MainWindow::resetRun);

    auto* tb = addToolBar(tr("Run"));
    tb->setObjectName("runToolBar");
    tb->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    tb->addAction(startAct_);
    tb->addAction(pauseAct_);
    tb->addAction(stepAct_);
    tb->addAction(stopAct_);
    tb->addAction(resetAct_);
    tb->addSeparator();
    tb->addAction(estopAct_);
    tb->addAction(rearmAct_);
    // Start becomes Resume: one width for both texts, so nothing right of it (the emergency
    // stop) ever moves.
    if (auto* b = tb->widgetForAction(startAct_)) {
        int w = 0;
        for (const QString& t : {tr("&Resume"), tr("&Start")}) {
            startAct_->setText(t);
            w = std::max(w, b->sizeHint().width());
        }
        b->setFixedWidth(w);
    }
    tb->addSeparator();
    tb->addWidget(new QLabel(tr(" Backend ")));
    backendBox_ = new QComboBox;
    backendBox_->setObjectName("backendBox");
    backendBox_->setEditable(true);
    backendBox_->setMinimumWidth(200);
    backendBox_->setInsertPolicy(QComboBox::NoInsert);
    backendBox_->setToolTip(tr("sim (simulated rig) or modbus://HOST:PORT (hardware rig); the list offers the "
                               "recent rig connections. The window always opens on sim."));
    rebuildBackendBox();
    tb->addWidget(backendBox_);
    connect(backendBox_, &QComboBox::textActivated, this, [this](const QString& t) { setBackendUrl(t); });
    auto* rigAct = tb->addAction(tr("Connection…"), this, [this] { openRigConnectionDialog(); });
    rigAct->setObjectName("rigConnectionAction");
    rigAct->setToolTip(tr("Rig connection: host, port, unit id, reply timeout, register map"));

    auto* file = menuBar()->addMenu(tr("&File"));
    const QString setupFilter = tr("Setup (*.json)");
    auto* open = file->addAction(tr("&Open setup…"), this, [this, setupFilter] {
        askForFile("setup", tr("Open setup"), {}, setupFilter, false, [this](const QString& f) { loadSetupFile(f); });
    });
    open->setShortcut(QKeySequence::Open);
    auto saveAs = [this, setupFilter] {
        askForFile("setup", tr("Save setup"), "setup.json", setupFilter, true, [this](const QString& f) { saveSetupFile(f); });
    };
    auto* save = file->addAction(tr("&Save setup…"), this, [this, saveAs] {
        if (currentSetupPath_.isEmpty()) saveAs();
        else saveSetupFile(currentSetupPath_);
    });
    save->setShortcut(QKeySequence::Save);
    file->addAction(tr("Save setup &as…"), this, saveAs);
    recentMenu_ = file->addMenu(tr("Recent setups"));
    file->addSeparator();
    auto browseReference = [this] {
        askForFile("reference", tr("CSV reference"), {}, tr("CSV (*.csv);;All files (*)"), false,
                   [this](const QString& f) { setup_->setCsvFile(f); });
    };
    file->addAction(tr("Import CSV reference…"), this, browseReference);
    auto* loadParams = file->addAction(tr("Load &parameters…"), this, [this] {
        askForFile("parameters", tr("Load parameters"), {}, tr("Parameter files (*.json);;All files (*)"), false,
                   [this](const QString& f) { loadParameterFile(f); });
    });
    loadParams->setObjectName("actionLoadParameters");
    // Where every rig run is recorded (setting recordings/folder); Calibrate's Add… starts there.
    auto* recordingsAct = file->addAction(tr("Open &recordings folder"), this, [this] {
        const QString dir = recordingsFolder();
        if (!QDir().mkpath(dir)) {
            showError(tr("Recordings folder"),
                      tr("The recordings folder %1 cannot be created (setting recordings/folder).").arg(dir));
        } else if (!QDesktopServices::openUrl(QUrl::fromLocalFile(dir))) {
            showError(tr("Recordings folder"),
                      tr("The recordings are in %1; no file manager could be started to show it.").arg(dir));
        }
    });
    recordingsAct->setObjectName("actionOpenRecordingsFolder");
    recordingsAct->setToolTip(tr("Show the folder the rig runs are recorded to in the file manager"));
    connect(setup_, &SetupPanel::browseReferenceRequested, this, browseReference);
    exportAct_ = file->addAction(tr("&Export run (CSV)…"), this, [this] {
        const session::RunRecord* r = shownRun();
        if (!r || !r->hasSamples()) {
            exportCsv({});  // refused with its message
            return;
        }
        askForFile("export", tr("Export %1").arg(QString::fromStdString(r->label)), "run.csv",
                   tr("CSV (*.csv);;MAT (*.mat)"), true, [this](const QString& f) { exportCsv(f); });
    });
    exportAct_->setObjectName("actionExportRun");
    exportAct_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    auto* charts = file->addMenu(tr("Export chart (PNG/SVG)"));
    charts->setObjectName("exportChartMenu");
    const auto scales = chartExportScales();
    QMenu* residualMenu = nullptr;
    for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
        QMenu* target = charts->addMenu(ChartsPanel::chartName(c));  // one entry per resolution
        if (c == ChartsPanel::kResidual) residualMenu = target;
        for (double scale : scales) {
            target->addAction(tr("%1x resolution").arg(scale), this, [this, c, scale] {
                askForFile("chart", tr("Export chart"), ChartsPanel::chartName(c) + ".png", tr("PNG (*.png);;SVG (*.svg)"),
                           true, [this, c, scale](const QString& f) { exportChart(c, f, scale); });
            });
        }
    }
    // The twin's residual chart is shown (and exported) only for a run with a twin.
    connect(charts, &QMenu::aboutToShow, this,
            [this, residualMenu] { residualMenu->menuAction()->setVisible(charts_->twin()); });
    file->addSeparator();
    auto* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);
    auto* run = menuBar()->addMenu(tr("&Run"));
    for (auto* a : {startAct_, pauseAct_, stepAct_, stopAct_, resetAct_}) run->addAction(a);
    run->addSeparator();
    run->addAction(estopAct_);
    run->addAction(rearmAct_);
    run->addSeparator();
    auto* calibrate = run->addAction(tr("&Calibrate…"), this, [this] { openCalibrateDialog(); });
    calibrate->setObjectName("actionCalibrate");
    calibrate->setToolTip(tr("Fit plant and supply parameters to recordings and apply them to the model"));
    menuBar()->addMenu(viewMenu_);
    buildHelpMenu();
    rebuildRecentMenu();
}

void MainWindow::buildStatusBar() {
    // Numbers get fixed widths (no jitter as they change); backend, state and the loop
    // statistics elide to the room they get and carry the full text in their tooltip, so the
    // state and its cause ("TRIPPED: ...") are never cut without a way to read them.
    auto mk = [this](auto* l, const char* name, int w, int stretch) {
        l->setObjectName(name);
        l->setContentsMargins(6, 0, 6, 0);
        if (w > 0) l->setFixedWidth(w);
        statusBar()->addPermanentWidget(l, stretch);
        return l;
    };
    backendLabel_ = mk(new ElidedLabel, "statusBackend", 0, 1);
    backendLabel_->setMaximumWidth(300);
    stateLabel_ = mk(new ElidedLabel, "statusState", 0, 2);
    stateLabel_->setMinimumWidth(140);
    // The last shadow-twin alarm of the live run: a warning in amber (a trip has the red banner).
    twinLabel_ = mk(new ElidedLabel, "statusTwin", 0, 2);
    twinLabel_->setStyleSheet(QStringLiteral("color: #b9770e; font-weight: bold;"));
    twinLabel_->hide();
    timeLabel_ = mk(new QLabel, "statusTime", 120, 0);
    rtfLabel_ = mk(new QLabel, "statusRtf", 80, 0);
    loopLabel_ = mk(new ElidedLabel, "statusLoop", 0, 2);
    loopLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
}

experiment::RunnerConfig MainWindow::runnerConfig() const {
    experiment::RunnerConfig c;
    c.experiment = experiment_;
    c.experiment.overrides.clear();  // already in params_ (and the user's changes win)
    c.params = params_;
    c.controller = controller_;
    c.supplies = setup_->supplies();
    return c;
}

void MainWindow::setSpeed(double speed) {
    experiment::LiveRun::validateSpeed(speed);
    speed_ = speed;
    bridge_->setSpeed(speed);
    setup_->setSpeed(speed);
}

bool MainWindow::setRigConnection(const session::RigConnection& c) {
    const std::string bad = session::checkRigConnection(c);
    if (!bad.empty()) {
        showError(tr("Rig connection"), QString::fromStdString(bad));
        return false;
    }
    rig_ = c;
    updateStatus();
    return true;
}

RigConnectionDialog* MainWindow::openRigConnectionDialog() {
    QString host = QStringLiteral("127.0.0.1");
    int port = 1502;
    try {
        const auto u = session::BackendUrl::parse(backendUrl_.toStdString());
        if (u.scheme == "modbus") {
            host = QString::fromStdString(u.host);
            port = u.port;
        }
    } catch (const std::exception&) {
        // the defaults
    }
    auto* d = new RigConnectionDialog(host, port, rig_, this);
    d->setAttribute(Qt::WA_DeleteOnClose);
    connect(d, &QDialog::accepted, this, [this, d] {
        if (setBackendUrl(d->backendUrl())) setRigConnection(d->connection());
    });
    d->open();
    return d;
}

bool MainWindow::setBackendUrl(const QString& url) {
    try {
        session::BackendUrl::parse(url.trimmed().toStdString());
    } catch (const std::exception& e) {
        showError(tr("Backend"), QString::fromStdString(e.what()));
        backendBox_->setCurrentText(backendUrl_);
        return false;
    }
    backendUrl_ = url.trimmed();
    onBackendChanged();
    const auto parsed = session::BackendUrl::parse(backendUrl_.toStdString());
    if (!session::isBackendSchemeAvailable(parsed.scheme)) {
        statusBar()->showMessage(tr("hardware backend '%1' is not available in this build; runs will refuse to start")
                                     .arg(QString::fromStdString(parsed.scheme)),
                                 8000);
    }
    updateStatus();
    return true;
}

void MainWindow::updateActions() {
    using session::RunState;
    const RunState st = bridge_->runState();
    const bool active = bridge_->isActive();
    const bool paused = st == RunState::Paused || st == RunState::Holding;
    const bool canStart = bridge_->machine().check(session::RunInput::Start).accepted;
    startAct_->setEnabled((canStart && !active && !bridge_->isStarting() && !isLoadingSweepRun()) || paused);
    startAct_->setText(paused ? tr("&Resume") : tr("&Start"));
    pauseAct_->setEnabled(st == RunState::Running || st == RunState::Approaching || paused);  // F6 toggles
    // Single ticks are for the simulation: a paused rig is held by the running loop.
    stepAct_->setEnabled(st == RunState::Paused || (st == RunState::Running && !bridge_->machine().hardware()));
    stopAct_->setEnabled(session::isLive(st));
    rearmAct_->setEnabled(bridge_->machine().check(session::RunInput::Rearm).accepted);
    resetAct_->setEnabled(true);
    if (!active) {
        setup_->setRunning(false);
        tuning_->setRunning(false);
    }
}

void MainWindow::updateStatus() {
    const auto st = bridge_->status();
    QString details = backendUrl_;
    if (backendUrl_.startsWith("modbus")) {  // the connection settings, in the tooltip
        details += tr(" · map %1 · timeout %2 ms · unit %3")
                       .arg(rig_.registerMapFile.empty() ? tr("built-in")
                                                         : QFileInfo(QString::fromStdString(rig_.registerMapFile)).fileName())
                       .arg(rig_.replyTimeout_s * 1e3, 0, 'g', 4)
                       .arg(rig_.unitId < 0 ? tr("from map") : QString::number(rig_.unitId));
    }
    backendLabel_->setFullText(tr("backend: %1").arg(backendUrl_), details);
    const session::RunRecord* shown = shownRun();
    // The run state machine's state, in words; a shown older run is a review.
    const session::RunState rs = bridge_->runState();
    QString state = runStateText(rs);
    if (!session::isLive(rs) && shown && shown->id != lastLiveId_) {
        state = tr("review %1").arg(QString::fromStdString(shown->label));
    } else if (!session::isLive(rs) && !shown) {
        state = tr("ready");
    }
    const bool tripped = bridge_->interlockTripped();
    if (tripped) state = tr("TRIPPED: %1").arg(bridge_->interlockCause());
    stateLabel_->setStyleSheet(tripped ? QStringLiteral("color: #c0392b; font-weight: bold;") : QString());
    stateLabel_->setFullText(tr("state: %1").arg(state));
    double t = st.experimentTime_s;
    double dur = bridge_->hasRun() ? st.duration_s : experiment_.duration_s;
    if (shown && !bridge_->isActive()) {
        // A run ended or under review: its own clock and duration, not the bridge's last run's
        // nor the experiment chosen since.
        t = shown->store.endTime_s();
        dur = shown->experiment.duration_s;
    }
    timeLabel_->setText(tr("t = %1 / %2 s").arg(t, 0, 'f', 2).arg(dur, 0, 'f', 1));
    rtfLabel_->setText(tr("RTF %1x").arg(st.realTimeFactor, 0, 'f', 2));
    QString loop = tr("ticks %1 · skipped %2 · slips %3 · overruns %4")
                       .arg(st.ticksDone).arg(st.ticksSkipped).arg(st.clockSlips).arg(st.overruns);
    if (st.lateness.count > 0) {
        loop += tr(" · late p50 %1 p99 %2 p99.9 %3 max %4")
                    .arg(us(st.lateness.p50_s), us(st.lateness.p99_s), us(st.lateness.p999_s), us(st.lateness.max_s));
    }
    loop += tr(" · drops %1").arg(st.samplesDropped);
    if (st.fifoRequested) loop += st.fifoGranted ? tr(" · FIFO") : tr(" · FIFO refused (errno %1)").arg(st.fifoErrno);
    if (st.realtimeApplied && st.fifoRequested && !st.fifoGranted && !realtimeReported_ && bridge_->isActive()) {
        realtimeReported_ = true;
        const QString why = tr("Real-time priority refused (%1): the 1 kHz loop competes with the desktop and may "
                               "trip on overload. Grant this user rtprio 80 and memlock unlimited "
                               "(/etc/security/limits.conf) or run with CAP_SYS_NICE and CAP_IPC_LOCK.")
                                .arg(QString::fromLocal8Bit(std::strerror(st.fifoErrno)));
        statusBar()->showMessage(why, 20000);
        logEvent(QStringLiteral("realtime"),
                 tr("real-time priority refused (%1); memory lock %2")
                     .arg(QString::fromLocal8Bit(std::strerror(st.fifoErrno)),
                          st.mlockGranted ? tr("granted") : tr("refused (%1)").arg(QString::fromLocal8Bit(std::strerror(st.mlockErrno)))));
    }
    rig::LinkStats link;
    if (bridge_->linkStats(link)) {
        loop += tr(" · modbus %1 transactions, %2 failed, %3 re-read, round trip p50 %4 p99 %5 max %6")
                    .arg(link.transactions)
                    .arg(link.failures)
                    .arg(link.sampleRereads)
                    .arg(us(link.roundTripP50_s), us(link.roundTripP99_s), us(link.roundTripMax_s));
    }
    loopLabel_->setFullText(loop);
}

CalibrateDialog* MainWindow::calibrateDialog() const { return calibrate_; }

CalibrateDialog* MainWindow::openCalibrateDialog() {
    if (!calibrate_) calibrate_ = new CalibrateDialog(this);
    calibrate_->show();
    calibrate_->raise();
    calibrate_->activateWindow();
    return calibrate_;
}

void MainWindow::showError(const QString& title, const QString& text, const char* objectName) {
    lastError_ = text;
    auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
    box->setObjectName(objectName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();  // window-modal, never blocks the loop or a test
    statusBar()->showMessage(text, 10000);
    emit errorShown(text);
}





}  // namespace ehss::ui
