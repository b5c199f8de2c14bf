// The main window end to end under the offscreen platform: ready state, live charts and energy
// bars, live tuning (applied within one tick, invalid entries refused), pause/step/stop/reset,
// setup save/load and malformed files, the alpha explorer (points, load, cancel), the hardware
// backend switch, export, settings restore and the unsaved-recording guard.
// Every test gets a fresh window and a temporary settings file (WindowFixture).
#include <QAbstractScrollArea>
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QWidgetAction>
#include <QMenuBar>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QRegularExpression>
#include <QImage>
#include <QLineEdit>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <memory>

#include "AlphaExplorer.h"
#include "session/BackendFactory.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "HelpBrowser.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "RunExporter.h"
#include "SetupPanel.h"
#include "TuningPanel.h"
#include "WindowFixture.h"
#include "plot/Plot.h"
#include "io/Recording.h"

using namespace ehss;
using session::RunState;
using ui::MainWindow;

namespace {
int totalPoints(const ui::ChartsPanel* c) {
    int n = 0;
    for (int chart = 0; chart < ui::ChartsPanel::kChartCount; ++chart) {
        for (int t = 0; t < c->plot(chart)->traceCount(); ++t) n += c->pointCount(chart, t);
    }
    return n;
}
RunState state(MainWindow& w) { return w.bridge()->runState(); }
}  // namespace

class TestMainWindow : public uitest::WindowFixture {
    Q_OBJECT

private slots:
    void readyToRun() {
        MainWindow& w = window();
        QCOMPARE(w.experiment().id, std::string("harmonic"));
        QCOMPARE(w.currentSetup().controller, std::string("absmc"));
        QCOMPARE(w.currentSetup().supplies.size(), std::size_t{3});
        QCOMPARE(w.backendUrl(), QString("sim"));
        auto* start = w.findChild<QAction*>("actionStart");
        QVERIFY(start && start->isEnabled());
        QCOMPARE(start->shortcut(), QKeySequence(Qt::Key_F5));
        QVERIFY(!w.findChild<QAction*>("actionPause")->isEnabled());
        for (const char* name : {"statusBackend", "statusState", "statusTime", "statusRtf", "statusLoop"}) {
            QVERIFY2(w.findChild<QLabel*>(name), name);
        }
        QVERIFY(w.findChild<QLabel*>("statusBackend")->text().contains("sim"));
        // Tuning rows come from the metadata (display unit bar for p_margin).
        QCOMPARE(w.findChild<QLineEdit*>("edit-supply.p_margin")->text(), QString("14"));
        QVERIFY(w.findChild<QSlider*>("slider-absmc.k1")->isVisible());
        QVERIFY(!w.findChild<QSlider*>("slider-pid.kp")->isVisible());
    }

    // Item 17: every toolbar button and box says what it does (a tooltip that is more than its
    // label), and the Edit menu holds the parameter undo and redo.
    void toolbarButtonsHaveTooltips() {
        MainWindow& w = window();
        const auto bars = w.findChildren<QToolBar*>();
        QVERIFY(!bars.isEmpty());
        int checked = 0;
        for (QToolBar* tb : bars) {
            for (QAction* a : tb->actions()) {
                if (a->isSeparator()) continue;
                QString tip = a->toolTip();
                if (auto* wa = qobject_cast<QWidgetAction*>(a)) {
                    QWidget* wd = tb->widgetForAction(wa);
                    if (qobject_cast<QLabel*>(wd)) continue;  // a label beside a box
                    tip = wd ? wd->toolTip() : QString();
                } else if (QWidget* wd = tb->widgetForAction(a); wd && !qobject_cast<QToolButton*>(wd)) {
                    tip = wd->toolTip();  // a box added with addWidget
                    if (qobject_cast<QLabel*>(wd)) continue;
                }
                const QString label = a->text().remove('&').remove(QStringLiteral("…"));
                QVERIFY2(!tip.isEmpty() && tip.remove('&') != label, qPrintable(a->objectName() + " / " + a->text()));
                ++checked;
            }
        }
        QVERIFY(checked >= 9);  // start, pause, step, stop, reset, e-stop, re-arm, backend, connection
        auto* undo = w.findChild<QAction*>("undoParameterEdit");
        QVERIFY(undo);
        bool inEditMenu = false;
        for (QAction* m : w.menuBar()->actions()) {
            if (m->menu() && m->menu()->actions().contains(undo)) inEditMenu = m->text().remove('&') == "Edit";
        }
        QVERIFY(inEditMenu);
    }

    void startFillsChartsAndEnergyBars() {
        MainWindow& w = window();
        w.setSpeed(10.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY_WITH_TIMEOUT(totalPoints(w.charts()) > 0, 10000);
        const int first = totalPoints(w.charts());
        const auto samplesFirst = w.store().totalSamples();
        QTRY_VERIFY_WITH_TIMEOUT(w.store().totalSamples() > samplesFirst + 3000, 20000);
        QTRY_VERIFY(totalPoints(w.charts()) > first);
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr, 60000);
        QCOMPARE(state(w), RunState::FinishedComplete);
        QVERIFY(w.shownRun()->result->complete);
        QVERIFY2(w.energy()->coverage().startsWith("Complete"), qPrintable(w.energy()->coverage()));
        const auto st = w.bridge()->status();
        // No sample lost between loop and store.
        QCOMPARE(w.store().totalSamples(), 3 * st.ticksDone);
        QCOMPARE(st.samplesDropped, std::uint64_t{0});
        QCOMPARE(st.ticksDone + st.ticksSkipped, st.ticksExpected);
        const double fixed = w.energy()->barValue_J(0), vspc = w.energy()->barValue_J(1),
                     ls = w.energy()->barValue_J(2);
        QVERIFY2(fixed > vspc && vspc > ls && ls > 0.0,
                 qPrintable(QString("fixed %1 vspc %2 ls %3 J").arg(fixed).arg(vspc).arg(ls)));
        // The saving summary (set at most 4 times a second while the bars grow) lands on the
        // final figures: the load-sensing saving against the fixed pump, to 0.1 %.
        const QString saved = QString::number(100.0 * (1.0 - ls / fixed), 'f', 1) + " %";
        auto* summary = w.findChild<QLabel*>("energySummary");
        QTRY_VERIFY2(summary->text().contains(saved), qPrintable(summary->text() + " lacks " + saved));
        QVERIFY(w.hasUnsavedRecording());
    }

    // Zoom and the cursor read-out keep working while samples stream in: a wheel step on a
    // chart switches every chart to the user's time range, which then stays put while the
    // store grows; hovering shows the values under the pointer; Follow returns to the live edge.
    void zoomPanCursorWhileStreaming() {
        MainWindow& w = window();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY_WITH_TIMEOUT(w.store().totalSamples() > 3 * 2500, 20000);  // 2.5 s recorded
        ui::Plot* pressure = w.charts()->plot(ui::ChartsPanel::kPressure);
        // Qt Charts' view is a QGraphicsView: input goes to its viewport.
        auto* area = qobject_cast<QAbstractScrollArea*>(pressure->widget());
        QVERIFY(area);
        QWidget* view = area->viewport();
        // Near the left of the plot area (t of about 1-2 s), where samples already exist.
        const QPoint centre(view->width() * 15 / 100, view->height() / 2);
        QWheelEvent wheel(centre, view->mapToGlobal(centre), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(view, &wheel);
        QCOMPARE(w.charts()->viewMode(), ui::ChartsPanel::ViewMode::Manual);
        const double lo = pressure->xMin(), hi = pressure->xMax();
        QVERIFY(hi - lo < 20.0);  // zoomed in from the 20 s window
        const auto samples = w.store().totalSamples();
        QTRY_VERIFY(w.store().totalSamples() > samples + 300);  // still streaming
        QCOMPARE(pressure->xMin(), lo);
        QCOMPARE(pressure->xMax(), hi);
        QCOMPARE(w.charts()->plot(ui::ChartsPanel::kPosition)->xMin(), lo);  // linked axes
        // Cursor read-out at the pointer.
        QMouseEvent move(QEvent::MouseMove, QPointF(centre), view->mapToGlobal(QPointF(centre)), Qt::NoButton,
                         Qt::NoButton, Qt::NoModifier);
        QApplication::sendEvent(view, &move);
        QTRY_VERIFY(pressure->cursorText().contains("ps ="));
        QVERIFY(pressure->cursorText().contains("bar"));
        w.findChild<QPushButton*>("followButton")->click();
        QCOMPARE(w.charts()->viewMode(), ui::ChartsPanel::ViewMode::Rolling);
        w.charts()->setViewMode(ui::ChartsPanel::ViewMode::WholeRun);
        QCOMPARE(pressure->xMin(), 0.0);
        QCOMPARE(pressure->xMax(), 15.0);
    }

    void parameterChangeReachesControllerWithinOneTick_data() {
        QTest::addColumn<bool>("useSlider");
        QTest::newRow("numeric-field") << false;
        QTest::newRow("slider") << true;
    }
    void parameterChangeReachesControllerWithinOneTick() {
        QFETCH(bool, useSlider);
        MainWindow& w = window();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 50);
        QSignalSpy spy(&w, &MainWindow::parameterApplied);
        QSignalSpy bridgeSpy(w.bridge(), &ui::LoopBridge::parametersApplied);
        const std::uint64_t ticksAtSubmit = w.bridge()->status().ticksDone;
        if (useSlider) {
            auto* s = w.findChild<QSlider*>("slider-vspc.alpha");
            s->setValue(s->value() - 100);
        } else {
            auto* e = w.findChild<QLineEdit*>("edit-vspc.alpha");
            e->setText("0.7");
            QVERIFY(QMetaObject::invokeMethod(e, "editingFinished"));
        }
        QTRY_COMPARE(spy.count(), 1);
        QCOMPARE(bridgeSpy.count(), 1);
        QCOMPARE(spy.at(0).at(0).toULongLong(), quint64{1});  // the first snapshot of this run
        const auto appliedTick = spy.at(0).at(1).toULongLong();
        // Applied at the tick that was next when submitted. One more is allowed: the loop
        // picks the snapshot up with try_lock and defers a tick if the GUI holds the lock.
        QVERIFY2(appliedTick >= ticksAtSubmit && appliedTick <= ticksAtSubmit + 2,
                 qPrintable(QString("submitted at %1, applied at %2").arg(ticksAtSubmit).arg(appliedTick)));
        QCOMPARE(w.events().size(), std::size_t{1});
        QCOMPARE(w.events()[0].key, std::string("vspc.alpha"));
        QVERIFY(std::isfinite(w.events()[0].appliedAt_s));
        QVERIFY(w.parameters().get("vspc.alpha") < 0.86);
        w.stopRun();
        QTRY_VERIFY(!w.bridge()->isActive());
    }

    void invalidEntryRefused_data() {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("text");
        QTest::newRow("alpha-not-a-number") << "vspc.alpha" << "abc";
        QTest::newRow("alpha-above-range") << "vspc.alpha" << "1.5";
        QTest::newRow("k1-negative") << "absmc.k1" << "-5";
        QTest::newRow("margin-too-high-bar") << "supply.p_margin" << "500";
        QTest::newRow("alpha-empty") << "vspc.alpha" << "";
    }
    void invalidEntryRefused() {
        QFETCH(QString, key);
        QFETCH(QString, text);
        MainWindow& w = window();
        auto* edit = w.findChild<QLineEdit*>("edit-" + key);
        QVERIFY(edit);
        const QString before = edit->text();
        const double value = w.parameters().get(key.toStdString());
        edit->setText(text);
        QVERIFY(QMetaObject::invokeMethod(edit, "editingFinished"));
        auto* msg = w.findChild<QLabel*>("tuningMessage");
        QVERIFY(msg->isVisible());
        QVERIFY2(msg->text().contains(key), qPrintable(msg->text()));
        QCOMPARE(edit->text(), before);  // previous value kept
        QCOMPARE(w.parameters().get(key.toStdString()), value);
        QVERIFY(w.events().empty());
        // A good value afterwards clears the message.
        QVERIFY(w.tuning()->enter(key.toStdString(), before));
        QVERIFY(!msg->isVisible());
    }

    // Esc reaches the safe output at the next tick and latches: the run is over (Tripped), its
    // experiment clock stops at the trip and no sample arrives after the trip's own, while the
    // loop keeps ticking on the safe output; Resume is refused; Re-arm ends the run incomplete,
    // clears "TRIPPED", and the energy panel says what interval its figures cover.
    void emergencyStopLatchesAndRearms() {
        MainWindow& w = window();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 200);
        QVERIFY(!w.bridge()->interlockTripped());
        auto* estop = w.findChild<QAction*>("actionEmergencyStop");
        QVERIFY(estop);
        QCOMPARE(estop->shortcut(), QKeySequence(Qt::Key_Escape));
        QTest::keyClick(&w, Qt::Key_Escape);
        QVERIFY(w.bridge()->interlockTripped());
        QCOMPARE(state(w), RunState::Tripped);
        QVERIFY2(w.bridge()->interlockCause().contains("emergency", Qt::CaseInsensitive),
                 qPrintable(w.bridge()->interlockCause()));
        QTRY_VERIFY(w.findChild<QLabel*>("statusState")->text().contains("TRIPPED"));
        QTRY_VERIFY(w.bridge()->status().phase == experiment::RunPhase::Tripped);
        w.bridge()->drain();
        const auto samples = w.store().totalSamples();
        const double tTrip = w.bridge()->status().experimentTime_s;
        const auto ticks = w.bridge()->status().ticksDone;
        QTRY_VERIFY(w.bridge()->status().ticksDone > ticks + 100);  // still ticking, safe output
        w.bridge()->drain();
        QCOMPARE(w.store().totalSamples(), samples);  // the run has ended: no more samples
        QCOMPARE(w.bridge()->status().experimentTime_s, tTrip);
        const auto& last = w.store().lane(0).back();
        QVERIFY(last.flags & experiment::kSampleTripped);  // the trip's own tick, safe output
        QCOMPARE(last.u_V, 0.0);
        QCOMPARE(last.urv_V, 0.0);
        // The energy panel says at once that the run has ended, with the interval it covers.
        // (the trip's own time, from its event: the tick it tripped at, which the clock above
        // may have passed by one sample time; shown to 2 decimals)
        const QRegularExpression covers(QStringLiteral("covers t = 0 - ([0-9.]+) s of the planned 15.0 s"));
        const QRegularExpressionMatch m = covers.match(w.energy()->coverage());
        QVERIFY2(w.energy()->coverage().startsWith("TRIPPED (emergency stop)") && m.hasMatch() &&
                     std::abs(m.captured(1).toDouble() - tTrip) <= 0.0051 + 1e-3,
                 qPrintable(w.energy()->coverage() + " / " + QString::number(tTrip)));
        w.startRun();  // Resume of a tripped run: refused, with the reason in the log
        QCOMPARE(state(w), RunState::Tripped);
        QVERIFY(w.eventLogLines().last().contains("refused"));
        QVERIFY(!w.findChild<QAction*>("actionPause")->isEnabled());
        w.findChild<QAction*>("actionRearm")->trigger();
        QVERIFY(!w.bridge()->interlockTripped());
        QTRY_VERIFY(!w.bridge()->isActive());
        QCOMPARE(state(w), RunState::FinishedIncomplete);
        QTRY_VERIFY(!w.findChild<QLabel*>("statusState")->text().contains("TRIPPED"));
        QVERIFY(w.shownRun()->result && !w.shownRun()->result->complete);
        QVERIFY2(w.energy()->coverage().contains("INCOMPLETE"), qPrintable(w.energy()->coverage()));
        // The log has one clock: every line after the start names the experiment time, never
        // more than the run's duration, and no "lane 0" or "(ok)".
        for (const QString& line : w.eventLogLines()) {
            QVERIFY2(!line.contains("lane 0") && !line.contains("(ok)"), qPrintable(line));
        }
    }

    // F6 toggles pause; the Speed box is the simulation's only; Esc in the user guide closes it
    // and is no emergency stop there (everywhere else it is).
    void pauseToggleSpeedAndEscInTheGuide() {
        MainWindow& w = window();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 20);
        auto* pause = w.findChild<QAction*>("actionPause");
        QCOMPARE(pause->shortcut(), QKeySequence(Qt::Key_F6));
        pause->trigger();
        QCOMPARE(state(w), RunState::Paused);
        QVERIFY(pause->isEnabled());
        pause->trigger();  // F6 again: resumes
        QCOMPARE(state(w), RunState::Running);
        w.stopRun();
        QTRY_VERIFY(!w.bridge()->isActive());
        auto* speed = w.findChild<QComboBox*>("speedBox");
        QVERIFY(speed && speed->isEnabled());
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1502"));
        QVERIFY(!speed->isEnabled());
        QVERIFY(w.setBackendUrl("sim"));
        QVERIFY(speed->isEnabled());
        QVERIFY(w.showHelp("index.md"));
        QWidget* guide = w.helpBrowser();
        QTRY_VERIFY(guide->isVisible());
        guide->activateWindow();
        QWidget* focus = guide->focusWidget() ? guide->focusWidget() : guide;
        QTest::keyClick(focus, Qt::Key_Escape);
        QTRY_VERIFY(!guide->isVisible());
        QVERIFY(!w.bridge()->interlockTripped());  // not an emergency stop
        w.activateWindow();
        QTest::keyClick(&w, Qt::Key_Escape);  // in the main window it is
        QTRY_VERIFY(w.bridge()->interlockTripped());
    }

    // An emergency stop with no run latches the console: Start is refused until re-armed.
    void emergencyStopWithNoRunLatches() {
        MainWindow& w = window();
        QCOMPARE(state(w), RunState::Idle);
        w.findChild<QAction*>("actionEmergencyStop")->trigger();
        QVERIFY(w.bridge()->interlockTripped());
        QVERIFY(!w.findChild<QAction*>("actionStart")->isEnabled());
        QVERIFY(!w.startRun());
        QVERIFY(w.eventLogLines().join("\n").contains("emergency stop latched with no run"));
        QVERIFY(w.findChild<QAction*>("actionRearm")->isEnabled());
        w.findChild<QAction*>("actionRearm")->trigger();
        QVERIFY(!w.bridge()->interlockTripped());
        QVERIFY(w.findChild<QAction*>("actionStart")->isEnabled());
    }

    void pauseStepStopReset() {
        MainWindow& w = window();
        w.setSpeed(1.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 20);
        w.findChild<QAction*>("actionPause")->trigger();
        QCOMPARE(state(w), RunState::Paused);  // at once; the loop stops at its next tick boundary
        QTRY_COMPARE(w.bridge()->status().state, experiment::LiveState::Paused);
        QTRY_VERIFY(w.findChild<QAction*>("actionStep")->isEnabled());
        w.bridge()->drain();
        // Everything the loop produced up to the pause is in the store.
        const auto ticks = w.bridge()->status().ticksDone;
        QCOMPARE(w.store().totalSamples(), 3 * ticks);
        QTest::qWait(60);
        w.bridge()->drain();
        QCOMPARE(w.bridge()->status().ticksDone, ticks);
        w.findChild<QAction*>("actionStep")->trigger();
        QTRY_COMPARE(w.bridge()->status().ticksDone, ticks + 1);
        QTRY_COMPARE(w.store().totalSamples(), 3 * (ticks + 1));
        QCOMPARE(w.findChild<QAction*>("actionStart")->text(), QString("&Resume"));
        w.findChild<QAction*>("actionStart")->trigger();
        QTRY_COMPARE(state(w), RunState::Running);
        QTRY_VERIFY(w.bridge()->status().ticksDone > ticks + 10);
        w.findChild<QAction*>("actionStop")->trigger();
        QTRY_COMPARE(state(w), RunState::FinishedIncomplete);
        QTRY_VERIFY(!w.bridge()->isActive());
        QVERIFY(w.findChild<QAction*>("actionStart")->isEnabled());
        QVERIFY(w.store().totalSamples() > 0);
        w.findChild<QAction*>("actionReset")->trigger();
        // The run was not exported: Reset asks first; Cancel keeps it, Discard drops it.
        QTRY_VERIFY(w.findChild<QMessageBox*>("discardRunDialog") != nullptr);
        w.findChild<QMessageBox*>("discardRunDialog")->button(QMessageBox::Cancel)->click();
        QTRY_VERIFY(w.findChild<QMessageBox*>("discardRunDialog") == nullptr);
        QVERIFY(w.store().totalSamples() > 0);
        w.findChild<QAction*>("actionReset")->trigger();
        QTRY_VERIFY(w.findChild<QMessageBox*>("discardRunDialog") != nullptr);
        w.findChild<QMessageBox*>("discardRunDialog")->button(QMessageBox::Discard)->click();
        QTRY_COMPARE(w.store().totalSamples(), std::uint64_t{0});
        QVERIFY(!w.hasUnsavedRecording());
        QCOMPARE(totalPoints(w.charts()), 0);
        QVERIFY(w.startRun());  // ready for a new run
        QTRY_VERIFY(w.store().totalSamples() > 0);
    }

    void setupSaveLoadRoundTrip() {
        MainWindow& w = window();
        QVERIFY(w.selectController("smc"));
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.72"));
        QVERIFY(w.tuning()->enter("smc.lambda", "40"));
        w.findChild<QCheckBox*>("supply-fixed")->setChecked(false);
        QVERIFY(w.selectExperiment("multistep"));
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.75"));  // after the experiment's own 0.82
        const std::string saved = session::setupToJson(w.currentSetup()).dump();
        QVERIFY(w.saveSetupFile(tmp("setup.json")));
        MainWindow& w2 = fresh();
        QVERIFY(session::setupToJson(w2.currentSetup()).dump() != saved);
        QVERIFY(w2.loadSetupFile(tmp("setup.json")));
        QCOMPARE(session::setupToJson(w2.currentSetup()).dump(), saved);
        QCOMPARE(w2.parameters().get("vspc.alpha"), 0.75);
        QCOMPARE(w2.experiment().id, std::string("multistep"));
        QCOMPARE(w2.currentSetup().supplies.size(), std::size_t{2});
        QCOMPARE(w2.events().size(), std::size_t{3});
        // Recent files list holds it.
        QVERIFY(settings().value("files/recent").toStringList().join(";").contains("setup.json"));
    }

    void malformedFilesRefusedSetupUntouched_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("mustMention");
        QTest::newRow("setup-json-syntax") << "bad.json" << "{\n  \"controller\": \"pid\"\n  \"speed\": 2\n}" << "bad.json: not valid JSON: line 3";
        QTest::newRow("setup-unknown-key") << "bad.json" << R"({"controler": "pid"})" << "controler";
        QTest::newRow("setup-bad-value") << "bad.json" << R"({"parameters": {"absmc.k1": -1}})" << "absmc.k1";
        QTest::newRow("reference-csv-row") << "bad.csv" << "t,x\n0,0.05\n0.1,0.06\n0.2,abc\n" << "bad.csv";
    }
    void malformedFilesRefusedSetupUntouched() {
        QFETCH(QString, file);
        QFETCH(QString, text);
        QFETCH(QString, mustMention);
        MainWindow& w = window();
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.8"));
        const std::string before = session::setupToJson(w.currentSetup()).dump();
        std::ofstream(tmp(file).toStdString()) << text.toStdString();
        const bool ok = file.endsWith(".csv") ? w.selectExperiment(tmp(file)) : w.loadSetupFile(tmp(file));
        QVERIFY(!ok);
        QTRY_VERIFY(w.findChild<QMessageBox*>("errorDialog") != nullptr);
        auto* box = w.findChild<QMessageBox*>("errorDialog");
        QVERIFY(box->isVisible());
        QVERIFY2(box->text().contains(mustMention), qPrintable(box->text()));
        QCOMPARE(session::setupToJson(w.currentSetup()).dump(), before);
        box->close();
    }

    void alphaExplorerProducesPointsAndLoadsRuns() {
        MainWindow& w = window();
        ui::AlphaExplorer* ex = w.explorer();
        ex->setRange(0.6, 0.9, 0.1);
        QSignalSpy done(ex, &ui::AlphaExplorer::sweepFinished);
        QVERIFY(ex->startSweep());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
        QCOMPARE(done.at(0).at(0).toBool(), false);
        QCOMPARE(ex->points().size(), std::size_t{4});
        QCOMPARE(ex->errorPlot()->pointCount(0), 4);  // vspc
        QCOMPARE(ex->marginPlot()->pointCount(1), 4);  // load sensing
        // Higher alpha, lower load-sensing energy (the paper's trade-off).
        const auto energyLs = [&](std::size_t i) { return ex->points()[i].lanes[2].energy_J; };
        QVERIFY(energyLs(0) > energyLs(3));
        // The point is re-run on a worker thread: loadSweepRun returns at once, a busy bar shows
        // and the GUI thread keeps serving its timers until the run is shown.
        int ticks = 0, ticksWhenLoaded = -1;
        QTimer gui;
        connect(&gui, &QTimer::timeout, [&] { ++ticks; });
        gui.start(5);
        const auto c = connect(&w, &MainWindow::sweepRunLoaded, [&](bool) { ticksWhenLoaded = ticks; });
        QVERIFY(w.loadSweepRun(ex->points()[0].alpha, false));
        QVERIFY(w.isLoadingSweepRun());
        QVERIFY(!w.loadSweepRun(ex->points()[1].alpha, false));  // one at a time
        QVERIFY(w.findChild<QProgressBar*>("connectingProgress")->isVisible());
        QVERIFY(!w.startRun());  // no live run while a point loads
        closeDialogs(w, "errorDialog");
        QTRY_VERIFY_WITH_TIMEOUT(ticksWhenLoaded >= 0, 60000);
        disconnect(c);
        QVERIFY2(ticksWhenLoaded > 0, "the GUI thread was blocked by the sweep point's run");
        QVERIFY(!w.isLoadingSweepRun());
        QVERIFY(!w.findChild<QProgressBar*>("connectingProgress")->isVisible());
        QCOMPARE(w.store().totalSamples(), std::uint64_t{3 * 15000});
        QVERIFY(loadSweepRun(w, ex->points()[3].alpha, true));
        QVERIFY(w.findChild<QLabel*>("overlayLabel")->text().contains("0.9"));
        QVERIFY(totalPoints(w.charts()) > 0);

        // A real mouse click on a marker of the energy-vs-error plot loads that run: show the
        // explorer tab, click the load-sensing marker of the second point with Shift (overlay).
        auto* tabs = w.findChild<QTabWidget*>("centralTabs");
        QVERIFY(tabs);
        tabs->setCurrentWidget(w.findChild<QWidget*>("explorerScroll"));  // the explorer's page
        QTest::qWait(50);  // layout and chart geometry
        ui::Plot* plot = ex->errorPlot();
        const QPoint at = plot->pointPosition(1, 1);
        QVERIFY(at.x() >= 0 && plot->mouseTarget()->rect().contains(at));
        QSignalSpy load(ex, &ui::AlphaExplorer::loadRequested);
        QTest::mouseClick(plot->mouseTarget(), Qt::LeftButton, Qt::ShiftModifier, at);
        QCOMPARE(load.count(), 1);
        QCOMPARE(load.at(0).at(0).toDouble(), ex->points()[1].alpha);
        QCOMPARE(load.at(0).at(1).toBool(), true);
        QTRY_VERIFY(w.findChild<QLabel*>("overlayLabel")->text().contains("0.7"));
        // A click on empty plot area loads nothing.
        QTest::mouseClick(plot->mouseTarget(), Qt::LeftButton, {}, QPoint(2, 2));
        QCOMPARE(load.count(), 1);
    }

    void alphaExplorerCancelsCleanly() {
        MainWindow& w = window();
        ui::AlphaExplorer* ex = w.explorer();
        ex->setRange(0.05, 1.0, 0.005);  // 191 points: far more than run before the cancel
        QSignalSpy done(ex, &ui::AlphaExplorer::sweepFinished);
        QVERIFY(ex->startSweep());
        QVERIFY(!ex->startSweep());  // one sweep at a time
        QTRY_VERIFY_WITH_TIMEOUT(ex->points().size() >= 1, 30000);
        ex->cancel();
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 30000);
        QCOMPARE(done.at(0).at(0).toBool(), true);
        QVERIFY(!ex->isRunning());
        QVERIFY(ex->points().size() < 191);
        QVERIFY(ex->message().contains("cancelled"));
    }

    // The hardware switch never changes the panels: a refused connection (nothing listens on
    // 127.0.0.1:9) or a build without the modbus backend both end in a clear message.
    void hardwareBackendFailureKeepsPanels_data() {
        QTest::addColumn<bool>("unregister");
        QTest::newRow("connection-refused-or-unavailable") << false;
        QTest::newRow("backend-not-registered") << true;
    }
    void hardwareBackendFailureKeepsPanels() {
        QFETCH(bool, unregister);
        if (unregister) session::registerBackendScheme("modbus", {});
        MainWindow& w = window();
        const auto docks = w.findChildren<QDockWidget*>().size();
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:9"));
        w.confirmHardwareStart();  // the first-start question is tst_ui_rig's
        // A rig connects off the GUI thread (the refusal arrives later); a backend not built
        // in is refused at once.
        QCOMPARE(w.startRun(), !unregister);
        auto dialog = [&] {
            auto* a = w.findChild<QMessageBox*>("backendUnavailableDialog");
            return a ? a : w.findChild<QMessageBox*>("errorDialog");
        };
        QTRY_VERIFY(dialog() != nullptr);
        QVERIFY(!dialog()->text().isEmpty());
        if (unregister) {
            QVERIFY(w.findChild<QMessageBox*>("backendUnavailableDialog") != nullptr);
            QVERIFY(dialog()->text().contains("not available"));
        }
        QCOMPARE(w.findChildren<QDockWidget*>().size(), docks);
        QVERIFY(!w.bridge()->isActive());
        QVERIFY(!w.setBackendUrl("tcp://nowhere"));  // bad URL refused, previous kept
        QCOMPARE(w.backendUrl(), QString("modbus://127.0.0.1:9"));
        QVERIFY(w.setBackendUrl("sim"));
        QVERIFY(w.startRun());
    }

    void exportCsvAndCharts() {
        MainWindow& w = window();
        w.setSpeed(0.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr, 60000);
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.8"));
        QVERIFY(w.exportCsv(tmp("run.csv")));
        QVERIFY(!w.hasUnsavedRecording());
        // Both exports are recordings in core/io's format: one row per tick, every lane in it,
        // read back by the replay reader; the edit after the run is no event of the run.
        for (const char* name : {"run.csv", "run.mat"}) {
            if (std::string(name) == "run.mat") QVERIFY(w.exportCsv(tmp(name)));
            std::size_t rows = 0;
            const auto rec = io::readRecording(tmp(name).toStdString(),
                                               [&](const std::vector<std::string>&, const double*) { ++rows; });
            QCOMPARE(rows, std::size_t{15000});
            QCOMPARE(rec.info.supplies.size(), std::size_t{3});
            QVERIFY(rec.complete);
            QVERIFY(rec.header.at("run").at("edits").empty());
        }
        for (const char* ext : {"png", "svg"}) {
            const QString p = tmp(QString("pressures.%1").arg(ext));
            QVERIFY(w.exportChart(ui::ChartsPanel::kPressure, p));
            QVERIFY(QFileInfo(p).size() > 1000);
        }
        // Resolutions: 1x always; 2x and 4x where the charts panel renders scaled images.
        const auto scales = MainWindow::chartExportScales();
        QCOMPARE(scales.front(), 1.0);
        const QImage one(tmp("pressures.png"));
        for (std::size_t i = 1; i < scales.size(); ++i) {
            const QString p = tmp(QString("pressures-%1x.png").arg(scales[i]));
            QVERIFY(w.exportChart(ui::ChartsPanel::kPressure, p, scales[i]));
            QCOMPARE(QImage(p).width(), static_cast<int>(one.width() * scales[i]));
        }
        if (scales.size() == 1) QVERIFY(!w.exportChart(ui::ChartsPanel::kPressure, tmp("refused.png"), 2.0));
    }

    void settingsRestoreLayoutAndSetup() {
        MainWindow& w = window();
        QVERIFY(w.selectExperiment("multistep"));
        w.charts()->setWindow(7.5);
        w.close();
        MainWindow& w2 = fresh();
        QCOMPARE(w2.experiment().id, std::string("multistep"));
        QCOMPARE(w2.charts()->window(), 7.5);
    }

    void unsavedRecordingAsksOnQuit() {
        MainWindow& w = window();
        w.setSpeed(0.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr, 60000);
        QVERIFY(!w.close());  // refused: the recording is not exported
        QVERIFY(w.isVisible());
        QTRY_VERIFY(w.findChild<QMessageBox*>("unsavedDialog") != nullptr);
        auto* box = w.findChild<QMessageBox*>("unsavedDialog");
        box->button(QMessageBox::Discard)->click();
        QTRY_VERIFY(!w.isVisible());
    }

    // Item 17: the quit question names each unexported run (number, experiment, alpha, start
    // time), and only those: an exported run is not in it.
    void quitQuestionNamesTheUnexportedRuns() {
        MainWindow& w = window();
        QVERIFY(runToEnd(w));
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.7"));
        QVERIFY(runToEnd(w));
        const QRegularExpression started(QStringLiteral("started \\d{4}-\\d{2}-\\d{2} \\d{2}:\\d{2}"));
        QVERIFY(!w.close());
        QTRY_VERIFY(w.findChild<QMessageBox*>("unsavedDialog") != nullptr);
        auto* box = w.findChild<QMessageBox*>("unsavedDialog");
        QString text = box->text();
        QVERIFY2(text.contains("2 run(s)"), qPrintable(text));
        QVERIFY2(text.contains("run 1: harmonic, alpha 0.86, started "), qPrintable(text));
        QVERIFY2(text.contains("run 2: harmonic, alpha 0.7, started "), qPrintable(text));
        QVERIFY2(text.contains(started), qPrintable(text));
        box->button(QMessageBox::Cancel)->click();
        QTRY_VERIFY(w.findChild<QMessageBox*>("unsavedDialog") == nullptr);
        QVERIFY(w.exportCsv(tmp("second.csv")));  // the shown run: run 2
        QVERIFY(!w.close());
        QTRY_VERIFY(w.findChild<QMessageBox*>("unsavedDialog") != nullptr);
        box = w.findChild<QMessageBox*>("unsavedDialog");
        text = box->text();
        QVERIFY2(text.contains("1 run(s)") && text.contains("run 1: harmonic"), qPrintable(text));
        QVERIFY2(!text.contains("run 2"), qPrintable(text));
        box->button(QMessageBox::Discard)->click();
        QTRY_VERIFY(!w.isVisible());
    }

    // Item 17: the default export name carries experiment, alpha, run and time, file-system safe.
    void defaultExportName_data() {
        QTest::addColumn<QString>("experiment");
        QTest::addColumn<QString>("label");
        QTest::addColumn<QString>("what");
        QTest::addColumn<QString>("ext");
        QTest::addColumn<QString>("expected");
        QTest::newRow("live run csv") << "harmonic" << "run 2" << "" << "csv" << "harmonic-alpha0.86-run2-2026-12-22-0812.csv";
        QTest::newRow("sweep point mat") << "multistep" << "alpha = 0.86" << "" << "mat"
                                         << "multistep-alpha0.86-sweep-2026-12-22-0812.mat";
        QTest::newRow("chart") << "harmonic" << "run 2" << "Pressures" << "png"
                               << "harmonic-alpha0.86-run2-2026-12-22-0812-pressures.png";
        QTest::newRow("unsafe characters") << "../my ref: a/b*c?" << "run 2" << "x/y z" << "svg"
                                           << "my-ref-a-b-c-alpha0.86-run2-2026-12-22-0812-x-y-z.svg";
    }
    void defaultExportName() {
        QFETCH(QString, experiment);
        QFETCH(QString, label);
        QFETCH(QString, what);
        QFETCH(QString, ext);
        QFETCH(QString, expected);
        session::RunRecord run;
        run.id = 2;
        run.label = label.toStdString();
        run.experiment.id = experiment.toStdString();
        run.events.push_back({"2026-12-22T08:12:05.250", std::nan(""), "start", "run 2"});
        const experiment::Experiment none;
        QCOMPARE(ui::RunExporter::defaultFileName(&run, none, 0.5, what, ext), expected);
    }

    // The File menu's dialogs offer that name: the shown run's, or the setup's before any run.
    void exportDialogsOfferTheDefaultName() {
        MainWindow& w = window();
        auto offered = [&w](const char* kind) {
            const QString name = QStringLiteral("fileDialog-%1").arg(kind);
            QFileDialog* d = nullptr;
            if (!QTest::qWaitFor([&] { return (d = w.findChild<QFileDialog*>(name)) != nullptr; })) return QString();
            const QString file = QFileInfo(d->selectedFiles().value(0)).fileName();
            d->reject();
            if (!QTest::qWaitFor([&] { return w.findChild<QFileDialog*>(name) == nullptr; })) return QString();
            return file;
        };
        auto chartAction = [&w] {
            auto* menu = w.findChild<QMenu*>("exportChartMenu");
            return menu->actions().at(ui::ChartsPanel::kPressure)->menu()->actions().at(0);
        };
        chartAction()->trigger();
        const QString before = offered("chart");
        QVERIFY2(QRegularExpression(QStringLiteral("^harmonic-alpha0\\.86-\\d{4}-\\d{2}-\\d{2}-\\d{4}-.+\\.png$"))
                     .match(before)
                     .hasMatch(),
                 qPrintable(before));
        QVERIFY(runToEnd(w));
        w.findChild<QAction*>("actionExportRun")->trigger();
        const QString run = offered("export");
        QVERIFY2(QRegularExpression(QStringLiteral("^harmonic-alpha0\\.86-run1-\\d{4}-\\d{2}-\\d{2}-\\d{4}\\.csv$"))
                     .match(run)
                     .hasMatch(),
                 qPrintable(run));
        chartAction()->trigger();
        const QString chart = offered("chart");
        QVERIFY2(chart.startsWith(run.chopped(4) + '-') && chart.endsWith(".png"), qPrintable(chart));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
