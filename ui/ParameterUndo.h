#pragma once
// Undo and redo of parameter edits (Edit > Undo, Ctrl+Z; Redo, Ctrl+Shift+Z), for the tuning
// panel: a slider, a value box, a table cell, "Restore default" and "Restore all defaults" are
// each one step (a slider dragged through many values within kMergeWindow_s is one step). An
// undone step is applied like any edit: validated, refused for a structural parameter during a
// run (the step then stays to be undone later), logged and picked up by a live run. A step
// whose parameter was changed since by something else (a profile, fitted values) is not undone
// over it: the refusal names the parameter and both values.
#include <QObject>
#include <QString>
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "model/Parameters.h"

class QAction;
class QEvent;
class QLineEdit;
class QMessageBox;
class QWidget;

namespace ehss::ui {

struct ParameterChange {
    std::string key;
    double before = 0.0, after = 0.0;  // SI
};

class ParameterUndo : public QObject {
    Q_OBJECT
public:
    using Values = std::vector<std::pair<std::string, double>>;
    // apply: sets the values as one edit (false if refused, with its own message); current: a
    // parameter's value now; describe: "alpha 0.86" for a key and SI value.
    struct Hooks {
        std::function<bool(const Values&)> apply;
        std::function<double(const std::string&)> current;
        std::function<QString(const std::string&, double)> describe;
        std::function<void(const QString&)> refuse;
    };
    // The actions are added to owner with window-wide shortcuts.
    ParameterUndo(QWidget* owner, Hooks hooks);

    static constexpr double kMergeWindow_s = 1.0;
    void record(std::vector<ParameterChange> changes);
    void clear();
    bool canUndo() const { return !undo_.empty(); }
    bool canRedo() const { return !redo_.empty(); }
    bool undo();
    bool redo();
    QString undoText() const;  // what Ctrl+Z would undo ("alpha 0.7 -> 0.86"), empty if nothing
    QAction* undoAction() const { return undoAct_; }
    QAction* redoAction() const { return redoAct_; }
    // A value box passes Ctrl+Z / Ctrl+Shift+Z on to these actions when it has no typing of its
    // own to undo (after Enter it has none: the value is an edit, undone here).
    void watch(QLineEdit* box);
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    struct Step {
        std::vector<ParameterChange> changes;
        std::chrono::steady_clock::time_point at;
    };
    bool move(std::vector<Step>& from, std::vector<Step>& to, bool backwards);
    QString stepText(const Step& s, bool backwards) const;
    void updateActions();

    Hooks hooks_;
    std::vector<Step> undo_, redo_;
    QAction* undoAct_ = nullptr;
    QAction* redoAct_ = nullptr;
    bool applying_ = false;
};

// Asks before an edit of several values at once (window-modal question "restoreAllDialog"
// listing each change "alpha 0.7 -> 0.86", saying it is logged and can be undone); returns at
// once, apply() runs on the confirm button (objectName "restoreAllConfirm", text confirm).
QMessageBox* askToApply(QWidget* parent, const QString& title, const QString& confirm,
                        const std::vector<std::pair<std::string, double>>& values, const model::ParameterSet& now,
                        std::function<void()> apply);

}  // namespace ehss::ui
