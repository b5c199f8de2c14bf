// Runs as records of their own (issue "Operator-grade GUI", items 9, 10, 11, 13): an export
// carries the run's parameters and only its events, a failed start leaves the last run intact
// and exportable, the energy panel never mixes a run with another experiment's paper figures,
// and the runs table summarises the last 10 runs, shows one and overlays another.
// Offscreen, a fresh window and a temporary settings file per test.
#include <QAction>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>

#include <cmath>
#include <fstream>

#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "RunsPanel.h"
#include "TuningPanel.h"
#include "WindowFixture.h"
#include "experiment/Experiment.h"
#include "io/Recording.h"

using namespace ehss;
using ui::MainWindow;

namespace {
struct CsvExport {
    QStringList params, events, runEvents, header;
    int rows = 0;
};
CsvExport readCsv(const QString& path) {
    CsvExport out;
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return out;
    while (!f.atEnd()) {
        const QString line = QString::fromUtf8(f.readLine()).trimmed();
        if (line.startsWith("# param ")) out.params << line.mid(8);
        else if (line.startsWith("# event ")) out.events << line.mid(8);
        else if (line.startsWith("# run_event ")) out.runEvents << line.mid(12);
        else if (line.startsWith('#')) out.header << line;
        else ++out.rows;
    }
    return out;
}
// Value of "key=value unit" in the parameter block (NaN if absent).
double paramOf(const CsvExport& c, const QString& key) {
    for (const QString& p : c.params) {
        if (p.startsWith(key + "=")) return p.mid(key.size() + 1).section(' ', 0, 0).toDouble();
    }
    return std::nan("");
}
}  // namespace

class TestRuns : public uitest::WindowFixture {
    Q_OBJECT
private slots:
    // Item 9: run at alpha 0.8 with one live edit, then set alpha 0.77 and export: the CSV
    // and the MAT header hold 0.8, the CSV lists only that run's edit (applied) and its run
    // events; an earlier run exported afterwards holds its own alpha and no edits.
    void exportUsesTheRunsOwnParameters() {
        MainWindow& w = window();
        const double alpha0 = w.parameters().get("vspc.alpha");
        QVERIFY(runToEnd(w));
        const int firstRun = w.shownRun()->id;
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.8"));  // between runs: no run's edit
        w.setSpeed(10.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().ticksDone > 100);
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.tuning()->enter("vspc.sigma1", "0.9"));
        QTRY_COMPARE(applied.count(), 1);
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 30000);
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.77"));  // after the run: not its parameter
        QCOMPARE(w.parameters().get("vspc.alpha"), 0.77);

        QVERIFY(w.exportCsv(tmp("run2.csv")));
        const CsvExport c = readCsv(tmp("run2.csv"));
        QCOMPARE(c.params.size(), static_cast<qsizetype>(model::ParameterRegistry::instance().size()));
        QCOMPARE(paramOf(c, "vspc.alpha"), 0.8);
        QVERIFY(std::abs(paramOf(c, "vspc.sigma1") - w.runs().find(firstRun)->params.get("vspc.sigma1")) < 1e-12);
        QCOMPARE(c.events.size(), qsizetype{1});  // only the edit applied during this run
        QVERIFY2(c.events[0].contains("key=vspc.sigma1"), qPrintable(c.events[0]));
        QVERIFY2(!c.events[0].contains("applied_t_s=nan"), qPrintable(c.events[0]));
        QVERIFY(c.runEvents.join("\n").contains("kind=start"));
        QVERIFY(c.runEvents.join("\n").contains("kind=finish"));
        QVERIFY(c.header.join("\n").contains("# backend: sim"));
        QCOMPARE(c.rows, 1 + 3 * 15000);
        QVERIFY(w.exportCsv(tmp("run2.mat")));
        const auto rec = io::readRecording(tmp("run2.mat").toStdString(), [](const std::vector<std::string>&, const double*) {});
        QCOMPARE(rec.info.params.get("vspc.alpha"), 0.8);
        QVERIFY(w.showRun(firstRun));
        QVERIFY(w.exportCsv(tmp("run1.csv")));
        const CsvExport c1 = readCsv(tmp("run1.csv"));
        QCOMPARE(paramOf(c1, "vspc.alpha"), alpha0);
        QVERIFY(c1.events.isEmpty());
    }

    // Item 10: after a finished run, a start on a Modbus URL with no rig fails; the run stays
    // shown and exportable with its own backend, Quit and Reset still ask, and once it is
    // discarded an export is refused with a message.
    void failedStartKeepsTheLastRun() {
        MainWindow& w = window();
        QVERIFY(runToEnd(w));
        const auto samples = w.store().totalSamples();
        QCOMPARE(samples, std::uint64_t{3 * 15000});
        QVERIFY(w.setBackendUrl("modbus://127.0.0.1:1"));
        w.confirmHardwareStart();  // the first-start question is tst_ui_rig's
        QVERIFY(w.startRun());  // connecting off the GUI thread; refused when it fails
        QTRY_VERIFY(!w.bridge()->isStarting());
        QTRY_VERIFY(w.findChild<QMessageBox*>("errorDialog") != nullptr);
        closeDialogs(w, "backendUnavailableDialog");
        closeDialogs(w, "errorDialog");
        QCOMPARE(w.store().totalSamples(), samples);
        QVERIFY(w.shownRun() && w.shownRun()->backend == "sim");
        QVERIFY(w.bridge()->result() != nullptr);
        QVERIFY(w.hasUnsavedRecording());
        QVERIFY(!w.close());  // Quit asks about the unexported run
        QVERIFY(answer(w, "unsavedDialog", QMessageBox::Cancel));
        QVERIFY(w.isVisible());
        QVERIFY(w.eventLogLines().join("\n").contains("start refused"));

        QVERIFY(w.exportCsv(tmp("kept.csv")));
        const CsvExport c = readCsv(tmp("kept.csv"));
        QCOMPARE(c.rows, 1 + 3 * 15000);
        QVERIFY(c.header.join("\n").contains("# backend: sim"));
        QVERIFY(!w.hasUnsavedRecording());

        // Exported: Reset discards without asking; then there is nothing to export.
        w.resetRun();
        QVERIFY(!w.findChild<QMessageBox*>("discardRunDialog"));
        QCOMPARE(w.store().totalSamples(), std::uint64_t{0});
        QVERIFY(!w.exportCsv(tmp("empty.csv")));
        QTRY_VERIFY(w.findChild<QMessageBox*>("errorDialog") != nullptr);
        QVERIFY(w.lastError().contains("no run with samples"));
        QVERIFY(!QFile::exists(tmp("empty.csv")));
    }

    // Item 11: the energy panel keeps the run's own experiment's paper figures and names the
    // run after another experiment is chosen; after a reset it shows the new experiment's.
    void energyPanelNeverMixesRunAndExperiment() {
        MainWindow& w = window();
        const auto harmonic = experiment::makeBuiltinExperiment("harmonic");
        const auto multistep = experiment::makeBuiltinExperiment("multistep");
        QVERIFY(harmonic.paper && multistep.paper);
        QVERIFY(harmonic.paper->fixed_J != multistep.paper->fixed_J);
        QVERIFY(runToEnd(w));
        const double bar = w.energy()->barValue_J(0);
        QVERIFY(bar > 0.0);
        QVERIFY(w.selectExperiment("multistep"));
        QCOMPARE(w.experiment().id, std::string("multistep"));
        QCOMPARE(w.energy()->bars()->paper_J(0), harmonic.paper->fixed_J);
        QCOMPARE(w.energy()->barValue_J(0), bar);
        QVERIFY2(w.energy()->caption().contains("last run: harmonic"), qPrintable(w.energy()->caption()));
        w.setDiscardOnClose(true);
        w.resetRun();
        QCOMPARE(w.energy()->bars()->paper_J(0), multistep.paper->fixed_J);
        QCOMPARE(w.energy()->barValue_J(0), 0.0);
        QVERIFY2(w.energy()->caption().contains("multistep"), qPrintable(w.energy()->caption()));
    }

    // Item 13: one table row per run and supply with the RunResult's figures; show an older
    // run, overlay another; only the last 10 runs are kept.
    void runsTableShowOverlayAndKeepTen() {
        MainWindow& w = window();
        QVERIFY(runToEnd(w));
        const int first = w.shownRun()->id;
        const auto firstResult = *w.bridge()->result();
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.7"));
        QVERIFY(runToEnd(w));
        const int second = w.shownRun()->id;
        QTableWidget* t = w.runsPanel()->table();
        QCOMPARE(t->rowCount(), 6);
        // Newest first: the second run's rows, then the first's; row 3 is the first run's fixed lane.
        QCOMPARE(w.runsPanel()->runAt(0), second);
        QCOMPARE(w.runsPanel()->runAt(3), first);
        const auto& fixed = firstResult.lanes[0];
        QCOMPARE(t->item(3, ui::RunsPanel::kEnergy)->text(), QString::number(fixed.energy_J / 1e3, 'f', 2));
        QCOMPARE(t->item(3, ui::RunsPanel::kMaxError)->text(), QString::number(fixed.metrics.maxAbsError_m * 1e3, 'f', 3));
        QCOMPARE(t->item(3, ui::RunsPanel::kRmsError)->text(), QString::number(fixed.metrics.rmsError_m() * 1e3, 'f', 3));
        QCOMPARE(t->item(3, ui::RunsPanel::kPeakFlow)->text(),
                 QString::number(fixed.metrics.peakPumpFlow_m3_s * 6e4, 'f', 1));
        QVERIFY(t->item(5, ui::RunsPanel::kSaving)->text().endsWith("%"));

        // Show the first run (double-click), overlay the second (button).
        emit t->cellDoubleClicked(3, 0);
        QCOMPARE(w.shownRun()->id, first);
        QCOMPARE(w.energy()->barValue_J(0), w.shownRun()->store.last(0)->supply_J);
        w.runsPanel()->selectRun(second);
        w.findChild<QPushButton*>("runsOverlay")->click();
        QTRY_VERIFY(w.findChild<QLabel*>("overlayLabel")->text().contains("run " + QString::number(second)));
        QVERIFY(w.findChild<QLabel*>("statusState")->text().contains("review run " + QString::number(first)));

        // A short experiment, and sweep points loaded as runs: only 10 are kept.
        const QString shortExp = tmp("short.json");
        std::ofstream(shortExp.toStdString())
            << R"({"id": "short", "duration_s": 0.3, "reference": {"type": "steps", "start_m": 0.05, "moves": [[0.05, 0.1, 0.06]]}})";
        QVERIFY(w.selectExperiment(shortExp));
        for (int i = 0; i < 10; ++i) QVERIFY(w.loadSweepRun(0.6 + 0.02 * i, false));
        QCOMPARE(w.runs().size(), std::size_t{10});
        QVERIFY(w.runs().find(first) == nullptr && w.runs().find(second) == nullptr);
        QCOMPARE(t->rowCount(), 30);
        QVERIFY(w.findChild<QLabel*>("overlayLabel")->text().isEmpty() ||
                !w.findChild<QLabel*>("overlayLabel")->isVisible());
    }
};

QTEST_MAIN(TestRuns)
#include "tst_runs.moc"
