// Operator-grade details of the main window (issue "Operator-grade GUI", items 7, 8, 12, 15,
// 16): the launch never restores a rig, structural parameters are locked during a run, the
// tuning rows and the status bar stay usable at 1024x700, defaults can be restored (logged),
// the event log says what happened when, Ctrl+E works from a value box, file dialogs remember
// their folder, and a hardware setup shows the supplies it does not drive as estimates.
// Offscreen, a fresh window and a temporary settings file per test.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QMessageBox>
#include <QtTest>

#include <cmath>

#include "ElidedLabel.h"
#include "ParameterUndo.h"
#include "EnergyPanel.h"
#include "RunsPanel.h"
#include "session/SetupFile.h"
#include "TuningPanel.h"
#include "WindowFixture.h"

using namespace ehss;
using session::RunState;
using ui::MainWindow;

namespace {
QTableWidgetItem* valueItem(MainWindow& w, const QString& key) {
    auto* t = w.tuning()->table();
    for (int r = 0; r < t->rowCount(); ++r) {
        if (t->item(r, 0)->text() == key) return t->item(r, 1);
    }
    return nullptr;
}
// Under X11's key schemes (KDE, GNOME) QLineEdit claims Ctrl+E as MoveToEndOfLine through
// ShortcutOverride; the offscreen platform uses a scheme without that binding, so a value box
// here claims it exactly that way.
class ClaimCtrlE : public QObject {
public:
    using QObject::QObject;
    bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() != QEvent::ShortcutOverride) return false;
        auto* k = static_cast<QKeyEvent*>(e);
        if (k->key() != Qt::Key_E || k->modifiers() != Qt::ControlModifier) return false;
        e->accept();
        return true;
    }
};
QToolButton* toolButton(MainWindow& w, const char* action) {
    auto* tb = w.findChild<QToolBar*>();
    return tb ? qobject_cast<QToolButton*>(tb->widgetForAction(w.findChild<QAction*>(action))) : nullptr;
}
}  // namespace

class TestOperator : public uitest::WindowFixture {
    Q_OBJECT
private slots:
    // Item 7: a last setup on a rig relaunches on "sim", offers the rig as a recent
    // connection and says so.
    void launchNeverRestoresHardware() {
        MainWindow& w = window();
        QVERIFY(w.setBackendUrl("modbus://10.0.0.5:502"));
        QCOMPARE(w.backendUrl(), QString("modbus://10.0.0.5:502"));
        w.setDiscardOnClose(true);
        QVERIFY(w.close());
        QVERIFY(settings().value("setup/last").toString().contains("modbus://10.0.0.5:502"));
        MainWindow& w2 = fresh();
        QCOMPARE(w2.backendUrl(), QString("sim"));
        auto* box = w2.findChild<QComboBox*>("backendBox");
        QCOMPARE(box->currentText(), QString("sim"));
        QVERIFY(box->findText("modbus://10.0.0.5:502") >= 0);
        QVERIFY(w2.recentBackends().contains("modbus://10.0.0.5:502"));
        QVERIFY2(w2.statusBar()->currentMessage().contains("modbus://10.0.0.5:502"),
                 qPrintable(w2.statusBar()->currentMessage()));
        QVERIFY(w2.eventLogLines().join("\n").contains("opened on the simulation"));
        QVERIFY(w2.findChild<QCheckBox*>("supply-fixed")->isChecked());  // simulated again
    }

    // Item 8: during a run every structural parameter is read-only in the table (tooltip
    // says why) and refused by name from the table and TuningPanel::enter; after it, editable.
    void structuralParametersLockedDuringRun() {
        MainWindow& w = window();
        const auto& specs = model::ParameterRegistry::instance().specs();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 20);
        int locked = 0;
        for (const auto& s : specs) {
            QTableWidgetItem* v = valueItem(w, QString::fromStdString(s.key));
            QVERIFY(v);
            QCOMPARE(bool(v->flags() & Qt::ItemIsEditable), s.liveTunable);
            if (!s.liveTunable) {
                QVERIFY2(v->toolTip().contains("structural"), s.key.c_str());
                ++locked;
            }
        }
        QVERIFY(locked >= 5);
        const double seed = w.parameters().get("sensor.noise_seed");
        QVERIFY(!w.tuning()->enter("sensor.noise_seed", "7"));
        QVERIFY2(w.tuning()->message().contains("sensor.noise_seed"), qPrintable(w.tuning()->message()));
        valueItem(w, "control.sample_time")->setText("2");  // as if typed into the table
        QVERIFY(w.tuning()->message().contains("control.sample_time"));
        QCOMPARE(w.parameters().get("sensor.noise_seed"), seed);
        QCOMPARE(w.parameters().get("control.sample_time"), 1e-3);
        QVERIFY(w.events().empty());  // nothing logged as applied
        QVERIFY(w.tuning()->enter("vspc.sigma1", "0.9"));  // live-tunable ones still are
        w.stopRun();
        QTRY_VERIFY(!w.bridge()->isActive());
        QVERIFY(valueItem(w, "control.sample_time")->flags() & Qt::ItemIsEditable);
        QVERIFY(w.tuning()->enter("sensor.noise_seed", "7"));
        QCOMPARE(w.parameters().get("sensor.noise_seed"), 7.0);
    }

    // Item 12: at 1280x800 and 1024x700 every visible tuning slider is >= 100 px, every
    // value box shows a six-significant-digit value unclipped; the refusal banner moves no
    // row; Start -> Resume moves no toolbar button; the state and its cause are never lost.
    void layoutUsableDownTo1024x700_data() {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1280x800") << QSize(1280, 800);
        QTest::newRow("1066x774") << QSize(1066, 774);
        QTest::newRow("1024x700") << QSize(1024, 700);
    }
    void layoutUsableDownTo1024x700() {
        QFETCH(QSize, size);
        MainWindow& w = fresh(size);
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY2(w.size() == size, qPrintable(QString("window is %1x%2, minimum %3x%4")
                                                   .arg(w.width()).arg(w.height())
                                                   .arg(w.minimumSizeHint().width()).arg(w.minimumSizeHint().height())));
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.123457"));
        QTest::qWait(20);
        int rows = 0;
        for (auto* slider : w.tuning()->findChildren<QSlider*>()) {
            if (!slider->isVisibleTo(w.tuning())) continue;
            ++rows;
            QVERIFY2(slider->width() >= ui::TuningPanel::kMinSliderWidth,
                     qPrintable(slider->objectName() + QString(" is %1 px").arg(slider->width())));
        }
        QVERIFY(rows >= 9);
        for (auto* edit : w.tuning()->findChildren<QLineEdit*>()) {
            if (!edit->isVisibleTo(w.tuning())) continue;
            const int need = edit->fontMetrics().horizontalAdvance(edit->text());
            QVERIFY2(need <= edit->contentsRect().width() - 4,
                     qPrintable(edit->objectName() + ": '" + edit->text() + QString("' needs %1 of %2 px").arg(need).arg(edit->contentsRect().width())));
        }
        QCOMPARE(w.findChild<QLineEdit*>("edit-vspc.alpha")->text(), QString("0.123457"));
        // The banner shows below the rows: the row under the pointer stays put.
        auto* slider = w.findChild<QSlider*>("slider-absmc.k1");
        const QPoint before = slider->mapTo(&w, QPoint(0, 0));
        QVERIFY(!w.tuning()->enter("absmc.k1", "-5"));
        QTest::qWait(20);
        QVERIFY(w.findChild<QLabel*>("tuningMessage")->isVisible());
        QCOMPARE(slider->mapTo(&w, QPoint(0, 0)), before);
        // Start becomes Resume without moving the emergency stop.
        QToolButton* estop = toolButton(w, "actionEmergencyStop");
        QVERIFY(estop);
        const int x = estop->mapTo(&w, QPoint(0, 0)).x();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        w.pauseRun();
        QTRY_COMPARE(w.findChild<QAction*>("actionStart")->text(), QString("&Resume"));
        QTest::qWait(20);
        QCOMPARE(estop->mapTo(&w, QPoint(0, 0)).x(), x);
        // Trip: the state names the cause; elided or not, the full text is in the tooltip.
        w.findChild<QAction*>("actionStart")->trigger();  // resume: the supervisor trips at a tick
        QTRY_COMPARE(w.bridge()->runState(), RunState::Running);
        w.findChild<QAction*>("actionEmergencyStop")->trigger();
        QTRY_VERIFY(w.bridge()->interlockTripped());
        auto* state = w.findChild<ui::ElidedLabel*>("statusState");
        QTRY_VERIFY(state->fullText().contains("TRIPPED: "));
        const QString cause = w.bridge()->interlockCause();
        QVERIFY(!cause.isEmpty());
        QVERIFY2(state->fullText().contains(cause), qPrintable(state->fullText()));
        QVERIFY(state->toolTip().contains(cause));
        QVERIFY(state->fontMetrics().horizontalAdvance(state->shownText()) <= state->contentsRect().width());
        QVERIFY(state->width() >= 140);
        w.stopRun();
        QTRY_VERIFY(!w.bridge()->isActive());
        w.findChild<QAction*>("actionRearm")->trigger();  // the trip outlives its run until acknowledged
        QVERIFY(!w.bridge()->interlockTripped());
    }

    // Item 15: restore one default from the row's and the table's context menu, all from the
    // button; each logged as an edit. Switching experiment names what it offers to restore.
    // The log has start / pause / resume / stop with wall and run time, and logEvent().
    void restoreDefaultsAndEventLog() {
        MainWindow& w = window();
        const double alpha = w.parameters().get("vspc.alpha");
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.7"));
        QVERIFY(w.tuning()->enter("vspc.sigma1", "0.9"));
        QVERIFY(w.tuning()->enter("absmc.k1", "123"));
        auto* restore = w.findChild<QAction*>("restoreDefault-vspc.alpha");
        QVERIFY(restore);
        QVERIFY(w.findChild<QSlider*>("slider-vspc.alpha")->actions().contains(restore));
        QVERIFY(restore->text().contains("0.86"));
        restore->trigger();
        QCOMPARE(w.parameters().get("vspc.alpha"), alpha);
        QCOMPARE(w.events().back().key, std::string("vspc.alpha"));
        // Table row: the context menu's restore action.
        auto* t = w.tuning()->table();
        const int row = t->row(valueItem(w, "vspc.sigma1"));
        emit t->customContextMenuRequested(t->visualItemRect(t->item(row, 0)).center());
        auto* menu = t->findChild<QMenu*>("parameterTableMenu");
        QVERIFY(menu);
        QAction* rowRestore = menu->findChild<QAction*>("restoreDefaultRow");
        QVERIFY(rowRestore && rowRestore->text().contains("vspc.sigma1"));
        rowRestore->trigger();
        menu->close();
        QCOMPARE(w.parameters().get("vspc.sigma1"), w.tuning()->defaults().get("vspc.sigma1"));
        const auto edits = w.events().size();
        QVERIFY(w.tuning()->enter("vspc.sigma2", "0.2"));
        w.findChild<QPushButton*>("restoreAllDefaults")->click();
        // It asks first, naming what changes; Cancel keeps every value.
        auto* ask = w.tuning()->findChild<QMessageBox*>("restoreAllDialog");
        QVERIFY(ask && ask->isVisible());
        QVERIFY2(ask->informativeText().contains("k1 123 1/s -> k1 100 1/s") && ask->informativeText().contains("sigma2"),
                 qPrintable(ask->informativeText().replace('\n', " | ")));
        QCOMPARE(ask->text(), QString("Set 2 parameter(s) as follows? The change is logged as edits and can be undone "
                                      "(Ctrl+Z)."));
        ask->button(QMessageBox::Cancel)->click();
        QCOMPARE(w.events().size(), edits + 1);
        QCOMPARE(w.parameters().get("absmc.k1"), 123.0);
        QTRY_VERIFY(!w.tuning()->findChild<QMessageBox*>("restoreAllDialog"));
        w.findChild<QPushButton*>("restoreAllDefaults")->click();
        ask = w.tuning()->findChild<QMessageBox*>("restoreAllDialog");
        QVERIFY(ask);
        ask->findChild<QPushButton*>("restoreAllConfirm")->click();
        QCOMPARE(w.events().size(), edits + 1 + 2);  // k1 and sigma2 back
        QCOMPARE(w.parameters().get("absmc.k1"), w.tuning()->defaults().get("absmc.k1"));
        QVERIFY(w.eventLogLines().last().contains("edit: absmc.k1") || w.eventLogLines().last().contains("edit: vspc.sigma2"));

        // A new experiment starts from its own parameters: the edit is not carried over but
        // offered, named in the log and the status bar.
        QVERIFY(w.tuning()->enter("vspc.sigma1", "0.9"));
        QVERIFY(w.selectExperiment("multistep"));
        QVERIFY2(w.eventLogLines().last().contains("offered") && w.eventLogLines().last().contains("vspc.sigma1 0.9"),
                 qPrintable(w.eventLogLines().last()));
        QCOMPARE(w.parameters().get("vspc.sigma1"), w.tuning()->defaults().get("vspc.sigma1"));
        QVERIFY(!w.eventLogLines().last().contains("vspc.alpha"));  // the experiment's own
        QVERIFY(w.statusBar()->currentMessage().contains("vspc.sigma1"));

        // Run events with wall and run time; an API for others (trip, re-arm, approach).
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 20);
        w.pauseRun();
        QTRY_COMPARE(w.bridge()->runState(), RunState::Paused);
        QVERIFY(w.startRun());
        QTRY_COMPARE(w.bridge()->runState(), RunState::Running);
        w.logEvent("trip", "following error 12 mm", 1.5);
        w.stopRun();
        QTRY_VERIFY(!w.bridge()->isActive());
        const QString log = w.eventLogLines().join("\n");
        for (const char* kind : {"start:", "pause:", "resume:", "stop:"}) QVERIFY2(log.contains(kind), kind);
        QVERIFY(log.contains(QRegularExpression("\\d\\d:\\d\\d:\\d\\d\\.\\d{3} · t = 1\\.500 s · trip: following error")));
        QVERIFY(log.contains(QRegularExpression("· t = \\d+\\.\\d{3} s · pause: paused")));
        const auto& ev = w.shownRun()->events;
        QVERIFY(std::any_of(ev.begin(), ev.end(), [](const session::RunEvent& e) { return e.kind == "trip"; }));
        auto* list = w.findChild<QListWidget*>("eventLog");
        QVERIFY(list->wordWrap());
        QCOMPARE(list->item(list->count() - 1)->toolTip(), list->item(list->count() - 1)->text());
    }

    // Item 16: Ctrl+E exports while a tuning box or the table's editor has focus; file
    // dialogs start in the folder last used for their kind.
    // Item 17: every parameter edit can be undone with Ctrl+Z (and redone), the restore-all
    // as one step; an undo is an edit (logged, validated) and refuses to undo over a value
    // changed since by something else.
    void parameterEditsUndoWithCtrlZ() {
        MainWindow& w = window();
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const double alpha = w.parameters().get("vspc.alpha");
        const double k1 = w.parameters().get("absmc.k1");
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.7"));
        QTest::qWait(static_cast<int>(ui::ParameterUndo::kMergeWindow_s * 1000) + 50);  // a separate step
        QVERIFY(w.tuning()->enter("absmc.k1", "150"));
        QVERIFY(w.tuning()->restoreAllDefaults() == 2);
        QCOMPARE(w.parameters().get("absmc.k1"), k1);
        auto* undo = w.findChild<QAction*>("undoParameterEdit");
        QVERIFY(undo && undo->isEnabled());
        QVERIFY2(undo->text().contains("alpha 0.86 -> alpha 0.7"), qPrintable(undo->text()));
        const auto edits = w.events().size();
        // From a value box (where an operator types): after Enter it has nothing of its own to undo.
        auto* box = w.findChild<QLineEdit*>("edit-vspc.sigma1");
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        box->setFocus();
        QTest::keyClick(box, Qt::Key_Z, Qt::ControlModifier);  // undoes the restore: both values back
        QCOMPARE(w.parameters().get("vspc.alpha"), 0.7);
        QCOMPARE(w.parameters().get("absmc.k1"), 150.0);
        QCOMPARE(w.events().size(), edits + 2);  // logged as edits
        QTest::keyClick(box, Qt::Key_Z, Qt::ControlModifier);  // k1 150 -> its default
        QCOMPARE(w.parameters().get("absmc.k1"), k1);
        QTest::keyClick(box, Qt::Key_Z, Qt::ShiftModifier | Qt::ControlModifier);  // redo: k1 150 again
        QCOMPARE(w.parameters().get("absmc.k1"), 150.0);
        QVERIFY(w.tuning()->undoHistory()->undo());
        QVERIFY(w.tuning()->undoHistory()->undo());  // alpha 0.7 -> 0.86
        QCOMPARE(w.parameters().get("vspc.alpha"), alpha);
        QVERIFY(!undo->isEnabled());
        // Changed since by something else: not undone over it, the message says why.
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.75"));
        QVERIFY(w.applyFittedParameters({{"vspc.alpha", 0.8}}, "test fit"));
        QVERIFY(!w.tuning()->undoHistory()->undo());
        QVERIFY2(w.tuning()->message().contains("vspc.alpha was changed since"), qPrintable(w.tuning()->message()));
        QCOMPARE(w.parameters().get("vspc.alpha"), 0.8);
    }

    void exportShortcutFromValueBoxAndDialogFolders() {
        MainWindow& w = window();
        QVERIFY(runToEnd(w));
        QVERIFY(QDir(tmp("")).mkpath("exports"));
        auto* exportAct = w.findChild<QAction*>("actionExportRun");
        QVERIFY(exportAct);
        QSignalSpy spy(exportAct, &QAction::triggered);
        auto* edit = w.findChild<QLineEdit*>("edit-vspc.alpha");
        ClaimCtrlE claim;
        edit->installEventFilter(&claim);
        w.activateWindow();
        edit->setFocus();
        QTest::keyClick(edit, Qt::Key_E, Qt::ControlModifier);
        QCOMPARE(spy.count(), 1);
        QTRY_VERIFY(w.findChild<QFileDialog*>("fileDialog-export") != nullptr);
        auto* d = w.findChild<QFileDialog*>("fileDialog-export");
        const QString target = tmp("exports/fromkey.csv");
        d->selectFile(target);
        static_cast<QDialog*>(d)->accept();  // public in QDialog, virtual
        QTRY_VERIFY(QFile::exists(target));
        QCOMPARE(w.dialogFolder("export"), QFileInfo(target).absolutePath());
        QCOMPARE(w.dialogFolder("setup"), QString());  // per kind
        // The table's editor.
        auto* t = w.tuning()->table();
        QTableWidgetItem* v = valueItem(w, "vspc.alpha");
        t->setCurrentItem(v);
        t->editItem(v);
        QLineEdit* editor = nullptr;
        QTRY_VERIFY((editor = t->viewport()->findChild<QLineEdit*>()) != nullptr);
        editor->installEventFilter(&claim);
        editor->setFocus();
        QTest::keyClick(editor, Qt::Key_E, Qt::ControlModifier);
        QCOMPARE(spy.count(), 2);
        QTRY_VERIFY(w.findChild<QFileDialog*>("fileDialog-export") != nullptr);
        d = w.findChild<QFileDialog*>("fileDialog-export");
        QCOMPARE(QDir(d->directory()).absolutePath(), QFileInfo(target).absolutePath());
        d->reject();
        // The setup's "Browse…" for a CSV reference uses the window's dialog (kind "reference").
        w.findChild<QPushButton*>("browseReference")->click();
        QTRY_VERIFY(w.findChild<QFileDialog*>("fileDialog-reference") != nullptr);
        w.findChild<QFileDialog*>("fileDialog-reference")->reject();
    }

    // Item 16: a hardware setup drives the load-sensing supply only; the others are shown as
    // paper-style estimates (setup, energy panel, runs table), never ticked as simulated.
    void hardwareShowsUndrivenSuppliesAsEstimates() {
        MainWindow& w = window();
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1"));
        for (const char* s : {"supply-fixed", "supply-vspc"}) {
            auto* b = w.findChild<QCheckBox*>(s);
            QVERIFY2(!b->isChecked() && !b->isEnabled() && b->text().startsWith("≈"), s);
        }
        QVERIFY(w.findChild<QLabel*>("hardwareSupplyNote")->isVisibleTo(&w));
        QVERIFY(w.findChild<QLabel*>("hardwareSupplyNote")->text().contains("paper-style"));
        w.resize(1024, 700);  // the labels never make the setup column (and the window) wider
        QTRY_COMPARE(w.size(), QSize(1024, 700));
        QVERIFY(w.findChild<QCheckBox*>("supply-load_sensing")->isChecked());
        QVERIFY(w.setBackendUrl("sim"));
        QVERIFY(w.findChild<QCheckBox*>("supply-fixed")->isChecked());
        QVERIFY(!w.findChild<QCheckBox*>("supply-fixed")->text().startsWith("≈"));
        QVERIFY(!w.findChild<QLabel*>("hardwareSupplyNote")->isVisibleTo(&w));

        // A hardware run's record as the bridge leaves it: one lane, paper-style figures.
        session::RunHistory history;
        auto run = std::make_unique<session::RunRecord>();
        run->experiment = w.experiment();
        run->controller = "absmc";
        run->backend = "modbus://127.0.0.1:1502";
        run->store.setLanes({static_cast<int>(model::SupplyKind::LoadSensing)});
        experiment::RunResult r;
        experiment::LaneResult lane;
        lane.supply = model::SupplyKind::LoadSensing;
        lane.energy_J = 12000.0;
        r.lanes.push_back(lane);
        r.paperFixed_J = 30000.0;
        r.paperVspc_J = 20000.0;
        run->result = r;
        history.add(std::move(run));
        ui::RunsPanel panel;
        panel.setRuns(history, 0, 0);
        QCOMPARE(panel.table()->rowCount(), 3);
        QVERIFY(panel.table()->item(1, ui::RunsPanel::kSupply)->text().contains("paper-style"));
        QCOMPARE(panel.table()->item(1, ui::RunsPanel::kEnergy)->text(), QString("30.00"));
        QCOMPARE(panel.table()->item(2, ui::RunsPanel::kSaving)->text(), QString("33.3 %"));
        QCOMPARE(panel.table()->item(0, ui::RunsPanel::kSaving)->text(), QString("60.0 %"));
        ui::EnergyPanel energy;
        energy.setEstimates({30000.0, 20000.0, std::nan("")});
        experiment::Sample ls;
        ls.supply_J = 12000.0;
        energy.update({nullptr, nullptr, &ls});
        energy.showLatestNow();
        QCOMPARE(energy.bars()->estimate_J(0), 30000.0);
        QCOMPARE(energy.barValue_J(0), 0.0);  // no simulated bar for it
        auto* summary = energy.findChild<QLabel*>("energySummary");
        QVERIFY2(summary->text().contains("60.0 %") && summary->text().contains("paper-style"), qPrintable(summary->text()));
    }
};

QTEST_MAIN(TestOperator)
#include "tst_operator.moc"
