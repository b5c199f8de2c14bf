#include "EventLog.h"

#include "CoreText.h"

#include <QDateTime>
#include <QListWidget>
#include <cmath>

#include "LoopBridge.h"
#include "RunLibrary.h"

namespace ehss::ui {

EventLog::EventLog(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {
    list_ = new QListWidget;
    list_->setObjectName("eventLog");
    // Readable at the dock's width: lines wrap (the full line is also the item's tooltip).
    list_->setWordWrap(true);
    list_->setTextElideMode(Qt::ElideNone);
    list_->setResizeMode(QListView::Adjust);
    list_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    connect(parts_.bridge, &LoopBridge::runEvent, this, &EventLog::onRunEvent);
}

QString EventLog::wallTimeNow() { return QTime::currentTime().toString("hh:mm:ss.zzz"); }

void EventLog::logEvent(const QString& kind, const QString& text, double t_s) {
    session::RunRecord* rec = parts_.library->recordingRun();
    bool approach = false;
    if (!std::isfinite(t_s) && rec && parts_.bridge->session()) {
        // The experiment clock, the one every line and chart uses (the approach is negative).
        const session::RunClock c = parts_.bridge->session()->clock();
        t_s = c.experimentTime_s;
        approach = c.approach;
    }
    Line l{wallTimeNow(), t_s, approach, kind, text};
    if (rec) {
        l.runId = rec->id;
        rec->events.push_back({QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString(), t_s,
                               kind.toStdString(), text.toStdString()});
    }
    add(l);
}

void EventLog::onRunEvent(const session::RunStateEvent& e) {
    // The line, on the machine's own clocks; the run's own events (exported with it).
    Line l{QString::fromStdString(e.wallTime).mid(11, 12), e.clock.experimentTime_s, e.clock.approach,
           QString::fromStdString(e.kind), QString::fromStdString(e.text)};
    session::RunRecord* recording = parts_.library->recordingRun();
    session::RunRecord* rec = recording ? recording : parts_.library->startingRun();
    if (rec) {
        l.runId = recording ? rec->id : -1;  // a starting run's id is known once it is added
        rec->events.push_back({e.wallTime, e.clock.experimentTime_s, e.kind, e.text});
    }
    add(l);
}

void EventLog::add(const Line& line) {
    lines_.push_back(line);
    refresh();
}

void EventLog::markApplied(int runId, std::uint64_t version, double t_s) {
    for (auto& l : lines_) {
        if (l.runId == runId && l.version == version) l.appliedAt_s = t_s;
    }
    refresh();
}

void EventLog::adoptStartingRun(int runId) {
    for (auto& l : lines_) {
        if (l.runId == -1) l.runId = runId;
    }
}

QString EventLog::text(const Line& l) const {
    // Wall time, then the experiment clock (labelled during the approach, before its t = 0).
    const QString t = !std::isfinite(l.t_s) ? QStringLiteral("t –")
                      : l.approach          ? tr("t = %1 s (approach)").arg(num(l.t_s, 'f', 3))
                                            : tr("t = %1 s").arg(num(l.t_s, 'f', 3));
    // Core's kinds and texts (the run state machine's) in the GUI's language (CoreText.h); the
    // run's own events keep core's English for its exports.
    QString out = QStringLiteral("%1 · %2 · %3: %4").arg(l.wallTime, t, coreText(l.kind), coreText(l.text));
    if (l.version) {
        out += std::isfinite(l.appliedAt_s) ? tr(" (applied at t = %1 s)").arg(num(l.appliedAt_s, 'f', 3)) : tr(" (pending)");
    }
    return out;
}

QStringList EventLog::lines() const {
    QStringList out;
    for (const auto& l : lines_) out << text(l);
    return out;
}

void EventLog::refresh() {
    if (lines_.size() > static_cast<std::size_t>(kMaxLines)) lines_.erase(lines_.begin(), lines_.end() - kMaxLines);
    // Lines only change at the end (new) or in their applied time: update in place.
    while (list_->count() > static_cast<int>(lines_.size())) delete list_->takeItem(0);
    for (std::size_t i = 0; i < lines_.size(); ++i) {
        const QString t = text(lines_[i]);
        QListWidgetItem* item = static_cast<int>(i) < list_->count() ? list_->item(static_cast<int>(i)) : nullptr;
        if (!item) {
            item = new QListWidgetItem;
            list_->addItem(item);
        }
        if (item->text() != t) {
            item->setText(t);
            item->setToolTip(t);
        }
    }
    list_->scrollToBottom();
}

}  // namespace ehss::ui
