#pragma once
// The event log: one line per event with wall time and the experiment clock, in the dock's list
// (widget()) and in the run it happened in (its own events, exported with it). The run state
// machine's events (LoopBridge::runEvent) are logged here as they come; other kinds (export,
// edit, setup, record, twin, ...) through logEvent(). Parts read: bridge, library.
#include <QObject>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <limits>
#include <vector>

#include "WindowParts.h"

class QListWidget;

namespace ehss::session {
struct RunStateEvent;
}

namespace ehss::ui {

class EventLog : public QObject {
    Q_OBJECT
public:
    // One line; edits carry their run and snapshot version to show when applied.
    struct Line {
        QString wallTime;  // hh:mm:ss.zzz
        double t_s;        // the experiment clock (NaN: none)
        bool approach = false;  // t_s is on the approach, before the experiment's t = 0
        QString kind;
        QString text;
        int runId = 0;  // -1: the run being started (its id is known once it joins the history)
        std::uint64_t version = 0;
        double appliedAt_s = std::numeric_limits<double>::quiet_NaN();
    };
    static constexpr int kMaxLines = 2000;

    EventLog(const WindowParts& parts, QObject* parent);
    QListWidget* widget() const { return list_; }

    // A line on the live run's clock (NaN: the live run's, if any; negative and labelled during
    // the approach); it also goes to the live run's own events.
    void logEvent(const QString& kind, const QString& text, double t_s = std::numeric_limits<double>::quiet_NaN());
    void add(const Line& line);
    // The edit with this snapshot version in run runId (0: none) was applied at t_s.
    void markApplied(int runId, std::uint64_t version, double t_s);
    // The lines of the run being started belong to run runId now.
    void adoptStartingRun(int runId);
    QStringList lines() const;
    // hh:mm:ss.zzz now, the wall time of a line.
    static QString wallTimeNow();

private:
    void onRunEvent(const session::RunStateEvent& e);
    QString text(const Line& l) const;
    void refresh();

    const WindowParts& parts_;
    std::vector<Line> lines_;
    QListWidget* list_;
};

}  // namespace ehss::ui
