// MainWindow, run control in one place: start / pause / step / stop / reset, the run history
// (show, overlay, the runs table, sweep points loaded as runs), the event log, the export of a
// run and the question before an unexported run is discarded (reset, quit).
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFileDialog>
#include <QListWidget>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <algorithm>
#include <cmath>
#include <limits>

#include "AlphaExplorer.h"
#include "Channels.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "ElidedLabel.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "RunBanner.h"
#include "TwinCauses.h"
#include "session/RunExport.h"
#include "RunsPanel.h"
#include "SetupPanel.h"
#include "TuningPanel.h"

namespace ehss::ui {

namespace {

// Records a batch run into a store (alpha explorer point re-runs).
class StoreSink final : public experiment::SampleSink {
public:
    explicit StoreSink(session::SampleStore& s) : store_(s) {}
    void onSample(const experiment::Sample& s) noexcept override { store_.append(s); }

private:
    session::SampleStore& store_;
};

constexpr int kMaxLogLines = 2000;

std::string isoNow() { return QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString(); }

}  // namespace

const session::SampleStore& MainWindow::store() const {
    const session::RunRecord* r = shownRun();
    return r ? r->store : idleStore_;
}

QString MainWindow::runCaption(const session::RunRecord& run) const {
    const session::RunRecord* latest = runs_.empty() ? nullptr : &runs_.at(runs_.size() - 1);
    const QString who = latest == &run ? tr("last run") : QString::fromStdString(run.label);
    return tr("%1: %2, %3, %4 (%5)")
        .arg(who, QString::fromStdString(run.experiment.id), QString::fromStdString(run.controller).toUpper(),
             QString::fromStdString(run.backend), QString::fromStdString(run.label));
}

bool MainWindow::startRun() {
    const session::RunState st = bridge_->runState();
    if (st == session::RunState::Paused || st == session::RunState::Holding) {
        bridge_->resume();  // logged by the run state machine
        updateActions();
        return true;
    }
    if (st == session::RunState::Tripped) {
        // Resume of a tripped run: refused by the machine (logged with its reason).
        statusBar()->showMessage(tr("Resume: %1").arg(bridge_->resume()), 8000);
        return false;
    }
    if (bridge_->isActive() || bridge_->isStarting()) return true;
    if (const auto why = bridge_->machine().check(session::RunInput::Start); !why.accepted) {
        refuseStart(QString::fromStdString(why.reason), false);
        return false;
    }
    if (isLoadingSweepRun()) {
        showError(tr("Cannot start"), tr("A sweep point is loading; start when it is shown."));
        return false;
    }
    if (backendUrl_ != QLatin1String("sim") && !hardwareConfirmed_) return askHardwareStart();
    const auto cfg = runnerConfig();
    if (cfg.supplies.empty()) {
        showError(tr("Cannot start"), tr("Select at least one supply (fixed, VSPC, load sensing)."));
        return false;
    }
    // What this run runs with, kept with it whatever the setup becomes.
    auto run = std::make_unique<session::RunRecord>();
    run->experiment = experiment_;
    run->controller = control::controllerName(controller_);
    run->backend = backendUrl_.toStdString();
    run->profile = setup_->profile();
    run->params = cfg.params;
    session::RunRequest req;
    req.runner = cfg;
    // The shadow twin: its model is the run's parameters (a loaded parameter file among them).
    req.runner.twin.enabled = setup_->twin();
    run->twin = req.runner.twin.enabled;  // exports carry the residual columns
    req.backendUrl = run->backend;
    req.rig = rig_;
    req.speed = speed_;
    req.pauseAt_s = breakpoint_s_;
    // A rig's 1 kHz loop asks for real-time priority and locked memory, like ehss-cli does, so
    // it does not compete with chart redraws; a refusal is named in the status bar.
    req.realtimePriority = req.lockMemory = run->hardware();
    if (run->hardware()) {
        // Every rig run is recorded at full rate (the store keeps a bounded window and history).
        const QString path = hardwareRecordingPath();
        if (path.isEmpty()) return false;  // refused, the folder named
        req.recordPath = run->recordingPath = path.toStdString();
    }
    // A new run starts untripped and without twin alarms; its first drain (inside begin) may
    // already show its approach.
    banner_->clearTrip();
    twinLabel_->hide();
    banner_->showPhase({});
    session::SampleStore::Limits limits = run->store.limits();
    limits.recentSamples =
        session::SampleStore::samplesFor(fullResolutionWindow_s(), cfg.params.get("control.sample_time"));
    run->store.setLimits(limits);
    bool startedNow = false;
    const QString describe =
        tr("run %1: %2, %3, %4 on %5, speed %6")
            .arg(runs_.nextId())
            .arg(QString::fromStdString(experiment_.id), QString::fromStdString(run->controller).toUpper(),
                 suppliesText(cfg.supplies), backendUrl_,
                 run->hardware() ? tr("real time") : speed_ == 0.0 ? tr("as fast as possible") : QString("%1x").arg(speed_));
    startingRun_ = run.get();  // the machine's first events are this run's
    try {
        startedNow = bridge_->begin(req, run->store, describe.toStdString());
    } catch (const std::exception& e) {
        startingRun_ = nullptr;
        const bool unavailable = dynamic_cast<const session::BackendUnavailable*>(&e) != nullptr;
        refuseStart(QString::fromStdString(e.what()), unavailable);
        return false;
    }
    if (!startedNow) {  // a rig: connecting on the bridge's worker thread, the GUI stays live
        pendingRun_ = std::move(run);
        showConnecting(true);
        updateActions();
        return true;
    }
    finishStart(std::move(run));
    return true;
}

void MainWindow::showBusy(const QString& text) {
    if (!connectingBar_) {
        connectingBar_ = new QProgressBar(this);
        connectingBar_->setObjectName("connectingProgress");
        connectingBar_->setRange(0, 0);  // busy
        connectingBar_->setMaximumWidth(120);
        connectingBar_->setTextVisible(false);
        statusBar()->addPermanentWidget(connectingBar_);
    }
    connectingBar_->setVisible(!text.isEmpty());
    if (!text.isEmpty()) statusBar()->showMessage(text);
    else statusBar()->clearMessage();
}

void MainWindow::showConnecting(bool on) { showBusy(on ? tr("Connecting to %1 ...").arg(backendUrl_) : QString()); }

void MainWindow::onRigStarted() {
    showConnecting(false);
    if (pendingRun_) finishStart(std::move(pendingRun_));
}

void MainWindow::onRigStartFailed(const QString& message) {
    showConnecting(false);
    startingRun_ = nullptr;
    // The rig never ran: its recording (opened before the connect) holds no row; remove it.
    if (pendingRun_ && !pendingRun_->recordingPath.empty()) QFile::remove(QString::fromStdString(pendingRun_->recordingPath));
    pendingRun_.reset();
    refuseStart(message, false);
    updateActions();
}

void MainWindow::refuseStart(const QString& msg, bool unavailable) {
    // Nothing changed: the previous run stays shown and exportable.
    logEvent(QStringLiteral("refused"), tr("start refused (%1): %2").arg(backendUrl_, msg));
    showError(unavailable ? tr("Hardware backend not available") : tr("Cannot start the run"), msg,
              unavailable ? "backendUnavailableDialog" : "errorDialog");
}

void MainWindow::finishStart(std::unique_ptr<session::RunRecord> run) {
    events_.erase(std::remove_if(events_.begin(), events_.end(), [](const session::ParameterEvent& e) { return e.version != 0; }),
                  events_.end());
    submitted_ = 0;
    session::RunRecord& rec = addRun(std::move(run));
    startingRun_ = nullptr;
    recordingId_ = rec.id;
    lastLiveId_ = rec.id;
    overlayId_ = 0;
    // The machine's events so far (start, connecting, approach or trip) belong to this run.
    for (auto& l : log_) {
        if (l.runId == -1) l.runId = rec.id;
    }
    displayRun(&rec);
    const bool live = session::isLive(bridge_->runState());
    setup_->setRunning(live);
    tuning_->setRunning(live);
    if (!rec.recordingPath.empty()) {
        logEvent(QStringLiteral("record"), tr("recording the run at full rate to %1").arg(QString::fromStdString(rec.recordingPath)));
    }
    realtimeReported_ = false;  // updateStatus() names a refused real-time request once
    lastTwinAlarm_s_ = std::numeric_limits<double>::quiet_NaN();
    refreshRuns();
    updateActions();
}

QString MainWindow::recordingsFolder() const {
    const QString fallback = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/recordings";
    return settings_->value("recordings/folder", fallback).toString();
}

double MainWindow::fullResolutionWindow_s() const {
    const double v = settings_->value("charts/full_resolution_s", 120.0).toDouble();
    return std::isfinite(v) ? std::clamp(v, kFullResolutionMin_s, kFullResolutionMax_s) : 120.0;
}

bool MainWindow::setFullResolutionWindow_s(double seconds) {
    if (!(seconds >= kFullResolutionMin_s && seconds <= kFullResolutionMax_s)) return false;
    settings_->setValue("charts/full_resolution_s", seconds);
    logEvent(QStringLiteral("preference"),
             tr("charts keep %1 s at full resolution from the next run").arg(seconds));
    return true;
}

QString MainWindow::hardwareRecordingPath() {
    const QString dir = recordingsFolder();
    if (!QDir().mkpath(dir)) {
        showError(tr("Cannot start the run"),
                  tr("The recordings folder %1 cannot be created; every rig run is recorded there (setting "
                     "recordings/folder).").arg(dir));
        return {};
    }
    const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    QString path = QDir(dir).filePath(QStringLiteral("rig-run-%1.mat").arg(stamp));
    for (int i = 2; QFileInfo::exists(path); ++i) path = QDir(dir).filePath(QStringLiteral("rig-run-%1-%2.mat").arg(stamp).arg(i));
    return path;
}

bool MainWindow::askHardwareStart() {
    // Once per session, before the first run that moves a real actuator.
    QString map = rig_.registerMapFile.empty() ? tr("the built-in register map")
                                               : QString::fromStdString(rig_.registerMapFile);
    const double x0 = experiment_.reference->evaluate(0.0).position_m * 1e3;
    auto* box = new QMessageBox(
        QMessageBox::Warning, tr("Start on the rig"),
        tr("Start %1 on the rig at %2 (%3, unit id %4)?\n\nThe actuator will move: first to x_d(0) = %5 mm "
           "at up to %6 mm/s if it rests elsewhere, then through the experiment. Esc is the emergency stop.")
            .arg(QString::fromStdString(experiment_.id), backendUrl_, map,
                 rig_.unitId < 0 ? tr("from the map") : QString::number(rig_.unitId))
            .arg(x0, 0, 'f', 1)
            .arg(params_.get("safety.approach_speed") * 1e3, 0, 'g', 3),
        QMessageBox::NoButton, this);
    box->setObjectName("hardwareStartDialog");
    auto* go = box->addButton(tr("Start on the rig"), QMessageBox::AcceptRole);
    go->setObjectName("hardwareStartButton");
    box->addButton(QMessageBox::Cancel);
    box->setDefaultButton(QMessageBox::Cancel);
    box->setAttribute(Qt::WA_DeleteOnClose);
    connect(box, &QMessageBox::finished, this, [this, box, go](int) {
        if (box->clickedButton() != go) {
            logEvent(QStringLiteral("start"), tr("hardware start on %1 cancelled by the operator").arg(backendUrl_));
            return;
        }
        hardwareConfirmed_ = true;
        logEvent(QStringLiteral("start"), tr("hardware start on %1 confirmed by the operator").arg(backendUrl_));
        startRun();
    });
    box->open();
    return false;
}

void MainWindow::showTrip(const QString& cause, double t_s) {
    if (session::RunRecord* rec = recordingRun()) {
        rec->trips.emplace_back(t_s, std::numeric_limits<double>::infinity());
        if (rec->id == shownId_) charts_->setTripIntervals(rec->trips);
    }
    banner_->showPhase({});
    // A twin alarm shortly before the trip is its likely cause: named in the banner.
    QString likely;
    if (std::isfinite(lastTwinAlarm_s_) && std::isfinite(t_s) && t_s - lastTwinAlarm_s_ <= kTwinCauseWindow_s &&
        t_s >= lastTwinAlarm_s_ - 1e-9) {
        likely = tr("%1 (shadow twin, %2 s before the trip)").arg(lastTwinAlarmText_).arg(t_s - lastTwinAlarm_s_, 0, 'f', 2);
    }
    banner_->showTrip(cause, t_s, likely);
    statusBar()->showMessage(tr("SAFETY TRIP: %1").arg(cause), 15000);
    updateStatus();
}

void MainWindow::onRunEvent(const session::RunStateEvent& e) {
    using session::RunState;
    const QString text = QString::fromStdString(e.text);
    // The line, on the machine's own clocks; the run's own events (exported with it).
    LogLine l{QString::fromStdString(e.wallTime).mid(11, 12), e.clock.experimentTime_s, e.clock.approach,
              QString::fromStdString(e.kind), text};
    session::RunRecord* rec = recordingRun() ? recordingRun() : startingRun_;
    if (rec) {
        l.runId = recordingRun() ? rec->id : -1;  // a starting run's id is known once it is added
        rec->events.push_back({e.wallTime, e.clock.experimentTime_s, e.kind, e.text});
    }
    log_.push_back(l);
    refreshEventLog();
    // The banner follows the state: a trip (its cause), the approach, a held rig.
    if (e.to == RunState::Tripped && e.from != RunState::Tripped) {
        showTrip(QString::fromStdString(bridge_->machine().tripCause()), e.clock.experimentTime_s);
    } else if (e.kind == "rearm") {
        if (session::RunRecord* r = runs_.find(lastLiveId_); r && !r->trips.empty() && std::isinf(r->trips.back().second)) {
            r->trips.back().second = r->trips.back().first;  // the run ended at its trip
            if (r->id == shownId_) charts_->setTripIntervals(r->trips);
        }
        banner_->clearTrip();
    } else if (e.to == RunState::Approaching) {
        banner_->showPhase(tr("Approach: %1").arg(text));
    } else if (e.to == RunState::Holding) {
        banner_->showPhase(tr("Paused on the rig: the loop keeps running and holds the actuator where the "
                              "reference stopped. Resume (F5) continues the experiment."));
    } else if (e.from != e.to) {
        banner_->showPhase({});
    }
    updateStatus();
}

void MainWindow::onTwinAlarm(int supply, const rig::TwinAlarm& alarm) {
    // The residual's display unit (mm, mm/s, bar), from the catalogue signal it is.
    static constexpr experiment::SignalId kResidualSignal[] = {
        experiment::SignalId::ResidualPosition, experiment::SignalId::ResidualVelocity, experiment::SignalId::ResidualP1,
        experiment::SignalId::ResidualP2, experiment::SignalId::ResidualPs};
    const auto unit = displayUnit(experiment::signal(kResidualSignal[static_cast<std::size_t>(alarm.signal)]).unit);
    const QString u = QString::fromUtf8(unit.unit.data(), static_cast<qsizetype>(unit.unit.size()));
    const QString name = QString::fromLatin1(rig::twinSignalName(alarm.signal));
    // The statistic is the largest moving RMS from the crossing until the monitor read the cause
    // (ResidualMonitor::classify_s later; ResidualMonitor.h).
    const QString text = tr("%1 residual (%2) above its threshold from t = %7 s: moving RMS %3 %4, threshold %5 %4, "
                            "mean %6 %4: %8")
                             .arg(name, supplyTitle(supply))
                             .arg(alarm.statistic * unit.scale, 0, 'g', 3)
                             .arg(u)
                             .arg(alarm.threshold * unit.scale, 0, 'g', 3)
                             .arg(alarm.mean * unit.scale, 0, 'g', 3)
                             .arg(alarm.t_s, 0, 'f', 2)
                             .arg(twinCauseText(alarm.cause));
    logEvent(QStringLiteral("twin"), text, alarm.t_s);
    lastTwinAlarm_s_ = alarm.t_s;
    lastTwinAlarmText_ = tr("%1: %2").arg(name, twinCauseText(alarm.cause));
    // A warning in the status bar (the whole alarm in its tooltip); the red banner is for
    // safety trips only.
    twinLabel_->setFullText(tr("twin warning: %1 residual at t = %2 s: %3")
                                .arg(name)
                                .arg(alarm.t_s, 0, 'f', 2)
                                .arg(twinCauseText(alarm.cause)),
                            text);
    twinLabel_->show();
}

// Refused inputs are logged with their reason by the run state machine; here they also reach
// the status bar.
void MainWindow::pauseRun() {
    // F6 toggles: a paused run resumes.
    const session::RunState st = bridge_->runState();
    if (st == session::RunState::Paused || st == session::RunState::Holding) {
        startRun();
        return;
    }
    if (const QString why = bridge_->pause(); !why.isEmpty()) statusBar()->showMessage(tr("Pause: %1").arg(why), 8000);
    updateActions();
}
void MainWindow::stepRun() {
    if (const QString why = bridge_->step(); !why.isEmpty()) statusBar()->showMessage(tr("Step: %1").arg(why), 8000);
    updateActions();
}
void MainWindow::stopRun() {
    if (const QString why = bridge_->stop(); !why.isEmpty()) statusBar()->showMessage(tr("Stop: %1").arg(why), 8000);
    updateActions();
}

void MainWindow::onRunStateChanged(int state) {
    // Logged by the machine (onRunEvent); here only what the state enables.
    const bool live = session::isLive(static_cast<session::RunState>(state));
    if (!live) {
        setup_->setRunning(false);
        tuning_->setRunning(false);
    }
    updateActions();
    emit runStateChanged(state);
}

void MainWindow::onRunEnded(bool ok, const QString& message) {
    session::RunRecord* rec = recordingRun();
    if (rec && bridge_->result()) {
        rec->result = *bridge_->result();  // the failure itself is logged by the machine
        for (const auto& lane : rec->result->lanes) {
            if (lane.twinAlarmsDropped == 0) continue;
            logEvent(QStringLiteral("twin"),
                     tr("twin: %1 more alarm(s) of %2 not listed: a run keeps its first %3 per lane")
                         .arg(lane.twinAlarmsDropped)
                         .arg(supplyTitle(static_cast<int>(lane.supply)))
                         .arg(rig::ResidualMonitor::kMaxAlarms));
        }
    }
    QString recordingFailure;
    if (rec && !rec->recordingPath.empty() && bridge_->session()) {
        const session::Session& se = *bridge_->session();
        const QString path = QString::fromStdString(rec->recordingPath);
        if (se.recordError().empty()) {
            rec->exported = true;  // the full-rate record is on disk: nothing to lose on close
            logEvent(QStringLiteral("record"), tr("recorded %1 rows to %2 (%3 samples dropped)")
                                                  .arg(se.recordedRows()).arg(path).arg(se.recordDropped()));
        } else {
            recordingFailure = tr("The recording %1 is incomplete: %2 (%3 rows are on disk).")
                                   .arg(path, QString::fromStdString(se.recordError()))
                                   .arg(se.recordedRows());
            logEvent(QStringLiteral("failure"), recordingFailure);
        }
    }
    recordingId_ = 0;
    tuning_->setRunning(false);
    if (rec && shownId_ == rec->id) displayRun(rec);  // the paper-style estimates are known now
    refreshRuns();
    redrawNow();
    updateActions();
    if (!ok) showError(tr("Run failed"), message);
    else if (!recordingFailure.isEmpty()) showError(tr("Recording failed"), recordingFailure, "recordingErrorDialog");
    else statusBar()->showMessage(tr("run finished"), 5000);
}

void MainWindow::displayRun(session::RunRecord* run) {
    shownId_ = run ? run->id : 0;
    if (!runs_.find(overlayId_)) overlayId_ = 0;
    const session::RunRecord* overlay = runs_.find(overlayId_);
    charts_->setStore(run ? &run->store : &idleStore_);
    charts_->setTripIntervals(run ? run->trips : std::vector<std::pair<double, double>>{});
    charts_->setTwin(run && run->twin);
    charts_->setOverlay(overlay ? &overlay->store : nullptr, overlay ? overlayLabel(*overlay, run) : QString());
    energy_->clear();
    if (run) {
        // The run's own experiment and its paper figures, never the one chosen since.
        charts_->setDuration(run->experiment.duration_s);
        energy_->setExperiment(run->experiment);
        energy_->setCaption(runCaption(*run));
        std::array<double, 3> est{std::nan(""), std::nan(""), std::nan("")};
        if (run->hardware() && run->result) {
            if (run->store.laneOfSupply(0) < 0) est[0] = run->result->paperFixed_J;
            if (run->store.laneOfSupply(1) < 0) est[1] = run->result->paperVspc_J;
        }
        energy_->setEstimates(est);
        // Every figure covers what ran, the same interval for every supply; an early end says so.
        if (const auto& r = run->result) {
            if (r->complete) {
                energy_->setCoverage(tr("Complete: t = 0 - %1 s for every supply.").arg(r->duration_s, 0, 'f', 2), false);
            } else {
                energy_->setCoverage(
                    tr("INCOMPLETE (%1): every figure covers t = 0 - %2 s of the planned %3 s, the same interval "
                       "for every supply.")
                        .arg(QString::fromStdString(r->incompleteReason))
                        .arg(std::max(0.0, r->duration_s), 0, 'f', 2)
                        .arg(r->plannedDuration_s, 0, 'f', 1),
                    true);
            }
        } else {
            energy_->setCoverage({}, false);
        }
    } else {
        energy_->setCoverage({}, false);
        charts_->setDuration(experiment_.duration_s);
        energy_->setExperiment(experiment_);
        energy_->setCaption(tr("no run yet: %1 (the paper's figures for it)").arg(QString::fromStdString(experiment_.id)));
    }
    redrawNow();
    updateStatus();
}

session::RunRecord& MainWindow::addRun(std::unique_ptr<session::RunRecord> run) {
    if (runs_.size() >= session::RunHistory::kMaxRuns) {
        // The oldest run goes: nothing may point at its store when it does.
        const session::RunRecord& oldest = runs_.at(0);
        if (overlayId_ == oldest.id) {
            overlayId_ = 0;
            charts_->setOverlay(nullptr, {});
        }
        if (shownId_ == oldest.id) {
            shownId_ = 0;
            charts_->setStore(&idleStore_);
        }
        bridge_->forgetStore(&oldest.store);
    }
    return runs_.add(std::move(run));
}

void MainWindow::refreshRuns() { runsPanel_->setRuns(runs_, shownId_, overlayId_); }

bool MainWindow::showRun(int runId) {
    session::RunRecord* r = runs_.find(runId);
    if (!r) {
        showError(tr("Runs"), tr("run %1 is no longer kept (the last %2 runs are)").arg(runId).arg(session::RunHistory::kMaxRuns));
        return false;
    }
    if (bridge_->isActive()) {
        showError(tr("Run in progress"), tr("Stop the live run before showing another one."));
        return false;
    }
    if (overlayId_ == runId) overlayId_ = 0;
    displayRun(r);
    charts_->setViewMode(ChartsPanel::ViewMode::WholeRun);
    centralTabs_->setCurrentWidget(charts_);
    refreshRuns();
    statusBar()->showMessage(tr("showing %1").arg(QString::fromStdString(r->describe())), 5000);
    return true;
}

bool MainWindow::overlayRun(int runId) {
    const session::RunRecord* r = runs_.find(runId);
    if (runId != 0 && !r) return false;
    overlayId_ = runId;
    charts_->setOverlay(r ? &r->store : nullptr, r ? overlayLabel(*r, shownRun()) : QString());
    redrawNow();
    refreshRuns();
    return true;
}

void MainWindow::askDiscard(const QString& objectName, const QString& title, const QString& text,
                            std::function<void()> discard, std::function<void()> save) {
    auto* box = new QMessageBox(QMessageBox::Question, title, text,
                                (save ? QMessageBox::Save : QMessageBox::NoButton) | QMessageBox::Discard |
                                    QMessageBox::Cancel,
                                this);
    box->setObjectName(objectName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setDefaultButton(QMessageBox::Cancel);
    connect(box, &QMessageBox::finished, this, [box, discard, save](int) {
        const auto b = box->standardButton(box->clickedButton());
        if (b == QMessageBox::Discard) discard();
        else if (b == QMessageBox::Save && save) save();
    });
    box->open();  // window-modal, never blocks the loop or a test
}

void MainWindow::resetRun() {
    const session::RunRecord* r = shownRun();
    if (r && r->hasSamples() && !r->exported && !discardOnClose_) {
        askDiscard(QStringLiteral("discardRunDialog"), tr("Discard the run?"),
                   tr("%1 has not been exported. Reset discards it.").arg(QString::fromStdString(r->describe())),
                   [this] { discardShownRun(); });
        return;
    }
    discardShownRun();
}

void MainWindow::discardShownRun() {
    if (bridge_->isActive()) {
        bridge_->stop();
        const auto deadline = QDateTime::currentMSecsSinceEpoch() + 2000;
        while (bridge_->isActive() && QDateTime::currentMSecsSinceEpoch() < deadline) {
            bridge_->drain();
            QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents, 5);
        }
    }
    if (session::RunRecord* r = runs_.find(shownId_)) {
        logEvent(QStringLiteral("reset"), tr("%1 discarded").arg(QString::fromStdString(r->label)));
        bridge_->forgetStore(&r->store);
        if (recordingId_ == r->id) recordingId_ = 0;
        runs_.remove(r->id);
    }
    std::vector<int> lanes;
    for (auto s : setup_->supplies()) lanes.push_back(static_cast<int>(s));
    idleStore_.setLanes(lanes);
    overlayId_ = 0;
    displayRun(nullptr);
    setup_->setRunning(false);
    tuning_->setRunning(false);
    refreshRuns();
    updateActions();
    emit runStateChanged(static_cast<int>(bridge_->runState()));
}

bool MainWindow::loadSweepRun(double alpha, bool asOverlay) {
    if (bridge_->isActive() || bridge_->isStarting()) {
        showError(tr("Run in progress"), tr("Stop the live run before loading a sweep point."));
        return false;
    }
    if (isLoadingSweepRun()) {
        statusBar()->showMessage(tr("a sweep point is loading; try again when it is shown"), 5000);
        return false;
    }
    auto cfg = AlphaExplorer::withAlpha(runnerConfig(), alpha);
    auto run = std::make_shared<session::RunRecord>();
    run->label = QStringLiteral("alpha = %1").arg(alpha, 0, 'g', 3).toStdString();
    run->experiment = experiment_;
    run->controller = control::controllerName(controller_);
    run->backend = "sim";
    run->profile = setup_->profile();
    run->params = cfg.experiment.applyTo(cfg.params);
    std::vector<int> lanes;
    for (auto s : cfg.supplies) lanes.push_back(static_cast<int>(s));
    run->store.setLanes(lanes);
    showBusy(tr("Loading sweep point %1 ...").arg(QString::fromStdString(run->label)));
    // The worker owns the run until its result is posted back; nothing else touches it.
    sweepLoad_ = std::thread([this, cfg = std::move(cfg), run, alpha, asOverlay]() mutable {
        QString error;
        try {
            StoreSink sink(run->store);
            run->result = experiment::runSimulation(cfg, sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4), {&sink},
                                                    &sweepLoadStop_);
        } catch (const std::exception& e) {
            error = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(this, [this, run, alpha, asOverlay, error] { finishSweepLoad(run, alpha, asOverlay, error); },
                                  Qt::QueuedConnection);
    });
    updateActions();
    return true;
}

void MainWindow::finishSweepLoad(std::shared_ptr<session::RunRecord> loaded, double alpha, bool asOverlay, QString error) {
    if (sweepLoad_.joinable()) sweepLoad_.join();  // it has posted its last words
    showBusy({});
    updateActions();
    if (!error.isEmpty()) {
        showError(tr("Sweep point"), error);
        emit sweepRunLoaded(false);
        return;
    }
    auto run = std::make_unique<session::RunRecord>(std::move(*loaded));
    // A sweep point is re-run on demand: only one shown as the run asks before it is discarded.
    run->exported = asOverlay;
    const QString label = QString::fromStdString(run->label);
    const int keepShown = shownId_;
    session::RunRecord& rec = addRun(std::move(run));
    logEvent(QStringLiteral("sweep"), tr("loaded sweep run %1%2").arg(label, asOverlay ? tr(" as overlay") : QString()));
    if (asOverlay) {
        overlayId_ = rec.id;
        displayRun(runs_.find(keepShown));
    } else {
        displayRun(&rec);
    }
    charts_->setViewMode(ChartsPanel::ViewMode::WholeRun);
    centralTabs_->setCurrentWidget(charts_);
    explorer_->markLoaded(alpha, asOverlay);
    refreshRuns();
    statusBar()->showMessage(tr("loaded sweep run %1%2").arg(label, asOverlay ? tr(" as overlay") : QString()), 5000);
    emit sweepRunLoaded(true);
}

bool MainWindow::exportCsv(const QString& path) { return exportRun(shownId_, path); }

bool MainWindow::exportRun(int runId, const QString& path) {
    session::RunRecord* run = runs_.find(runId);
    if (!run || !run->hasSamples()) {
        showError(tr("Nothing to export"), tr("There is no run with samples to export (start a run, or show one in "
                                              "the Runs panel)."));
        return false;
    }
    const bool mat = path.endsWith(".mat", Qt::CaseInsensitive);
    try {
        const auto rows = mat ? session::exportRunMat(path.toStdString(), *run) : session::exportRunCsv(path.toStdString(), *run);
        const QString what = mat ? tr("exported %1 ticks of %2 to %3 (MAT)") : tr("exported %1 rows of %2 to %3 (CSV)");
        const QString text = what.arg(rows).arg(QString::fromStdString(run->label), path);
        statusBar()->showMessage(text, 8000);
        run->exported = true;
        // The run's own event (not the live run's, if another one is live).
        run->events.push_back({isoNow(), std::nan(""), "export", text.toStdString()});
        log_.push_back({QTime::currentTime().toString("hh:mm:ss.zzz"), std::nan(""), false, QStringLiteral("export"),
                        text, run->id});
    } catch (const std::exception& e) {
        showError(tr("Export failed"), QString::fromStdString(e.what()));
        return false;
    }
    refreshEventLog();
    return true;
}

void MainWindow::redrawFrame() {
    charts_->redraw();
    const session::SampleStore& s = store();
    std::array<const experiment::Sample*, 3> last{};
    for (int k = 0; k < 3; ++k) last[static_cast<std::size_t>(k)] = s.last(s.laneOfSupply(k));
    energy_->update(last);
}

void MainWindow::redrawNow() {
    redrawFrame();
    energy_->showLatestNow();  // outside the stream (end, load, screenshot): nothing held back
}

void MainWindow::onBatch() { redrawFrame(); }

void MainWindow::logEvent(const QString& kind, const QString& text, double t_s) {
    session::RunRecord* rec = recordingRun();
    bool approach = false;
    if (!std::isfinite(t_s) && rec && bridge_->session()) {
        // The experiment clock, the one every line and chart uses (the approach is negative).
        const session::RunClock c = bridge_->session()->clock();
        t_s = c.experimentTime_s;
        approach = c.approach;
    }
    LogLine l{QTime::currentTime().toString("hh:mm:ss.zzz"), t_s, approach, kind, text};
    if (rec) {
        l.runId = rec->id;
        rec->events.push_back({isoNow(), t_s, kind.toStdString(), text.toStdString()});
    }
    log_.push_back(l);
    refreshEventLog();
}

void MainWindow::onParameterEdited(const QString& key, double oldValue, double newValue) {
    params_ = tuning_->parameters();
    session::ParameterEvent e;
    e.wallTime = isoNow();
    e.key = key.toStdString();
    e.oldValue = oldValue;
    e.newValue = newValue;
    e.t_s = std::nan("");
    session::RunRecord* rec = recordingRun();
    if (rec && bridge_->submitParameters(params_)) {
        e.version = ++submitted_;
        const auto st = bridge_->status();
        e.t_s = st.experimentTime_s;
        e.appliedTick = st.ticksDone;  // the tick count at submission, replaced when applied
        rec->edits.push_back(e);
    }
    events_.push_back(e);
    const auto& spec = model::ParameterRegistry::instance().spec(e.key);
    const double sc = spec.displayScale;
    LogLine l{QTime::currentTime().toString("hh:mm:ss.zzz"), e.t_s, false, QStringLiteral("edit"),
              QStringLiteral("%1: %2 → %3 %4")
                  .arg(key)
                  .arg(oldValue * sc, 0, 'g', 6)
                  .arg(newValue * sc, 0, 'g', 6)
                  .arg(QString::fromStdString(spec.displayUnit == "1" ? "" : spec.displayUnit))
                  .trimmed()};
    if (e.version) {
        l.runId = rec->id;
        l.version = e.version;
    }
    log_.push_back(l);
    refreshEventLog();
}

void MainWindow::onApplied(quint64 version, quint64 tick, double t_s) {
    auto mark = [&](std::vector<session::ParameterEvent>& list) {
        for (auto& e : list) {
            if (e.version == version) {
                e.appliedAt_s = t_s;
                e.appliedTick = tick;
            }
        }
    };
    mark(events_);
    if (session::RunRecord* rec = recordingRun()) {
        mark(rec->edits);
        for (auto& l : log_) {
            if (l.runId == rec->id && l.version == version) l.appliedAt_s = t_s;
        }
    }
    refreshEventLog();
    emit parameterApplied(version, tick, t_s);
}

QString MainWindow::logText(const LogLine& l) const {
    // Wall time, then the experiment clock (labelled during the approach, before its t = 0).
    const QString t = !std::isfinite(l.t_s) ? QStringLiteral("t –")
                      : l.approach          ? tr("t = %1 s (approach)").arg(l.t_s, 0, 'f', 3)
                                            : tr("t = %1 s").arg(l.t_s, 0, 'f', 3);
    QString text = QStringLiteral("%1 · %2 · %3: %4").arg(l.wallTime, t, l.kind, l.text);
    if (l.version) {
        text += std::isfinite(l.appliedAt_s) ? tr(" (applied at t = %1 s)").arg(l.appliedAt_s, 0, 'f', 3) : tr(" (pending)");
    }
    return text;
}

QStringList MainWindow::eventLogLines() const {
    QStringList out;
    for (const auto& l : log_) out << logText(l);
    return out;
}

void MainWindow::refreshEventLog() {
    if (log_.size() > static_cast<std::size_t>(kMaxLogLines)) log_.erase(log_.begin(), log_.end() - kMaxLogLines);
    // Lines only change at the end (new) or in their applied time: update in place.
    while (eventLog_->count() > static_cast<int>(log_.size())) delete eventLog_->takeItem(0);
    for (std::size_t i = 0; i < log_.size(); ++i) {
        const QString text = logText(log_[i]);
        QListWidgetItem* item = static_cast<int>(i) < eventLog_->count() ? eventLog_->item(static_cast<int>(i)) : nullptr;
        if (!item) {
            item = new QListWidgetItem;
            eventLog_->addItem(item);
        }
        if (item->text() != text) {
            item->setText(text);
            item->setToolTip(text);
        }
    }
    eventLog_->scrollToBottom();
}

void MainWindow::closeEvent(QCloseEvent* e) {
    const std::size_t unexported = runs_.unexportedCount();
    if (unexported > 0 && !discardOnClose_) {
        e->ignore();
        const session::RunRecord* shown = shownRun();
        askDiscard(QStringLiteral("unsavedDialog"), tr("Unexported runs"),
                   tr("%n run(s) of this session have not been exported. Export the shown run before quitting?", "",
                      static_cast<int>(unexported)),
                   [this] {
                       discardOnClose_ = true;
                       close();
                   },
                   shown && shown->hasSamples() ? std::function<void()>([this] {
                       askForFile(QStringLiteral("export"), tr("Export run"), QStringLiteral("run.csv"),
                                  tr("CSV (*.csv);;MAT (*.mat)"), true, [this](const QString& f) {
                                      if (!exportCsv(f)) return;
                                      discardOnClose_ = true;
                                      close();
                                  });
                   })
                                                    : std::function<void()>());
        return;
    }
    bridge_->stop();
    saveSettings();
    e->accept();
}

}  // namespace ehss::ui
