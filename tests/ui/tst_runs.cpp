// Runs as records of their own (issue "Operator-grade GUI", items 9, 10, 11, 13): an export
// carries the run's parameters and only its events, a failed start leaves the last run intact
// and exportable, the energy panel never mixes a run with another experiment's paper figures,
// and the runs table summarises the last 10 runs, shows one and overlays another.
// Offscreen, a fresh window and a temporary settings file per test.
#include <QAction>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "RunsPanel.h"
#include "SetupPanel.h"
#include "TuningPanel.h"
#include "WindowFixture.h"
#include "experiment/Experiment.h"
#include "../core/ScopedTmpfs.h"
#include "experiment/SignalCatalogue.h"
#include "io/Recording.h"
#include "io/Replay.h"

using namespace ehss;
using ui::MainWindow;

namespace {
// An export read back by core/io's recording reader (what ehss-cli replay reads).
struct Export {
    io::RecordingReader rec;
    std::size_t rows = 0;
    std::string error;  // empty: read
    const nlohmann::json& run() const { return rec.header.at("run"); }
    QStringList eventKinds() const {
        QStringList k;
        for (const auto& e : run().at("events")) k << QString::fromStdString(e.at("kind").get<std::string>());
        return k;
    }
};
Export readExport(const QString& path) {
    Export out;
    try {
        out.rec = io::readRecording(path.toStdString(), [&](const std::vector<std::string>&, const double*) { ++out.rows; });
    } catch (const std::exception& e) {
        out.error = e.what();
    }
    return out;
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
        const Export c = readExport(tmp("run2.csv"));
        QVERIFY2(c.error.empty(), c.error.c_str());
        QVERIFY(c.rec.complete);
        QCOMPARE(c.rec.info.params.get("vspc.alpha"), 0.8);
        QVERIFY(std::abs(c.rec.info.params.get("vspc.sigma1") - w.runs().find(firstRun)->params.get("vspc.sigma1")) < 1e-12);
        const auto& edits = c.run().at("edits");
        QCOMPARE(edits.size(), std::size_t{1});  // only the edit applied during this run
        QCOMPARE(edits[0].at("key").get<std::string>(), std::string("vspc.sigma1"));
        QCOMPARE(edits[0].at("new").get<double>(), 0.9);
        QVERIFY2(edits[0].at("applied_t_s").is_number(), edits[0].dump().c_str());  // applied, not NaN (null)
        QVERIFY(c.eventKinds().contains("start"));
        QVERIFY(c.eventKinds().contains("finish"));
        QCOMPARE(c.run().at("backend").get<std::string>(), std::string("sim"));
        QCOMPARE(c.rows, std::size_t{15000});  // one row per tick, every lane in it
        QCOMPARE(c.rec.info.supplies.size(), std::size_t{3});
        QVERIFY(w.exportCsv(tmp("run2.mat")));
        const Export m = readExport(tmp("run2.mat"));
        QVERIFY2(m.error.empty(), m.error.c_str());
        QCOMPARE(m.rec.info.params.get("vspc.alpha"), 0.8);
        // The same edits; the events gained the CSV export (a run event of its own).
        QCOMPARE(m.run().at("edits"), c.run().at("edits"));
        QCOMPARE(m.run().at("events").size(), c.run().at("events").size() + 1);
        QCOMPARE(m.eventKinds().last(), QString("export"));
        QVERIFY(w.showRun(firstRun));
        QVERIFY(w.exportCsv(tmp("run1.csv")));
        const Export c1 = readExport(tmp("run1.csv"));
        QVERIFY2(c1.error.empty(), c1.error.c_str());
        QCOMPARE(c1.rec.info.params.get("vspc.alpha"), alpha0);
        QVERIFY(c1.run().at("edits").empty());
    }

    // Item 10: after a finished run, a start on a Modbus URL with no rig fails; the run stays
    // shown and exportable with its own backend, Quit and Reset still ask, and once it is
    // discarded an export is refused with a message.
    // View > Full-resolution history: the next run keeps that much run time at full
    // resolution and the rest as its min/max history; values outside [10, 3600] s are refused.
    void fullResolutionWindowIsAPreference() {
        MainWindow& w = window();
        QCOMPARE(w.fullResolutionWindow_s(), 120.0);
        for (double bad : {5.0, 5000.0, std::numeric_limits<double>::quiet_NaN()}) QVERIFY(!w.setFullResolutionWindow_s(bad));
        QVERIFY(w.setFullResolutionWindow_s(10.0));
        QVERIFY(w.eventLogLines().join("\n").contains("charts keep 10 s at full resolution"));
        QVERIFY(runToEnd(w));
        const auto& store = w.store();
        QCOMPARE(store.limits().recentSamples, std::size_t{10000});
        QCOMPARE(store.totalSamples(), std::uint64_t{3 * 15000});
        for (int l = 0; l < store.laneCount(); ++l) {
            QVERIFY(store.historyCount(l) > 0);  // the first 5 s as min/max buckets
            QVERIFY(store.lane(l).size() - store.historyCount(l) >= 10000);
            QVERIFY(store.lane(l).back().t_s > 14.99);  // the newest samples are the run's last
        }
        QVERIFY(w.setFullResolutionWindow_s(120.0));
    }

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
        const Export c = readExport(tmp("kept.csv"));
        QVERIFY2(c.error.empty(), c.error.c_str());
        QCOMPARE(c.rows, std::size_t{15000});
        QCOMPARE(c.run().at("backend").get<std::string>(), std::string("sim"));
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

    // Both exports go through core/io's recording writer: read back by the replay reader,
    // every lane and every recorded signal of the catalogue equals the run's stored samples
    // (MAT exactly, CSV to its %.9g), and ehss-cli's replay takes the file (pilot_J included).
    void exportReadsBackAsTheStoredSamples_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<double>("tolerance");  // relative; %.9g keeps 9 significant digits
        QTest::addColumn<bool>("twin");
        QTest::newRow("csv") << "back.csv" << 5e-9 << false;
        QTest::newRow("mat") << "back.mat" << 0.0 << false;
        QTest::newRow("csv-twin") << "back-twin.csv" << 5e-9 << true;
        QTest::newRow("mat-twin") << "back-twin.mat" << 0.0 << true;
    }
    void exportReadsBackAsTheStoredSamples() {
        QFETCH(QString, file);
        QFETCH(double, tolerance);
        QFETCH(bool, twin);
        MainWindow& w = window();
        w.setupPanel()->setTwin(twin);
        QVERIFY(runToEnd(w));
        QCOMPARE(w.shownRun()->twin, twin);
        const session::SampleStore& store = w.shownRun()->store;
        QCOMPARE(store.laneCount(), 3);
        QVERIFY(w.exportCsv(tmp(file)));
        std::size_t tick = 0;
        std::string diff;
        std::vector<std::string> columns;
        const auto rec = io::readRecordingSamples(tmp(file).toStdString(), [&](std::span<const experiment::Sample> got) {
            if (got.size() != 3) diff = "lanes: " + std::to_string(got.size());
            for (std::size_t l = 0; l < got.size() && diff.empty(); ++l) {
                const auto& want = store.lane(static_cast<int>(l))[tick];
                if (got[l].supply != want.supply) diff = "supply of lane " + std::to_string(l);
                for (const auto& d : experiment::kSignals) {
                    if (!d.recorded) continue;
                    const double a = d.get(got[l]), b = d.get(want);
                    const bool same = (std::isnan(a) && std::isnan(b)) ||
                                      std::abs(a - b) <= tolerance * std::max(1.0, std::abs(b));
                    if (!same && diff.empty()) {
                        diff = std::string(d.name) + " of lane " + std::to_string(l) + " at tick " + std::to_string(tick) +
                               ": " + std::to_string(a) + " read, " + std::to_string(b) + " stored";
                    }
                }
            }
            ++tick;
        });
        QVERIFY2(diff.empty(), diff.c_str());
        QCOMPARE(tick, store.lane(0).size());
        QVERIFY(rec.complete);
        // Every recorded lane signal; the twin's residuals only for a run with a twin.
        for (const auto& d : experiment::kSignals) {
            if (!d.recorded || d.scope != experiment::SignalScope::Lane) continue;
            const std::string col = "load_sensing." + std::string(d.name);
            const bool expected = twin || d.availability != experiment::SignalAvailability::TwinOnly;
            QVERIFY2((std::find(rec.columns.begin(), rec.columns.end(), col) != rec.columns.end()) == expected, col.c_str());
        }
        const auto replay = io::replayRecording(tmp(file).toStdString());
        QCOMPARE(replay.rows, store.lane(0).size());
        QVERIFY(replay.complete);
    }

    // An export to a full disk (a real one: a 200 kB tmpfs) fails with the file and errno's
    // reason in the error dialog, the run stays unexported, and what was written reads as an
    // incomplete recording.
    void exportToAFullDiskReportsIt_data() {
        QTest::addColumn<QString>("file");
        QTest::newRow("csv") << "full/x.csv";
        QTest::newRow("mat") << "full/x.mat";
    }
    void exportToAFullDiskReportsIt() {
        QFETCH(QString, file);
        MainWindow& w = window();
        QVERIFY(runToEnd(w));
        QVERIFY(QDir(tmp("")).mkpath("full"));
        const test::ScopedTmpfs disk(tmp("full").toStdString(), "200k");
        QVERIFY2(disk.mounted(), disk.error().c_str());
        QVERIFY(!w.exportCsv(tmp(file)));
        QTRY_VERIFY(w.findChild<QMessageBox*>("errorDialog") != nullptr);
        closeDialogs(w, "errorDialog");
        QVERIFY2(w.lastError().contains("No space left on device"), qPrintable(w.lastError()));
        QVERIFY2(w.lastError().contains(tmp(file)), qPrintable(w.lastError()));
        QVERIFY(w.hasUnsavedRecording());
        // The part written before the disk filled does not pass for a whole export.
        const Export part = readExport(tmp(file));
        QVERIFY2(part.error.empty(), part.error.c_str());
        QVERIFY(!part.rec.complete);
    }

    // The charts' channels are catalogue signals: each shows its catalogue value in the chart's
    // display unit; the set is what the GUI has always drawn (e = x - x_d on the error chart),
    // and the shadow twin's (its traces and the residual chart, drawn for a run with a twin;
    // the residuals in mm and bar, drawn over their thresholds).
    void chartChannelsComeFromTheCatalogue() {
        using experiment::SignalId;
        MainWindow& w = window();
        const ui::ChartsPanel* charts = w.charts();
        const std::vector<std::vector<SignalId>> expected = {
            {SignalId::Reference, SignalId::Position, SignalId::TwinPosition},
            {SignalId::TrackingError},
            {SignalId::P1, SignalId::P2, SignalId::Ps, SignalId::Psd, SignalId::Margin, SignalId::TwinP1,
             SignalId::TwinP2, SignalId::TwinPs},
            {SignalId::Valve, SignalId::Prv},
            {SignalId::PumpFlow, SignalId::PumpFlow, SignalId::PumpFlow},
            {SignalId::ResidualPosition, SignalId::ResidualP1, SignalId::ResidualP2, SignalId::ResidualPs},
        };
        QCOMPARE(expected.size(), std::size_t{ui::ChartsPanel::kChartCount});
        experiment::Sample s;
        s.x_m = 0.125;
        s.xd_m = 0.1;
        s.p1_Pa = 3e6;
        s.pumpFlow_m3_s = 1e-4;
        s.rx_m = 5e-5;
        s.rps_Pa = -1e6;
        for (int c = 0; c < ui::ChartsPanel::kChartCount; ++c) {
            const auto channels = charts->channels(c);
            QCOMPARE(static_cast<std::size_t>(channels.size()), expected[static_cast<std::size_t>(c)].size());
            for (qsizetype i = 0; i < channels.size(); ++i) {
                const ui::Channel& ch = channels[i];
                QCOMPARE(ch.signal, expected[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)]);
                if (c == ui::ChartsPanel::kResidual) {
                    // Each in its own unit; the chart draws it over its threshold.
                    QCOMPARE(ch.unit, ch.signal == SignalId::ResidualPosition ? QString("mm") : QString("bar"));
                } else {
                    QCOMPARE(ch.unit, ui::ChartsPanel::unitOf(c));
                }
                const auto& d = experiment::signal(ch.signal);
                QCOMPARE(ch.get(s), d.get(s) * ui::displayUnit(d.unit).scale);
            }
        }
        QCOMPARE(charts->channels(ui::ChartsPanel::kResidual)[3].get(s), -10.0);  // r_ps in bar
        QCOMPARE(charts->channels(ui::ChartsPanel::kResidual)[0].get(s), 0.05);  // r_x in mm
        QCOMPARE(charts->channels(ui::ChartsPanel::kPosition)[2].get(s), 124.95);  // x - r_x in mm
        QCOMPARE(charts->channels(ui::ChartsPanel::kError)[0].get(s), 25.0);  // (x - x_d) in mm
        QCOMPARE(charts->channels(ui::ChartsPanel::kPressure)[0].get(s), 30.0);  // bar
        QCOMPARE(charts->channels(ui::ChartsPanel::kFlow)[0].get(s), 6.0);       // L/min
        QCOMPARE(charts->channels(ui::ChartsPanel::kError, true).size(), qsizetype{1});  // overlay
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
        for (int i = 0; i < 10; ++i) QVERIFY(loadSweepRun(w, 0.6 + 0.02 * i, false));
        QCOMPARE(w.runs().size(), std::size_t{10});
        QVERIFY(w.runs().find(first) == nullptr && w.runs().find(second) == nullptr);
        QCOMPARE(t->rowCount(), 30);
        QVERIFY(w.findChild<QLabel*>("overlayLabel")->text().isEmpty() ||
                !w.findChild<QLabel*>("overlayLabel")->isVisible());
    }
};

QTEST_MAIN(TestRuns)
#include "tst_runs.moc"
