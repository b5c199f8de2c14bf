#include "RunActions.h"

#include <QAction>
#include <QStyle>
#include <QWidget>

#include "LoopBridge.h"
#include "RunController.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "SweepLoader.h"
#include "TuningPanel.h"
#include "WindowMessages.h"

namespace ehss::ui {

RunActions::RunActions(const WindowParts& parts, QWidget* window) : QObject(window), parts_(parts) {
    auto* st = window->style();
    auto make = [this, st](QStyle::StandardPixmap icon, const QString& text, const char* name, const QKeySequence& key,
                           const QString& tip) {
        auto* a = new QAction(st->standardIcon(icon), text, this);
        a->setObjectName(name);
        a->setShortcut(key);
        a->setToolTip(tip);
        return a;
    };
    start_ = make(QStyle::SP_MediaPlay, tr("&Start"), "actionStart", Qt::Key_F5, tr("Start or resume the run (F5)"));
    pause_ = make(QStyle::SP_MediaPause, tr("&Pause"), "actionPause", Qt::Key_F6,
                  tr("Pause the run, or resume a paused one; the charts keep what was recorded (F6)"));
    step_ = make(QStyle::SP_MediaSeekForward, tr("S&tep"), "actionStep", Qt::Key_F10,
                 tr("One control tick while paused (F10)"));
    stop_ = make(QStyle::SP_MediaStop, tr("St&op"), "actionStop", QKeySequence(Qt::SHIFT | Qt::Key_F5),
                 tr("Stop the run, safe output (Shift+F5)"));
    reset_ = make(QStyle::SP_BrowserReload, tr("&Reset"), "actionReset", QKeySequence(Qt::CTRL | Qt::Key_R),
                  tr("Discard the run and get ready for a new one (Ctrl+R)"));
    estop_ = make(QStyle::SP_BrowserStop, tr("&Emergency stop"), "actionEmergencyStop", Qt::Key_Escape,
                  tr("Safe output now: valve centred, PRV to minimum, enable off; latches (Esc)"));
    // Esc from every window of the console but the user guide (there it closes the guide:
    // MainWindow::eventFilter).
    estop_->setShortcutContext(Qt::ApplicationShortcut);
    rearm_ = make(QStyle::SP_DialogResetButton, tr("Re-&arm"), "actionRearm", {},
                  tr("Acknowledge a trip or emergency stop: a tripped run ends, the next run can start"));
    // Both are logged by the run state machine (EventLog), in every state.
    connect(estop_, &QAction::triggered, this, [this] {
        parts_.bridge->emergencyStop();
        parts_.messages->showStatus(tr("EMERGENCY STOP: safe output latched; Re-arm acknowledges it"), 10000);
        update();
        parts_.status->update();
    });
    connect(rearm_, &QAction::triggered, this, [this] {
        const QString why = parts_.bridge->rearm();
        if (!why.isEmpty()) parts_.messages->showStatus(tr("Re-arm: %1").arg(why), 8000);
        update();
    });
    connect(start_, &QAction::triggered, this, [this] { parts_.control->startRun(); });
    connect(pause_, &QAction::triggered, this, [this] { parts_.control->pauseRun(); });
    connect(step_, &QAction::triggered, this, [this] { parts_.control->stepRun(); });
    connect(stop_, &QAction::triggered, this, [this] { parts_.control->stopRun(); });
    connect(reset_, &QAction::triggered, this, [this] { parts_.control->resetRun(); });
    connect(parts_.bridge, &LoopBridge::stateChanged, this, &RunActions::update);
}

void RunActions::update() {
    using session::RunState;
    const LoopBridge& bridge = *parts_.bridge;
    const RunState st = bridge.runState();
    const bool active = bridge.isActive();
    const bool paused = st == RunState::Paused || st == RunState::Holding;
    const bool canStart = bridge.machine().check(session::RunInput::Start).accepted;
    start_->setEnabled((canStart && !active && !bridge.isStarting() && !parts_.sweep->isLoading()) || paused);
    start_->setText(startText(paused));
    pause_->setEnabled(st == RunState::Running || st == RunState::Approaching || paused);  // F6 toggles
    // Single ticks are for the simulation: a paused rig is held by the running loop.
    step_->setEnabled(st == RunState::Paused || (st == RunState::Running && !bridge.machine().hardware()));
    stop_->setEnabled(session::isLive(st));
    rearm_->setEnabled(bridge.machine().check(session::RunInput::Rearm).accepted);
    reset_->setEnabled(true);
    if (!active) {
        parts_.setup->setRunning(false);
        parts_.tuning->setRunning(false);
    }
}

}  // namespace ehss::ui
