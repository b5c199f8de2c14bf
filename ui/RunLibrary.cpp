#include "RunLibrary.h"

#include "CoreText.h"

#include <QTabWidget>
#include <algorithm>
#include <array>
#include <cmath>

#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "RunsPanel.h"
#include "SetupController.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "WindowMessages.h"

namespace ehss::ui {

RunLibrary::RunLibrary(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {
    parts_.charts->setStore(&idleStore_);
    connect(parts_.bridge, &LoopBridge::batchArrived, this, [this](int) { redrawFrame(); });
    connect(parts_.runsPanel, &RunsPanel::showRequested, this, &RunLibrary::showRun);
    connect(parts_.runsPanel, &RunsPanel::overlayRequested, this, &RunLibrary::overlayRun);
    connect(parts_.runsPanel, &RunsPanel::overlayCleared, this, [this] { overlayRun(0); });
}

const session::SampleStore& RunLibrary::store() const {
    const session::RunRecord* r = shownRun();
    return r ? r->store : idleStore_;
}

void RunLibrary::setIdleLanes(const std::vector<model::SupplyKind>& supplies) {
    std::vector<int> lanes;
    for (auto s : supplies) lanes.push_back(static_cast<int>(s));
    idleStore_.setLanes(lanes);
}

QString RunLibrary::runCaption(const session::RunRecord& run) const {
    const session::RunRecord* latest = runs_.empty() ? nullptr : &runs_.at(runs_.size() - 1);
    const QString who = latest == &run ? tr("last run") : coreText(run.label);
    return tr("%1: %2, %3, %4 (%5)")
        .arg(who, QString::fromStdString(run.experiment.id), QString::fromStdString(run.controller).toUpper(),
             QString::fromStdString(run.backend), coreText(run.label));
}

session::RunRecord& RunLibrary::addRun(std::unique_ptr<session::RunRecord> run) {
    if (runs_.size() >= session::RunHistory::kMaxRuns) {
        // The oldest run goes: nothing may point at its store when it does.
        const session::RunRecord& oldest = runs_.at(0);
        if (overlayId_ == oldest.id) {
            overlayId_ = 0;
            parts_.charts->setOverlay(nullptr, {});
        }
        if (shownId_ == oldest.id) {
            shownId_ = 0;
            parts_.charts->setStore(&idleStore_);
        }
        parts_.bridge->forgetStore(&oldest.store);
    }
    return runs_.add(std::move(run));
}

session::RunRecord& RunLibrary::addLiveRun(std::unique_ptr<session::RunRecord> run) {
    session::RunRecord& rec = addRun(std::move(run));
    startingRun_ = nullptr;
    recordingId_ = rec.id;
    lastLiveId_ = rec.id;
    overlayId_ = 0;
    return rec;
}

session::RunRecord& RunLibrary::addSweepRun(std::unique_ptr<session::RunRecord> run, bool asOverlay) {
    const int keepShown = shownId_;
    session::RunRecord& rec = addRun(std::move(run));
    if (asOverlay) {
        overlayId_ = rec.id;
        displayRun(runs_.find(keepShown));
    } else {
        displayRun(&rec);
    }
    return rec;
}

void RunLibrary::discardShown() {
    if (session::RunRecord* r = runs_.find(shownId_)) {
        parts_.log->logEvent(QStringLiteral("reset"), tr("%1 discarded").arg(QString::fromStdString(r->label)));
        parts_.bridge->forgetStore(&r->store);
        if (recordingId_ == r->id) recordingId_ = 0;
        runs_.remove(r->id);
    }
    setIdleLanes(parts_.setup->supplies());
    overlayId_ = 0;
    displayRun(nullptr);
}

void RunLibrary::displayRun(session::RunRecord* run) {
    ChartsPanel& charts = *parts_.charts;
    EnergyPanel& energy = *parts_.energy;
    shownId_ = run ? run->id : 0;
    if (!runs_.find(overlayId_)) overlayId_ = 0;
    const session::RunRecord* overlay = runs_.find(overlayId_);
    charts.setStore(run ? &run->store : &idleStore_);
    charts.setTripIntervals(run ? run->trips : std::vector<std::pair<double, double>>{});
    charts.setTwin(run && run->twin);
    // The residual chart over the thresholds the run's monitor judged by.
    charts.setResidualThresholds(run ? run->twinThresholds : rig::MonitorConfig{}.threshold);
    charts.setOverlay(overlay ? &overlay->store : nullptr, overlay ? overlayLabel(*overlay, run) : QString());
    energy.clear();
    if (run) {
        // The run's own experiment and its paper figures, never the one chosen since.
        charts.setDuration(run->experiment.duration_s);
        energy.setExperiment(run->experiment);
        energy.setCaption(runCaption(*run));
        std::array<double, 3> est{std::nan(""), std::nan(""), std::nan("")};
        if (run->hardware() && run->result) {
            if (run->store.laneOfSupply(0) < 0) est[0] = run->result->paperFixed_J;
            if (run->store.laneOfSupply(1) < 0) est[1] = run->result->paperVspc_J;
        }
        energy.setEstimates(est);
        // Every figure covers what ran, the same interval for every supply; an early end says so.
        if (const auto& r = run->result) {
            if (r->complete) {
                energy.setCoverage(tr("Complete: t = 0 - %1 s for every supply.").arg(num(r->duration_s, 'f', 2)), false);
            } else {
                energy.setCoverage(
                    tr("INCOMPLETE (%1): every figure covers t = 0 - %2 s of the planned %3 s, the same interval "
                       "for every supply.")
                        .arg(coreText(r->incompleteReason), num(std::max(0.0, r->duration_s), 'f', 2),
                             num(r->plannedDuration_s, 'f', 1)),
                    true);
            }
        } else {
            energy.setCoverage({}, false);
        }
    } else {
        const experiment::Experiment& e = parts_.setupCtl->experiment();
        energy.setCoverage({}, false);
        charts.setDuration(e.duration_s);
        energy.setExperiment(e);
        energy.setCaption(tr("no run yet: %1 (the paper's figures for it)").arg(QString::fromStdString(e.id)));
    }
    redrawNow();
    parts_.status->update();
}

void RunLibrary::refreshRunsTable() { parts_.runsPanel->setRuns(runs_, shownId_, overlayId_); }

void RunLibrary::showWholeRun() {
    parts_.charts->setViewMode(ChartsPanel::ViewMode::WholeRun);
    parts_.centralTabs->setCurrentWidget(parts_.charts);
}

bool RunLibrary::showRun(int runId) {
    session::RunRecord* r = runs_.find(runId);
    if (!r) {
        parts_.messages->showError(
            tr("Runs"), tr("run %1 is no longer kept (the last %2 runs are)").arg(runId).arg(session::RunHistory::kMaxRuns));
        return false;
    }
    if (parts_.bridge->isActive()) {
        parts_.messages->showError(tr("Run in progress"), tr("Stop the live run before showing another one."));
        return false;
    }
    if (overlayId_ == runId) overlayId_ = 0;
    displayRun(r);
    showWholeRun();
    refreshRunsTable();
    parts_.messages->showStatus(tr("showing %1").arg(QString::fromStdString(r->describe())), 5000);
    return true;
}

bool RunLibrary::overlayRun(int runId) {
    const session::RunRecord* r = runs_.find(runId);
    if (runId != 0 && !r) return false;
    overlayId_ = runId;
    parts_.charts->setOverlay(r ? &r->store : nullptr, r ? overlayLabel(*r, shownRun()) : QString());
    redrawNow();
    refreshRunsTable();
    return true;
}

void RunLibrary::redrawFrame() {
    parts_.charts->redraw();
    const session::SampleStore& s = store();
    std::array<const experiment::Sample*, 3> last{};
    for (int k = 0; k < 3; ++k) last[static_cast<std::size_t>(k)] = s.last(s.laneOfSupply(k));
    parts_.energy->update(last);
}

void RunLibrary::redrawNow() {
    redrawFrame();
    parts_.energy->showLatestNow();  // outside the stream (end, load, screenshot): nothing held back
}

}  // namespace ehss::ui
