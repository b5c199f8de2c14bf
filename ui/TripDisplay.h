#pragma once
// What the operator must not miss: the banner above the charts follows the run state machine
// (a trip and its cause, the approach, a held rig; a re-arm clears it; a warning the run goes
// on with, e.g. its recording failed, until the next run), the run's trips are
// shaded on its charts, and the shadow twin's alarms go to the event log and the status bar. A
// twin alarm shortly before a trip is named in the banner as its likely cause. Parts read:
// bridge, banner, charts, library, log, messages.
#include <QObject>
#include <QString>
#include <limits>

#include "WindowParts.h"

namespace ehss::rig {
struct TwinAlarm;
}
namespace ehss::session {
struct RunStateEvent;
}

namespace ehss::ui {

class ElidedLabel;

class TripDisplay : public QObject {
    Q_OBJECT
public:
    // twinLabel: the status bar's (StatusView::twinLabel()).
    TripDisplay(const WindowParts& parts, ElidedLabel* twinLabel, QObject* parent);
    // A run is about to start: no trip, no twin warning, no phase shown.
    void clearForStart();
    // The run joined the history: a trip names only its own twin alarms.
    void runStarted() { lastTwinAlarm_s_ = std::numeric_limits<double>::quiet_NaN(); }
    // A rig run with a twin starts: its commissioning (TwinCommissioning::describe). An
    // uncommissioned twin says so in the status bar for the whole run, in the event log, and in
    // each alarm it raises.
    void setTwinCommissioning(const QString& text, bool uncommissioned);

    // A trip within this time after a twin alarm names the alarm as its likely cause.
    static constexpr double kTwinCauseWindow_s = 5.0;

private:
    void onRunEvent(const session::RunStateEvent& e);
    void showTrip(const QString& cause, double t_s);
    void onTwinAlarm(int supply, const rig::TwinAlarm& alarm);

    const WindowParts& parts_;
    ElidedLabel* twinLabel_;
    double lastTwinAlarm_s_ = std::numeric_limits<double>::quiet_NaN();
    QString lastTwinAlarmText_;
    QString uncommissioned_;  // the note of an uncommissioned twin in this run, else empty
};

}  // namespace ehss::ui
