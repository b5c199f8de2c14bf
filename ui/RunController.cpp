#include "RunController.h"

#include "TwinCommissioning.h"

#include "CoreText.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <algorithm>
#include <cmath>

#include "BackendSettings.h"
#include "Channels.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "RunActions.h"
#include "RunLibrary.h"
#include "SetupController.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "SweepLoader.h"
#include "TripDisplay.h"
#include "TuningPanel.h"
#include "WindowMessages.h"

namespace ehss::ui {

RunController::RunController(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {
    connect(parts_.bridge, &LoopBridge::stateChanged, this, &RunController::onRunStateChanged);
    connect(parts_.bridge, &LoopBridge::runEnded, this, &RunController::onRunEnded);
    connect(parts_.bridge, &LoopBridge::started, this, &RunController::onRigStarted);
    connect(parts_.bridge, &LoopBridge::startFailed, this, &RunController::onRigStartFailed);
}

bool RunController::startRun() {
    LoopBridge& bridge = *parts_.bridge;
    const session::RunState st = bridge.runState();
    if (st == session::RunState::Paused || st == session::RunState::Holding) {
        bridge.resume();  // logged by the run state machine
        parts_.actions->update();
        return true;
    }
    if (st == session::RunState::Tripped) {
        // Resume of a tripped run: refused by the machine (logged with its reason).
        parts_.messages->showStatus(tr("Resume: %1").arg(bridge.resume()), 8000);
        return false;
    }
    if (bridge.isActive() || bridge.isStarting()) return true;
    if (const auto why = bridge.machine().check(session::RunInput::Start); !why.accepted) {
        refuseStart(QString::fromStdString(why.reason), false);
        return false;
    }
    if (parts_.sweep->isLoading()) {
        parts_.messages->showError(tr("Cannot start"), tr("A sweep point is loading; start when it is shown."));
        return false;
    }
    const QString url = parts_.backend->url();
    if (!session::BackendUrl::namesSimulation(url.toStdString()) && !hardwareConfirmed_) return askHardwareStart();
    const SetupController& setup = *parts_.setupCtl;
    const auto cfg = setup.runnerConfig();
    if (cfg.supplies.empty()) {
        parts_.messages->showError(tr("Cannot start"), tr("Select at least one supply (fixed, VSPC, load sensing)."));
        return false;
    }
    // What this run runs with, kept with it whatever the setup becomes.
    auto run = std::make_unique<session::RunRecord>();
    run->experiment = setup.experiment();
    run->controller = control::controllerName(setup.controller());
    run->backend = url.toStdString();
    run->profile = parts_.setup->profile();
    run->params = cfg.params;
    session::RunRequest req;
    req.runner = cfg;
    // The shadow twin: its model is the run's parameters (a loaded parameter file among them).
    req.runner.twin.enabled = parts_.setup->twin();
    // On a rig, the thresholds it was commissioned with (TwinCommissioning), else the built-in
    // ones, and the twin says it is uncommissioned.
    if (run->hardware()) parts_.twin->applyTo(url, req.runner.twin);
    run->twin = req.runner.twin.enabled;  // exports carry the residual columns
    run->twinThresholds = req.runner.twin.monitor.threshold;
    req.backendUrl = run->backend;
    req.rig = parts_.backend->rig();
    req.speed = setup.speed();
    req.pauseAt_s = breakpoint_s_;
    // A rig's 1 kHz loop asks for real-time priority and locked memory, like ehss-cli does, so
    // it does not compete with chart redraws; a refusal is named in the status bar.
    req.realtimePriority = req.lockMemory = run->hardware();
    if (run->hardware()) {
        // Every rig run is recorded at full rate (the store keeps a bounded window and history).
        const QString path = hardwareRecordingPath();
        if (path.isEmpty()) return false;  // refused, the folder named
        req.recordPath = run->recordingPath = path.toStdString();
        req.onRecordFailure = parts_.setup->recordOnFailure();  // stop: a safety trip; continue: a banner
    }
    parts_.trips->clearForStart();
    if (run->hardware() && run->twin) {
        parts_.trips->setTwinCommissioning(parts_.twin->describe(url), req.runner.twin.baseline.empty());
    }
    session::SampleStore::Limits limits = run->store.limits();
    limits.recentSamples =
        session::SampleStore::samplesFor(fullResolutionWindow_s(), cfg.params.get("control.sample_time"));
    run->store.setLimits(limits);
    bool startedNow = false;
    const double speed = setup.speed();
    const QString describe =
        tr("run %1: %2, %3, %4 on %5, speed %6")
            .arg(parts_.library->runs().nextId())
            .arg(QString::fromStdString(run->experiment.id), QString::fromStdString(run->controller).toUpper(),
                 suppliesText(cfg.supplies), url,
                 run->hardware() ? tr("real time") : speed == 0.0 ? tr("as fast as possible") : QString("%1x").arg(speed));
    parts_.library->setStartingRun(run.get());  // the machine's first events are this run's
    try {
        startedNow = bridge.begin(req, run->store, describe.toStdString());
    } catch (const std::exception& e) {
        parts_.library->setStartingRun(nullptr);
        const bool unavailable = dynamic_cast<const session::BackendUnavailable*>(&e) != nullptr;
        refuseStart(QString::fromStdString(e.what()), unavailable);
        return false;
    }
    if (!startedNow) {  // a rig: connecting on the bridge's worker thread, the GUI stays live
        pendingRun_ = std::move(run);
        showConnecting(true);
        parts_.actions->update();
        return true;
    }
    finishStart(std::move(run));
    return true;
}

void RunController::showConnecting(bool on) {
    parts_.status->showBusy(on ? tr("Connecting to %1 ...").arg(parts_.backend->url()) : QString());
}

void RunController::onRigStarted() {
    showConnecting(false);
    if (pendingRun_) finishStart(std::move(pendingRun_));
}

void RunController::onRigStartFailed(const QString& message) {
    showConnecting(false);
    parts_.library->setStartingRun(nullptr);
    // The rig never ran: its recording (opened before the connect) holds no row; remove it.
    if (pendingRun_ && !pendingRun_->recordingPath.empty()) QFile::remove(QString::fromStdString(pendingRun_->recordingPath));
    pendingRun_.reset();
    // Core's words ("modbus://HOST:PORT: ..."), said to have failed the activation once, as
    // ehss-cli and the run JSON say it, in the GUI's language.
    refuseStart(coreText(QStringLiteral("activation failed: ") + message), false);
    parts_.actions->update();
}

void RunController::refuseStart(const QString& msg, bool unavailable) {
    // Nothing changed: the previous run stays shown and exportable.
    parts_.log->logEvent(QStringLiteral("refused"), tr("start refused (%1): %2").arg(parts_.backend->url(), msg));
    parts_.messages->showError(unavailable ? tr("Hardware backend not available") : tr("Cannot start the run"), msg,
                               unavailable ? "backendUnavailableDialog" : "errorDialog");
}

void RunController::finishStart(std::unique_ptr<session::RunRecord> run) {
    parts_.setupCtl->newRun();
    RunLibrary& library = *parts_.library;
    session::RunRecord& rec = library.addLiveRun(std::move(run));
    // The machine's events so far (start, connecting, approach or trip) belong to this run.
    parts_.log->adoptStartingRun(rec.id);
    library.displayRun(&rec);
    const bool live = session::isLive(parts_.bridge->runState());
    parts_.setup->setRunning(live);
    parts_.tuning->setRunning(live);
    if (!rec.recordingPath.empty()) {
        parts_.log->logEvent(QStringLiteral("record"),
                             tr("recording the run at full rate to %1").arg(QString::fromStdString(rec.recordingPath)));
    }
    parts_.status->newRun();  // the status bar names a refused real-time request once
    parts_.trips->runStarted();
    library.refreshRunsTable();
    parts_.actions->update();
}

QString RunController::recordingsFolder() const {
    const QString fallback = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/recordings";
    return parts_.settings->value("recordings/folder", fallback).toString();
}

double RunController::fullResolutionWindow_s() const {
    const double v = parts_.settings->value("charts/full_resolution_s", 120.0).toDouble();
    return std::isfinite(v) ? std::clamp(v, kFullResolutionMin_s, kFullResolutionMax_s) : 120.0;
}

bool RunController::setFullResolutionWindow_s(double seconds) {
    if (!(seconds >= kFullResolutionMin_s && seconds <= kFullResolutionMax_s)) return false;
    parts_.settings->setValue("charts/full_resolution_s", seconds);
    parts_.log->logEvent(QStringLiteral("preference"),
                         tr("charts keep %1 s at full resolution from the next run").arg(seconds));
    return true;
}

QString RunController::hardwareRecordingPath() {
    const QString dir = recordingsFolder();
    if (!QDir().mkpath(dir)) {
        parts_.messages->showError(tr("Cannot start the run"),
                                   tr("The recordings folder %1 cannot be created; every rig run is recorded there "
                                      "(setting recordings/folder).").arg(dir));
        return {};
    }
    const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    QString path = QDir(dir).filePath(QStringLiteral("rig-run-%1.mat").arg(stamp));
    for (int i = 2; QFileInfo::exists(path); ++i) path = QDir(dir).filePath(QStringLiteral("rig-run-%1-%2.mat").arg(stamp).arg(i));
    return path;
}

bool RunController::askHardwareStart() {
    // Once per session, before the first run that moves a real actuator.
    const session::RigConnection& rig = parts_.backend->rig();
    const QString url = parts_.backend->url();
    const SetupController& setup = *parts_.setupCtl;
    QString map = rig.registerMapFile.empty() ? tr("the built-in register map") : QString::fromStdString(rig.registerMapFile);
    const double x0 = setup.experiment().reference->evaluate(0.0).position_m * 1e3;
    auto* box = new QMessageBox(
        QMessageBox::Warning, tr("Start on the rig"),
        tr("Start %1 on the rig at %2 (%3, unit id %4)?\n\nThe actuator will move: first to x_d(0) = %5 mm "
           "at up to %6 mm/s if it rests elsewhere, then through the experiment. Esc is the emergency stop.")
            .arg(QString::fromStdString(setup.experiment().id), url, map,
                 rig.unitId < 0 ? tr("from the map") : QString::number(rig.unitId))
            .arg(num(x0, 'f', 1))
            .arg(num(setup.parameters().get("safety.approach_speed") * 1e3, 'g', 3)),
        QMessageBox::NoButton, parts_.window);
    box->setObjectName("hardwareStartDialog");
    auto* go = box->addButton(tr("Start on the rig"), QMessageBox::AcceptRole);
    go->setObjectName("hardwareStartButton");
    box->addButton(QMessageBox::Cancel);
    box->setDefaultButton(QMessageBox::Cancel);
    box->setAttribute(Qt::WA_DeleteOnClose);
    connect(box, &QMessageBox::finished, this, [this, box, go](int) {
        const QString url = parts_.backend->url();
        if (box->clickedButton() != go) {
            parts_.log->logEvent(QStringLiteral("start"), tr("hardware start on %1 cancelled by the operator").arg(url));
            return;
        }
        hardwareConfirmed_ = true;
        parts_.log->logEvent(QStringLiteral("start"), tr("hardware start on %1 confirmed by the operator").arg(url));
        startRun();
    });
    box->open();
    return false;
}

void RunController::pauseRun() {
    const session::RunState st = parts_.bridge->runState();
    if (st == session::RunState::Paused || st == session::RunState::Holding) {
        startRun();
        return;
    }
    if (const QString why = parts_.bridge->pause(); !why.isEmpty()) parts_.messages->showStatus(tr("Pause: %1").arg(why), 8000);
    parts_.actions->update();
}

void RunController::stepRun() {
    if (const QString why = parts_.bridge->step(); !why.isEmpty()) parts_.messages->showStatus(tr("Step: %1").arg(why), 8000);
    parts_.actions->update();
}

void RunController::stopRun() {
    if (const QString why = parts_.bridge->stop(); !why.isEmpty()) parts_.messages->showStatus(tr("Stop: %1").arg(why), 8000);
    parts_.actions->update();
}

void RunController::onRunStateChanged(int state) {
    // Logged by the machine (EventLog); the actions follow it themselves (RunActions).
    if (!session::isLive(static_cast<session::RunState>(state))) {
        parts_.setup->setRunning(false);
        parts_.tuning->setRunning(false);
    }
    emit runStateChanged(state);
}

void RunController::onRunEnded(bool ok, const QString& message) {
    RunLibrary& library = *parts_.library;
    EventLog& log = *parts_.log;
    session::RunRecord* rec = library.recordingRun();
    if (rec && parts_.bridge->result()) {
        rec->result = *parts_.bridge->result();  // the failure itself is logged by the machine
        for (const auto& lane : rec->result->lanes) {
            if (lane.twinAlarmsDropped == 0) continue;
            log.logEvent(QStringLiteral("twin"),
                         tr("twin: %1 more alarm(s) of %2 not listed: a run keeps its first %3 per lane")
                             .arg(lane.twinAlarmsDropped)
                             .arg(supplyTitle(static_cast<int>(lane.supply)))
                             .arg(rig::ResidualMonitor::kMaxAlarms));
        }
    }
    QString recordingFailure;
    if (rec && !rec->recordingPath.empty() && parts_.bridge->session()) {
        const session::Session& se = *parts_.bridge->session();
        const QString path = QString::fromStdString(rec->recordingPath);
        if (se.recordError().empty()) {
            rec->exported = true;  // the full-rate record is on disk: nothing to lose on close
            log.logEvent(QStringLiteral("record"), tr("recorded %1 rows to %2 (%3 samples dropped)")
                                                       .arg(se.recordedRows()).arg(path).arg(se.recordDropped()));
        } else {
            recordingFailure = tr("The recording %1 is incomplete: %2 (%3 rows are on disk).")
                                   .arg(path, QString::fromStdString(se.recordError()))
                                   .arg(se.recordedRows());
            log.logEvent(QStringLiteral("failure"), recordingFailure);
        }
    }
    library.liveRunEnded();
    parts_.tuning->setRunning(false);
    if (rec && library.shownId() == rec->id) library.displayRun(rec);  // the paper-style estimates are known now
    library.refreshRunsTable();
    library.redrawNow();
    parts_.actions->update();
    if (!ok) parts_.messages->showError(tr("Run failed"), message);
    else if (!recordingFailure.isEmpty()) parts_.messages->showError(tr("Recording failed"), recordingFailure, "recordingErrorDialog");
    else parts_.messages->showStatus(tr("run finished"), 5000);
}

void RunController::resetRun() {
    const session::RunRecord* r = parts_.library->shownRun();
    if (r && r->hasSamples() && !r->exported && !discardWithoutAsking_) {
        parts_.messages->askDiscard(QStringLiteral("discardRunDialog"), tr("Discard the run?"),
                                    tr("%1 has not been exported. Reset discards it.").arg(QString::fromStdString(r->describe())),
                                    [this] { discardShownRun(); });
        return;
    }
    discardShownRun();
}

void RunController::discardShownRun() {
    LoopBridge& bridge = *parts_.bridge;
    if (bridge.isActive()) {
        bridge.stop();
        const auto deadline = QDateTime::currentMSecsSinceEpoch() + 2000;
        while (bridge.isActive() && QDateTime::currentMSecsSinceEpoch() < deadline) {
            bridge.drain();
            QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents, 5);
        }
    }
    parts_.library->discardShown();
    parts_.setup->setRunning(false);
    parts_.tuning->setRunning(false);
    parts_.library->refreshRunsTable();
    parts_.actions->update();
    emit runStateChanged(static_cast<int>(bridge.runState()));
}

}  // namespace ehss::ui
