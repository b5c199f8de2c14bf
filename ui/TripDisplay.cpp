#include "TripDisplay.h"

#include "CoreText.h"
#include "EnergyPanel.h"

#include <cmath>

#include "Channels.h"
#include "ChartsPanel.h"
#include "ElidedLabel.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "RunBanner.h"
#include "RunLibrary.h"
#include "TwinCauses.h"
#include "WindowMessages.h"

namespace ehss::ui {

TripDisplay::TripDisplay(const WindowParts& parts, ElidedLabel* twinLabel, QObject* parent)
    : QObject(parent), parts_(parts), twinLabel_(twinLabel) {
    connect(parts_.bridge, &LoopBridge::runEvent, this, &TripDisplay::onRunEvent);
    connect(parts_.bridge, &LoopBridge::twinAlarm, this, &TripDisplay::onTwinAlarm);
}

void TripDisplay::clearForStart() {
    // A new run starts untripped and without twin alarms; its first drain (inside begin) may
    // already show its approach.
    parts_.banner->clearTrip();
    parts_.banner->showWarning({});
    twinLabel_->hide();
    uncommissioned_.clear();
    parts_.banner->showPhase({});
}

void TripDisplay::setTwinCommissioning(const QString& text, bool uncommissioned) {
    uncommissioned_ = uncommissioned ? text : QString();
    parts_.log->logEvent(QStringLiteral("twin"), tr("shadow twin %1").arg(text));
    if (!uncommissioned) return;
    twinLabel_->setFullText(tr("twin uncommissioned: built-in thresholds"),
                            tr("The shadow twin %1. Run > Commission twin… after clean runs on this rig.").arg(text));
    twinLabel_->show();
}

void TripDisplay::onRunEvent(const session::RunStateEvent& e) {
    using session::RunState;
    RunLibrary& library = *parts_.library;
    // The banner follows the state: a trip (its cause), the approach, a held rig; a warning the
    // run goes on with (a failed recording) stays beside them until the next run.
    if (e.kind == "warning") {
        parts_.banner->showWarning(QString::fromStdString(e.text));
        parts_.messages->showStatus(tr("WARNING: %1").arg(coreText(QString::fromStdString(e.text))), 15000);
    } else if (e.to == RunState::Tripped && e.from != RunState::Tripped) {
        showTrip(QString::fromStdString(parts_.bridge->machine().tripCause()), e.clock.experimentTime_s);
    } else if (e.kind == "rearm") {
        if (session::RunRecord* r = library.find(library.lastLiveId());
            r && !r->trips.empty() && std::isinf(r->trips.back().second)) {
            r->trips.back().second = r->trips.back().first;  // the run ended at its trip
            if (r->id == library.shownId()) parts_.charts->setTripIntervals(r->trips);
        }
        parts_.banner->clearTrip();
    } else if (e.to == RunState::Approaching) {
        parts_.banner->showPhase(tr("Approach: %1").arg(QString::fromStdString(e.text)));
    } else if (e.to == RunState::Holding) {
        parts_.banner->showPhase(tr("Paused on the rig: the loop keeps running and holds the actuator where the "
                                    "reference stopped. Resume (F5) continues the experiment."));
    } else if (e.from != e.to) {
        parts_.banner->showPhase({});
    }
}

void TripDisplay::showTrip(const QString& cause, double t_s) {
    RunLibrary& library = *parts_.library;
    if (session::RunRecord* rec = library.recordingRun()) {
        rec->trips.emplace_back(t_s, std::numeric_limits<double>::infinity());
        if (rec->id == library.shownId()) parts_.charts->setTripIntervals(rec->trips);
    }
    parts_.banner->showPhase({});
    // A twin alarm shortly before the trip is its likely cause: named in the banner.
    QString likely;
    if (std::isfinite(lastTwinAlarm_s_) && std::isfinite(t_s) && t_s - lastTwinAlarm_s_ <= kTwinCauseWindow_s &&
        t_s >= lastTwinAlarm_s_ - 1e-9) {
        likely = tr("%1 (shadow twin, %2 s before the trip)").arg(lastTwinAlarmText_).arg(num(t_s - lastTwinAlarm_s_, 'f', 2));
    }
    parts_.banner->showTrip(cause, t_s, likely);
    parts_.messages->showStatus(tr("SAFETY TRIP: %1").arg(coreText(cause)), 15000);
    // The run has ended at the trip: the energy panel says so at once, not only after Stop.
    if (const session::RunRecord* rec = library.recordingRun(); rec && rec->id == library.shownId() && std::isfinite(t_s)) {
        parts_.energy->setCoverage(tr("TRIPPED (%1): the run has ended; every figure covers t = 0 - %2 s of the planned "
                                      "%3 s, the same interval for every supply.")
                                       .arg(coreText(cause), num(std::max(0.0, t_s), 'f', 2),
                                            num(rec->experiment.duration_s, 'f', 1)),
                                   true);
    }
}

void TripDisplay::onTwinAlarm(int supply, const rig::TwinAlarm& alarm) {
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
                             .arg(num(alarm.statistic * unit.scale, 'g', 3))
                             .arg(u)
                             .arg(num(alarm.threshold * unit.scale, 'g', 3))
                             .arg(num(alarm.mean * unit.scale, 'g', 3))
                             .arg(num(alarm.t_s, 'f', 2))
                             .arg(twinCauseText(alarm.cause)) +
                         (uncommissioned_.isEmpty() ? QString() : tr(" (uncommissioned twin: built-in thresholds)"));
    parts_.log->logEvent(QStringLiteral("twin"), text, alarm.t_s);
    lastTwinAlarm_s_ = alarm.t_s;
    lastTwinAlarmText_ = tr("%1: %2").arg(name, twinCauseText(alarm.cause));
    // A warning in the status bar (the whole alarm in its tooltip); the red banner is for
    // safety trips only.
    twinLabel_->setFullText(tr("twin warning: %1 residual at t = %2 s: %3")
                                    .arg(name)
                                    .arg(num(alarm.t_s, 'f', 2))
                                    .arg(twinCauseText(alarm.cause)) +
                                (uncommissioned_.isEmpty() ? QString() : tr(" (uncommissioned)")),
                            text);
    twinLabel_->show();
}

}  // namespace ehss::ui
