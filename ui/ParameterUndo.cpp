#include "ParameterUndo.h"

#include "ParameterText.h"

#include <QAction>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QWidget>

namespace ehss::ui {

namespace {
constexpr std::size_t kMaxSteps = 200;
}

ParameterUndo::ParameterUndo(QWidget* owner, Hooks hooks) : QObject(owner), hooks_(std::move(hooks)) {
    undoAct_ = new QAction(tr("&Undo parameter edit"), owner);
    undoAct_->setObjectName("undoParameterEdit");
    undoAct_->setShortcut(QKeySequence::Undo);
    redoAct_ = new QAction(tr("&Redo parameter edit"), owner);
    redoAct_->setObjectName("redoParameterEdit");
    redoAct_->setShortcut(QKeySequence::Redo);
    for (QAction* a : {undoAct_, redoAct_}) {
        a->setShortcutContext(Qt::WindowShortcut);
        owner->addAction(a);
    }
    connect(undoAct_, &QAction::triggered, this, [this] { undo(); });
    connect(redoAct_, &QAction::triggered, this, [this] { redo(); });
    updateActions();
}

void ParameterUndo::record(std::vector<ParameterChange> changes) {
    if (applying_ || changes.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    redo_.clear();
    // A slider dragged (or a value typed again) within the window: one step from its first value.
    if (changes.size() == 1 && !undo_.empty() && undo_.back().changes.size() == 1 &&
        undo_.back().changes.front().key == changes.front().key &&
        std::chrono::duration<double>(now - undo_.back().at).count() < kMergeWindow_s) {
        undo_.back().changes.front().after = changes.front().after;
        undo_.back().at = now;
        if (undo_.back().changes.front().after == undo_.back().changes.front().before) undo_.pop_back();
    } else {
        undo_.push_back({std::move(changes), now});
        if (undo_.size() > kMaxSteps) undo_.erase(undo_.begin());
    }
    updateActions();
}

void ParameterUndo::clear() {
    undo_.clear();
    redo_.clear();
    updateActions();
}

void ParameterUndo::watch(QLineEdit* box) { box->installEventFilter(this); }

bool ParameterUndo::eventFilter(QObject* watched, QEvent* e) {
    if (e->type() != QEvent::ShortcutOverride) return false;
    auto* box = qobject_cast<QLineEdit*>(watched);
    auto* key = static_cast<QKeyEvent*>(e);
    if (!box) return false;
    // The key is this history's: taken here (the box's own key press then has nothing to undo).
    const bool undoKey = key->matches(QKeySequence::Undo) && !box->isUndoAvailable();
    const bool redoKey = key->matches(QKeySequence::Redo) && !box->isRedoAvailable();
    if (!undoKey && !redoKey) return false;
    e->accept();
    if (undoKey ? canUndo() : canRedo()) undoKey ? undo() : redo();
    return true;
}

bool ParameterUndo::undo() { return move(undo_, redo_, true); }
bool ParameterUndo::redo() { return move(redo_, undo_, false); }

bool ParameterUndo::move(std::vector<Step>& from, std::vector<Step>& to, bool backwards) {
    if (from.empty()) {
        hooks_.refuse(backwards ? tr("nothing to undo") : tr("nothing to redo"));
        return false;
    }
    const Step& s = from.back();
    Values values;
    for (const ParameterChange& c : s.changes) {
        const double expected = backwards ? c.after : c.before;
        const double now = hooks_.current(c.key);
        if (now != expected) {
            hooks_.refuse(tr("%1 was changed since (now %2, this step left it at %3): not %4")
                              .arg(QString::fromStdString(c.key), hooks_.describe(c.key, now),
                                   hooks_.describe(c.key, expected), backwards ? tr("undone") : tr("redone")));
            return false;
        }
        values.emplace_back(c.key, backwards ? c.before : c.after);
    }
    applying_ = true;
    const bool ok = hooks_.apply(values);
    applying_ = false;
    if (!ok) return false;  // refused with its own message; the step stays
    Step moved = s;
    moved.at = {};  // never merged with the next edit
    from.pop_back();
    to.push_back(std::move(moved));
    updateActions();
    return true;
}

QString ParameterUndo::stepText(const Step& s, bool backwards) const {
    QStringList parts;
    for (const ParameterChange& c : s.changes) {
        if (parts.size() == 3) {
            parts << tr("%n more", nullptr, static_cast<int>(s.changes.size()) - 3);
            break;
        }
        const QString from = hooks_.describe(c.key, backwards ? c.after : c.before);
        const QString to = hooks_.describe(c.key, backwards ? c.before : c.after);
        parts << tr("%1 -> %2").arg(from, to);
    }
    return parts.join(QStringLiteral(", "));
}

QString ParameterUndo::undoText() const { return undo_.empty() ? QString() : stepText(undo_.back(), true); }

void ParameterUndo::updateActions() {
    undoAct_->setEnabled(!undo_.empty());
    redoAct_->setEnabled(!redo_.empty());
    undoAct_->setText(undo_.empty() ? tr("&Undo parameter edit") : tr("&Undo %1").arg(stepText(undo_.back(), true)));
    redoAct_->setText(redo_.empty() ? tr("&Redo parameter edit") : tr("&Redo %1").arg(stepText(redo_.back(), false)));
    undoAct_->setToolTip(tr("Undo the last parameter edit (Ctrl+Z); logged as an edit"));
    redoAct_->setToolTip(tr("Redo the parameter edit last undone (Ctrl+Shift+Z)"));
}

QMessageBox* askToApply(QWidget* parent, const QString& title, const QString& confirm,
                        const std::vector<std::pair<std::string, double>>& values, const model::ParameterSet& now,
                        std::function<void()> apply) {
    QStringList lines;
    for (const auto& [key, value] : values) {
        lines << ParameterUndo::tr("%1 -> %2").arg(parameterText(key, now.get(key)), parameterText(key, value));
    }
    constexpr int kShown = 8;
    auto* box = new QMessageBox(QMessageBox::Question, title,
                                ParameterUndo::tr("Set %n parameter(s) as follows? The change is logged as edits "
                                                  "and can be undone (Ctrl+Z).",
                                                  nullptr, static_cast<int>(values.size())),
                                QMessageBox::Cancel, parent);
    box->setObjectName("restoreAllDialog");
    box->setInformativeText(lines.mid(0, kShown).join('\n') +
                            (lines.size() > kShown ? ParameterUndo::tr("\n… and %1 more").arg(lines.size() - kShown)
                                                   : QString()));
    if (lines.size() > kShown) box->setDetailedText(lines.join('\n'));
    QPushButton* ok = box->addButton(confirm, QMessageBox::AcceptRole);
    ok->setObjectName("restoreAllConfirm");
    box->setDefaultButton(QMessageBox::Cancel);
    box->setWindowModality(Qt::WindowModal);
    box->setAttribute(Qt::WA_DeleteOnClose);
    QObject::connect(box, &QMessageBox::buttonClicked, box, [ok, apply = std::move(apply)](QAbstractButton* b) {
        if (b == ok) apply();
    });
    box->open();
    return box;
}

}  // namespace ehss::ui
