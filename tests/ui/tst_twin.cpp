// The shadow twin in the GUI: the Setup panel's Twin box follows the backend (on for a rig, off
// for the simulation, the user's choice kept in a setup file; a file without the key still
// loads), and a hardware run against ehss-virtual-rig with a plant fault shows the twin's
// traces, fills the residual chart and logs the monitor's alarm naming the signal and its
// cause (a p1 transmitter offset). Offscreen, every wait bounded. The window of the fault run is saved as
// tests/ui/twin-gui-fault.png in the build directory (look at it: a blank chart is a failure).
#include <QCheckBox>
#include <QAction>
#include <QTreeWidget>
#include <QTableWidget>
#include <QPushButton>
#include <QDialog>
#include <QLabel>
#include <QDir>
#include <QElapsedTimer>
#include <QSettings>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <limits>
#include <cmath>
#include <fstream>

#include "../rig/RigTestSupport.h"
#include "ChartsPanel.h"
#include "ElidedLabel.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "RunBanner.h"
#include "SetupPanel.h"
#include "plot/Plot.h"
#include "rig/ResidualMonitor.h"
#include "session/SetupFile.h"

using namespace ehss;

namespace {
// The plot index of the trace a chart draws under legend name, or -1.
int traceNamed(ui::Plot* p, const QString& name) {
    for (int i = 0; i < p->traceCount(); ++i) {
        if (p->traceStyle(i).name == name) return i;
    }
    return -1;
}
// A main window on a temporary settings file (its recordings folder in it), shown at size.
struct TempWindow {
    explicit TempWindow(QSize size) : settings(dir.filePath("settings.ini"), QSettings::IniFormat), w(prepared()) {
        w.setDiscardOnClose(true);
        w.resize(size);
        w.show();
    }
    QSettings* prepared() {
        settings.setValue("recordings/folder", dir.filePath("recordings"));
        return &settings;
    }
    QTemporaryDir dir;
    QSettings settings;
    ui::MainWindow w;
};
}  // namespace

class TestUiTwin : public QObject {
    Q_OBJECT
private slots:
    void twinFollowsTheBackendAndTheSetup() {
        TempWindow tw({1280, 800});
        ui::MainWindow& w = tw.w;
        QTemporaryDir& dir = tw.dir;
        auto* box = w.findChild<QCheckBox*>("twinBox");
        QVERIFY(box && box->isVisible());
        QVERIFY(!box->toolTip().isEmpty());
        QVERIFY(!box->isChecked());  // the window opens on the simulation
        QVERIFY(!w.currentSetup().twin);
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1502"));
        QVERIFY(box->isChecked());  // a rig: on
        QVERIFY(w.currentSetup().twin);
        box->setChecked(false);     // the user's choice stands ...
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1503"));
        QVERIFY(!box->isChecked());  // ... while it stays a rig
        QVERIFY(w.setBackendUrl("sim"));
        QVERIFY(!box->isChecked());
        box->setChecked(true);      // a twin on the simulation, if asked for
        QVERIFY(w.currentSetup().twin);
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1502"));
        QVERIFY(box->isChecked());
        QVERIFY(w.setBackendUrl("sim"));
        QVERIFY(!box->isChecked());  // back on the simulation: off

        // Saved with the setup, loaded back as saved (not the backend's default).
        box->setChecked(true);
        const QString path = dir.filePath("setup.json");
        QVERIFY(w.saveSetupFile(path));
        QCOMPARE(session::loadSetup(path.toStdString()).twin, true);
        box->setChecked(false);
        QVERIFY(w.loadSetupFile(path));
        QVERIFY(box->isChecked());
        QCOMPARE(w.backendUrl(), QString("sim"));
        // An older setup without the key: the default of its backend.
        const QString old = dir.filePath("old-rig.json");
        std::ofstream(old.toStdString()) << R"({"backend": "modbus://127.0.0.1:1502", "speed": 1})";
        QVERIFY2(w.loadSetupFile(old), qPrintable(w.lastError()));
        QVERIFY(box->isChecked());
        const QString oldSim = dir.filePath("old-sim.json");
        std::ofstream(oldSim.toStdString()) << R"({"backend": "sim"})";
        QVERIFY2(w.loadSetupFile(oldSim), qPrintable(w.lastError()));
        QVERIFY(!box->isChecked());
        // Anything but a boolean is refused, naming the key; the setup stays as it was.
        const QString bad = dir.filePath("bad.json");
        std::ofstream(bad.toStdString()) << R"({"twin": "yes"})";
        QVERIFY(!w.loadSetupFile(bad));
        QVERIFY2(w.lastError().contains("'twin'"), qPrintable(w.lastError()));
        QVERIFY(!box->isChecked());
    }

    // A simulated run without the twin shows no twin traces and no residual chart; with it
    // (the model is the plant: residuals near zero) the residual chart comes right after the
    // pressures: under them at 1024x700 (one column of charts), as wide.
    void residualChartOnlyForARunWithATwin() {
        TempWindow tw({1024, 700});
        ui::MainWindow& w = tw.w;
        w.setSpeed(0.0);
        auto runOnce = [&](bool twin) {
            w.setupPanel()->setTwin(twin);
            QVERIFY(w.startRun());
            QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr && !w.bridge()->isActive(), 60000);
        };
        ui::ChartsPanel* charts = w.charts();
        QWidget* residual = charts->plot(ui::ChartsPanel::kResidual)->widget();
        runOnce(false);
        QVERIFY(!w.shownRun()->twin);
        QVERIFY(!charts->twin());
        QVERIFY(!residual->isVisible());
        ui::Plot* pressure = charts->plot(ui::ChartsPanel::kPressure);
        QCOMPARE(charts->pointCount(ui::ChartsPanel::kPressure, traceNamed(pressure, "ps twin")), 0);
        QVERIFY(charts->pointCount(ui::ChartsPanel::kPressure, traceNamed(pressure, "ps")) > 0);
        const int widthAlone = pressure->widget()->width();
        runOnce(true);
        QVERIFY(w.shownRun()->twin);
        QVERIFY(charts->twin());
        QTRY_VERIFY(residual->isVisible());
        QVERIFY(charts->pointCount(ui::ChartsPanel::kResidual, 0) > 0);
        QVERIFY(charts->pointCount(ui::ChartsPanel::kPressure, traceNamed(pressure, "ps twin")) > 0);
        QCOMPARE(charts->columns(), 1);
        QTRY_COMPARE(residual->width(), widthAlone);
        // Item 11: each residual over its threshold, the +-1 lines dashed: on this clean run
        // (the model is the plant) every residual stays well inside them, whatever its unit.
        ui::Plot* rp = charts->plot(ui::ChartsPanel::kResidual);
        const int upper = traceNamed(rp, "threshold");
        QVERIFY(upper >= 0 && charts->pointCount(ui::ChartsPanel::kResidual, upper) > 0);
        QVERIFY2(rp->yMin() <= -1.0 && rp->yMax() >= 1.0 && rp->yMin() > -3.0 && rp->yMax() < 3.0,
                 qPrintable(QString("%1 .. %2").arg(rp->yMin()).arg(rp->yMax())));
        QCOMPARE(charts->residualThresholds(), rig::MonitorConfig{}.threshold);

        QCOMPARE(residual->y(), pressure->widget()->geometry().bottom() + 1 + 2);  // the grid's spacing
        QVERIFY(residual->height() >= residual->minimumHeight() && residual->minimumHeight() > 80);
        // Showing the run without a twin again hides them.
        QVERIFY(w.showRun(w.runs().at(0).id));
        QVERIFY(!charts->twin());
        QVERIFY(!residual->isVisible());
    }

    // A rig whose p1 transmitter reads 3 bar high from 2 s after enable (a supply deficit of
    // 10 bar, the other fault the brief offers, trips this rig's following-error interlock at
    // once, with or without a twin): the twin (the run's model) sees the true p1, so r_p1 steps
    // to about +3 bar (the pressure correction pulls the twin slowly toward the offset) and the
    // monitor names p1 and transmitter drift as the cause.
    void hardwareRunWithAPlantFaultRaisesATwinAlarm() {
        auto rigProc = rigtest::startRigOnTime({"--supply", "load_sensing", "--plant-fault", "offset:p1:3e5@2"});
        TempWindow tw({1366, 860});
        ui::MainWindow& w = tw.w;
        QVERIFY(w.setBackendUrl(QString::fromStdString(rigProc.url())));
        // The GUI flow and the alarm's cause are checked, not the loop's timing: slack for a
        // busy machine (rigtest::giveSlack).
        QVERIFY(rigtest::giveSlack(w));
        QVERIFY(w.findChild<QCheckBox*>("twinBox")->isChecked());  // from the GUI: on for the rig
        w.confirmHardwareStart();
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->isActive(), 10000);
        // About 5 s of the harmonic (bounded: 20 s of wall time).
        QElapsedTimer t;
        t.start();
        // (A trip stops the experiment clock: it ends the wait and is named.)
        while (w.bridge()->status().experimentTime_s < 5.0 && w.bridge()->isActive() && !w.bridge()->interlockTripped() &&
               t.elapsed() < 20000) {
            QTest::qWait(50);
        }
        QVERIFY2(!w.bridge()->interlockTripped(), qPrintable(w.bridge()->interlockCause()));  // a warning, no trip
        QVERIFY2(w.bridge()->status().experimentTime_s >= 5.0, qPrintable(QString::number(w.bridge()->status().experimentTime_s)));
        w.redrawNow();
        const QString shot = QStringLiteral(EHSS_BINARY_DIR "/tests/ui/twin-gui-fault.png");
        QVERIFY(w.grab().save(shot));
        qInfo("screenshot: %s", qPrintable(shot));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);

        const session::RunRecord* run = w.shownRun();
        QVERIFY(run && run->hardware() && run->twin);
        // The alarm in the event log: p1, its statistic against the threshold in bar, the cause.
        const QStringList log = w.eventLogLines();
        QString alarm;
        for (const QString& l : log) {
            if (l.contains(" · twin: p1 residual")) alarm = l;
        }
        QVERIFY2(!alarm.isEmpty(), qPrintable(log.join("\n")));
        QVERIFY2(alarm.contains("moving RMS") && alarm.contains(" bar, threshold 2 bar, mean ") && alarm.contains("p1 transmitter drift"),
                 qPrintable(alarm));
        QVERIFY2(!log.join("\n").contains(" · trip: "), qPrintable(log.join("\n")));
        // The status bar's warning (amber, not the trip banner), the whole alarm in its tooltip.
        auto* warning = w.findChild<ui::ElidedLabel*>("statusTwin");
        QVERIFY(warning && warning->isVisible());
        QVERIFY2(warning->fullText().contains("p1 residual") && warning->fullText().contains("p1 transmitter drift"),
                 qPrintable(warning->fullText()));
        QVERIFY(warning->toolTip().contains("threshold 2 bar"));
        QVERIFY(!w.banner()->tripShown());
        // And in the run's own events (exports carry them), at or after the fault.
        bool inEvents = false;
        for (const auto& e : run->events) {
            if (e.kind == "twin" && e.text.rfind("p1 residual", 0) == 0) {
                inEvents = true;
                QVERIFY2(e.t_s >= 1.5, qPrintable(QString::number(e.t_s)));
            }
        }
        QVERIFY(inEvents);

        // The residual chart: shown, its series filled, r_p1 well above zero after the fault.
        ui::ChartsPanel* charts = w.charts();
        QVERIFY(charts->twin());
        ui::Plot* res = charts->plot(ui::ChartsPanel::kResidual);
        QVERIFY(res->widget()->isVisible());
        QVERIFY(traceNamed(res, "r_p1") >= 0);
        for (int i = 0; i < res->traceCount(); ++i) {
            const bool line = res->traceStyle(i).name == "threshold";  // +-1: a straight line, two points
            QVERIFY2(charts->pointCount(ui::ChartsPanel::kResidual, i) > (line ? 1 : 10), qPrintable(QString::number(i)));
        }
        // Item 11: drawn over its 2 bar threshold, the 3 bar offset rises above the +1 line (to
        // about 1.5); over a threshold twice as high it stays under it.
        const int rp1 = traceNamed(res, "r_p1");
        auto highestPx = [&] {  // the top of the r_p1 trace, in pixels (smaller is higher)
            int top = std::numeric_limits<int>::max();
            for (int i = 0; i < charts->pointCount(ui::ChartsPanel::kResidual, rp1); ++i) {
                const QPoint p = res->pointPosition(rp1, i);
                if (p.y() >= 0) top = std::min(top, p.y());  // (a gap's break point maps nowhere)
            }
            return top;
        };
        auto levelPx = [&](double y) { return res->mapToWidget(QPointF(2.0, y)).y(); };
        QVERIFY2(highestPx() < levelPx(1.4), qPrintable(QString("%1 vs %2").arg(highestPx()).arg(levelPx(1.4))));
        const auto threshold = charts->residualThresholds();
        charts->setResidualThresholds({threshold[0], threshold[1], 2 * threshold[2], threshold[3], threshold[4]});
        QTest::qWait(50);  // the chart lays its series out again
        QVERIFY2(highestPx() > levelPx(1.0), qPrintable(QString("%1 vs %2").arg(highestPx()).arg(levelPx(1.0))));
        charts->setResidualThresholds(threshold);
        const auto& samples = w.store().lane(0);
        double before = 0.0, after = 0.0;
        int nAfter = 0;
        for (const auto& s : samples) {
            if (!(s.flags & experiment::kSampleTwin)) continue;
            const double r_bar = s.rp1_Pa * 1e-5;
            if (s.t_s > 0.8 && s.t_s < 1.8) before = std::max(before, std::fabs(r_bar));
            if (s.t_s > 3.5) {
                after += r_bar;
                ++nAfter;
            }
        }
        QVERIFY(nAfter > 100);
        after /= nAfter;
        qInfo("r_p1: |max| %.2f bar before the fault, mean %.2f bar after", before, after);
        QVERIFY2(after > 2.0 && after < 3.5, qPrintable(QString::number(after)));  // 3 bar, partly corrected
        QVERIFY2(before < 1.0, qPrintable(QString::number(before)));
        // The twin's traces beside the measured ones.
        ui::Plot* pos = charts->plot(ui::ChartsPanel::kPosition);
        ui::Plot* pr = charts->plot(ui::ChartsPanel::kPressure);
        QVERIFY(charts->pointCount(ui::ChartsPanel::kPosition, traceNamed(pos, "x twin")) > 10);
        for (const char* n : {"p1 twin", "p2 twin", "ps twin"}) {
            QVERIFY2(charts->pointCount(ui::ChartsPanel::kPressure, traceNamed(pr, n)) > 10, n);
            QCOMPARE(pr->traceStyle(traceNamed(pr, n)).style, Qt::DashLine);
        }
    }

    // Issue 20, item 4: commissioning in the GUI on a rig unlike the model (a 3 ms spool lag,
    // Stribeck friction, sensor noise). Uncommissioned, the twin says so under the setup dock's
    // twin box, in the status bar for the whole run and in the event log. A clean run (6 s of the
    // harmonic) is recorded, ticked in Run > Commission twin…, computed (ehss-cli twin-baseline's
    // code) and kept: the note says commissioned, the setup carries the baseline, and the next
    // run on the rig judges by its thresholds. Screenshots of the dialog and of the commissioned
    // run: tests/ui/twin-commission-dialog.png, twin-commissioned-run.png.
    void commissioningInTheGuiIsUsedByTheNextRun() {
        auto rigProc = rigtest::startRig({"--supply", "load_sensing", "--spool-lag-ms", "3", "--friction", "stribeck",
                                          "--noise-x-mm", "0.005", "--noise-p-bar", "0.2"});
        TempWindow tw({1366, 860});
        ui::MainWindow& w = tw.w;
        const QString url = QString::fromStdString(rigProc.url());
        QVERIFY(w.setBackendUrl(url));
        auto* note = w.findChild<QLabel*>("twinNote");
        QVERIFY(note && note->isVisible());
        QVERIFY2(note->text().startsWith("uncommissioned"), qPrintable(note->text()));
        session::Setup s = w.currentSetup();
        QVERIFY(s.twinBaseline.is_null());
        s.experiment = {{"id", "harmonic-6s"}, {"duration_s", 6.0}, {"reference", {{"type", "builtin"}, {"id", "harmonic"}}}};
        QVERIFY(w.applySetup(s, "test"));
        w.confirmHardwareStart();
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->isActive(), 10000);
        auto* status = w.findChild<ui::ElidedLabel*>("statusTwin");
        QVERIFY(status && status->isVisible());
        QVERIFY2(status->fullText().contains("uncommissioned"), qPrintable(status->fullText()));
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 30000);
        QVERIFY(w.eventLogLines().join("\n").contains("shadow twin uncommissioned"));
        const session::RunRecord* clean = w.shownRun();
        QVERIFY(clean && clean->hardware() && !clean->recordingPath.empty());
        QVERIFY2(clean->result && clean->result->complete, "the commissioning run did not run to its end");

        w.findChild<QAction*>("commissionTwinAction")->trigger();
        QDialog* dlg = nullptr;
        QTRY_VERIFY((dlg = w.findChild<QDialog*>("twinCommissionDialog")) && dlg->isVisible());
        auto* runs = dlg->findChild<QTreeWidget*>("twinCommissionRuns");
        QCOMPARE(runs->topLevelItemCount(), 1);
        QCOMPARE(runs->topLevelItem(0)->checkState(0), Qt::Checked);  // clean: ticked
        auto* keep = dlg->findChild<QPushButton*>("twinCommissionKeep");
        QVERIFY(!keep->isEnabled());
        dlg->findChild<QPushButton*>("twinCommissionCompute")->click();
        auto* result = dlg->findChild<QTableWidget*>("twinCommissionResult");
        QVERIFY2(keep->isEnabled(), qPrintable(dlg->findChild<QLabel*>("twinCommissionStatus")->text()));
        for (int r = 0; r < 5; ++r) QVERIFY(result->item(r, 1) && !result->item(r, 1)->text().isEmpty());
        QVERIFY(dlg->grab().save(QStringLiteral(EHSS_BINARY_DIR "/tests/ui/twin-commission-dialog.png")));
        keep->click();
        QTRY_VERIFY(!w.findChild<QDialog*>("twinCommissionDialog"));
        QVERIFY2(note->text().startsWith("commissioned on 1 clean run"), qPrintable(note->text()));
        const session::Setup kept = w.currentSetup();
        QVERIFY(!kept.twinBaseline.is_null());  // saved with the rig's setup
        const auto thresholds = ehss::rig::twinBaselineFromJson(kept.twinBaseline, "setup").threshold;
        QVERIFY(thresholds != ehss::rig::MonitorConfig{}.threshold);

        // The next run on the rig: commissioned, judged by the kept thresholds.
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        (void)QTest::qWaitFor([&] { return w.bridge()->isActive(); }, 10000);
        if (!w.bridge()->isActive()) {
            for (const QString& l : w.eventLogLines()) qInfo("%s", qPrintable(l));
        }
        QVERIFY2(w.bridge()->isActive(), qPrintable(w.lastError()));
        QElapsedTimer t;
        t.start();
        while (w.bridge()->status().experimentTime_s < 3.0 && w.bridge()->isActive() && t.elapsed() < 20000) QTest::qWait(50);
        QVERIFY(!status->isVisible() || !status->fullText().contains("uncommissioned"));
        w.redrawNow();
        QVERIFY(w.grab().save(QStringLiteral(EHSS_BINARY_DIR "/tests/ui/twin-commissioned-run.png")));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
        const session::RunRecord* next = w.shownRun();
        QVERIFY(next && next != clean && next->twin);
        QCOMPARE(next->twinThresholds, thresholds);
        QVERIFY(w.eventLogLines().join("\n").contains("shadow twin commissioned on 1 clean run"));
    }
};

QTEST_MAIN(TestUiTwin)
#include "tst_twin.moc"
