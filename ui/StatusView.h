#pragma once
// The status bar: backend, run state (a latched trip in red), the shadow twin's last warning,
// the clock, the real-time factor and the loop's statistics, and a busy bar (a rig connecting,
// a sweep point loading). It follows the bridge's status and the run state machine's events
// (LoopBridge::statusUpdated, runEvent);
// a refused real-time request of the live run is named once. Parts read: bridge, library,
// backend, setupCtl, log, messages.
#include <QObject>
#include <QString>

#include "WindowParts.h"

class QLabel;
class QProgressBar;
class QStatusBar;

namespace ehss::ui {

class ElidedLabel;

class StatusView : public QObject {
    Q_OBJECT
public:
    StatusView(const WindowParts& parts, QStatusBar* bar);
    // The label the twin's alarms are shown in (TripDisplay's), between the state and the clock.
    ElidedLabel* twinLabel() const { return twinLabel_; }
    void update();
    // The busy bar with text as the message; empty: hidden, the message cleared.
    void showBusy(const QString& text);
    // A new live run: its refused real-time request is named again.
    void newRun() { realtimeReported_ = false; }

private:
    const WindowParts& parts_;
    QStatusBar* bar_;
    ElidedLabel* backendLabel_ = nullptr;
    ElidedLabel* stateLabel_ = nullptr;
    ElidedLabel* twinLabel_ = nullptr;  // the last twin alarm of the live run (hidden: none)
    QLabel* timeLabel_ = nullptr;
    QLabel* rtfLabel_ = nullptr;
    ElidedLabel* loopLabel_ = nullptr;
    QProgressBar* busyBar_ = nullptr;
    bool realtimeReported_ = false;  // the live run's refused real-time request was named
};

}  // namespace ehss::ui
