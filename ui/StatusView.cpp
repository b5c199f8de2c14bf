#include "StatusView.h"

#include "CoreText.h"

#include <QFileInfo>
#include <QProgressBar>
#include <QStatusBar>
#include <cstring>

#include "BackendSettings.h"
#include "Channels.h"
#include "ElidedLabel.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "RunLibrary.h"
#include "SetupController.h"
#include "WindowMessages.h"

namespace ehss::ui {

namespace {
QString us(double s) { return num(s * 1e6, 'f', 0) + QStringLiteral(" µs"); }
}  // namespace

StatusView::StatusView(const WindowParts& parts, QStatusBar* bar) : QObject(bar), parts_(parts), bar_(bar) {
    // Numbers get fixed widths (no jitter as they change); backend, state and the loop
    // statistics elide to the room they get and carry the full text in their tooltip, so the
    // state and its cause ("TRIPPED: ...") are never cut without a way to read them.
    auto mk = [this](auto* l, const char* name, int w, int stretch) {
        l->setObjectName(name);
        l->setContentsMargins(6, 0, 6, 0);
        if (w > 0) l->setFixedWidth(w);
        bar_->addPermanentWidget(l, stretch);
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
    // The loop's figures as they come, and the state after each event of the run state machine.
    connect(parts_.bridge, &LoopBridge::statusUpdated, this, &StatusView::update);
    connect(parts_.bridge, &LoopBridge::runEvent, this, &StatusView::update);
}

void StatusView::showBusy(const QString& text) {
    if (!busyBar_) {
        busyBar_ = new QProgressBar(bar_);
        busyBar_->setObjectName("connectingProgress");
        busyBar_->setRange(0, 0);  // busy
        busyBar_->setMaximumWidth(120);
        busyBar_->setTextVisible(false);
        bar_->addPermanentWidget(busyBar_);
    }
    busyBar_->setVisible(!text.isEmpty());
    parts_.messages->showStatus(text);
}

void StatusView::update() {
    const LoopBridge& bridge = *parts_.bridge;
    const auto st = bridge.status();
    const QString url = parts_.backend->url();
    const session::RigConnection& rig = parts_.backend->rig();
    QString details = url;
    if (url.startsWith("modbus")) {  // the connection settings, in the tooltip
        details += tr(" · map %1 · timeout %2 ms · unit %3")
                       .arg(rig.registerMapFile.empty() ? tr("built-in")
                                                        : QFileInfo(QString::fromStdString(rig.registerMapFile)).fileName())
                       .arg(num(rig.replyTimeout_s * 1e3, 'g', 4))
                       .arg(rig.unitId < 0 ? tr("from map") : QString::number(rig.unitId));
    }
    backendLabel_->setFullText(tr("backend: %1").arg(url), details);
    const session::RunRecord* shown = parts_.library->shownRun();
    // The run state machine's state, in words; a shown older run is a review.
    const session::RunState rs = bridge.runState();
    QString state = runStateText(rs);
    if (!session::isLive(rs) && shown && shown->id != parts_.library->lastLiveId()) {
        state = tr("review %1").arg(QString::fromStdString(shown->label));
    } else if (!session::isLive(rs) && !shown) {
        state = tr("ready");
    }
    const bool tripped = bridge.interlockTripped();
    if (tripped) state = tr("TRIPPED: %1").arg(coreText(bridge.interlockCause()));
    stateLabel_->setStyleSheet(tripped ? QStringLiteral("color: #c0392b; font-weight: bold;") : QString());
    stateLabel_->setFullText(tr("state: %1").arg(state));
    double t = st.experimentTime_s;
    double dur = bridge.hasRun() ? st.duration_s : parts_.setupCtl->experiment().duration_s;
    if (shown && !bridge.isActive()) {
        // A run ended or under review: its own clock and duration, not the bridge's last run's
        // nor the experiment chosen since.
        t = shown->store.endTime_s();
        dur = shown->experiment.duration_s;
    }
    timeLabel_->setText(tr("t = %1 / %2 s").arg(num(t, 'f', 2)).arg(num(dur, 'f', 1)));
    rtfLabel_->setText(tr("RTF %1x").arg(num(st.realTimeFactor, 'f', 2)));
    QString loop = tr("ticks %1 · skipped %2 · slips %3 · overruns %4")
                       .arg(st.ticksDone).arg(st.ticksSkipped).arg(st.clockSlips).arg(st.overruns);
    if (st.lateness.count > 0) {
        loop += tr(" · late p50 %1 p99 %2 p99.9 %3 max %4")
                    .arg(us(st.lateness.p50_s), us(st.lateness.p99_s), us(st.lateness.p999_s), us(st.lateness.max_s));
    }
    loop += tr(" · drops %1").arg(st.samplesDropped);
    if (st.fifoRequested) loop += st.fifoGranted ? tr(" · FIFO") : tr(" · FIFO refused (errno %1)").arg(st.fifoErrno);
    if (st.realtimeApplied && st.fifoRequested && !st.fifoGranted && !realtimeReported_ && bridge.isActive()) {
        realtimeReported_ = true;
        const QString why = tr("Real-time priority refused (%1): the 1 kHz loop competes with the desktop and may "
                               "trip on overload. Grant this user rtprio 80 and memlock unlimited "
                               "(/etc/security/limits.conf) or run with CAP_SYS_NICE and CAP_IPC_LOCK.")
                                .arg(QString::fromLocal8Bit(std::strerror(st.fifoErrno)));
        parts_.messages->showStatus(why, 20000);
        parts_.log->logEvent(QStringLiteral("realtime"),
                             tr("real-time priority refused (%1); memory lock %2")
                                 .arg(QString::fromLocal8Bit(std::strerror(st.fifoErrno)),
                                      st.mlockGranted ? tr("granted")
                                                      : tr("refused (%1)").arg(QString::fromLocal8Bit(std::strerror(st.mlockErrno)))));
    }
    rig::LinkStats link;
    if (bridge.linkStats(link)) {
        loop += tr(" · modbus %1 transactions, %2 failed, %3 re-read, round trip p50 %4 p99 %5 max %6")
                    .arg(link.transactions)
                    .arg(link.failures)
                    .arg(link.sampleRereads)
                    .arg(us(link.roundTripP50_s), us(link.roundTripP99_s), us(link.roundTripMax_s));
    }
    loopLabel_->setFullText(loop);
}

}  // namespace ehss::ui
