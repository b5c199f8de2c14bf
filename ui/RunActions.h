#pragma once
// The run toolbar's actions (Start / Resume, Pause, Step, Stop, Reset, Emergency stop, Re-arm)
// and what the run state machine's state enables of them; each state change updates them. The
// emergency stop and re-arm go to the bridge (accepted in every state, logged by the machine);
// the others to the RunController. Parts read: bridge, control, sweep, setup, tuning, messages,
// status.
#include <QObject>
#include <vector>

#include "WindowParts.h"

class QAction;
class QWidget;

namespace ehss::ui {

class RunActions : public QObject {
    Q_OBJECT
public:
    // style: where the icons come from (the window).
    RunActions(const WindowParts& parts, QWidget* style);

    QAction* start() const { return start_; }
    QAction* rearm() const { return rearm_; }
    // Start, Pause, Step, Stop, Reset: the Run menu's and the toolbar's first group.
    std::vector<QAction*> runGroup() const { return {start_, pause_, step_, stop_, reset_}; }
    // Emergency stop, Re-arm: the second group.
    std::vector<QAction*> safetyGroup() const { return {estop_, rearm_}; }
    // Start becomes Resume when paused.
    static QString startText(bool paused) { return paused ? tr("&Resume") : tr("&Start"); }

    void update();

private:
    const WindowParts& parts_;
    QAction* start_ = nullptr;
    QAction* pause_ = nullptr;
    QAction* stop_ = nullptr;
    QAction* reset_ = nullptr;
    QAction* step_ = nullptr;
    QAction* estop_ = nullptr;
    QAction* rearm_ = nullptr;
};

}  // namespace ehss::ui
