// Run > Calibrate… end to end (issue 11, GUI part): a short simulated recording whose plant has
// its bulk modulus 25 % above the window's model; the dialog fits it on its worker thread
// (one fit cancelled while the GUI keeps running, one to the end), shows the result and the
// overlay, and Apply puts the value into the window's parameters, its event log and the saved
// setup. Destroying the window in the middle of a fit stops and joins the worker.
// Offscreen, a fresh window and a temporary settings file per test.
#include <QAction>
#include <QDesktopServices>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QHeaderView>
#include <QImage>
#include <QTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSet>
#include <QSignalSpy>
#include <QStyleOptionViewItem>
#include <QTableWidget>
#include <QTimer>
#include <QUrl>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>

#include "CalibrateDialog.h"
#include "CalibrateFormat.h"
#include "Translations.h"
#include "WindowFixture.h"
#include "experiment/Experiment.h"
#include "experiment/ExperimentRunner.h"
#include "io/Recorder.h"
#include "io/Recording.h"
#include "session/SetupFile.h"

using namespace ehss;
using ui::CalibrateDialog;
using ui::MainWindow;

namespace {
constexpr double kNominalBeta_Pa = 1e9;  // the window's model (the parameter's default)
constexpr double kTrueBeta_Pa = 1.25e9;  // the "rig" that made the recording

// A 3 s harmonic run of the load-sensing lane on a plant whose bulk modulus is kTrueBeta_Pa,
// recorded as the rig's recorder would (io::Recorder, 1 kHz); everything else as the window's
// default setup (the harmonic experiment's settings on the default parameters).
QString recordTruth(const QString& path) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = 3.0;
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    cfg.params.set("plant.bulk_modulus", kTrueBeta_Pa);
    cfg.supplies = {model::SupplyKind::LoadSensing};
    const io::RecordingInfo info = io::recordingInfo(cfg, cfg.params, "reference");
    io::Recorder rec(path.toStdString(), info);
    const auto res = experiment::runSimulation(cfg, sim::IntegratorConfig{}, {&rec});
    rec.close();
    return res.ok && rec.rowsWritten() == 3000 ? path : QString();
}

// recordTruth's run as a rig recording with a trip (rows 1.0 to 1.3 s flagged tripped), 50
// ticks without rows after 2 s and a hold (2.5 to 2.6 s); what the rows hold does not matter
// here: the dialog reads the flags and the times.
QString recordWithTrip(const QString& path) {
    const QString truth = recordTruth(path + ".truth.csv");
    if (truth.isEmpty()) return {};
    std::vector<experiment::Sample> lane;
    auto in = [](double t, double t0, double t1) { return t >= t0 - 1e-9 && t < t1 - 1e-9; };
    const auto r = io::readRecordingSamples(truth.toStdString(), [&](std::span<const experiment::Sample> row) {
        experiment::Sample s = row[0];
        if (in(s.t_s, 2.0, 2.05)) return;
        if (in(s.t_s, 1.0, 1.3)) s.flags |= experiment::kSampleTripped;
        if (in(s.t_s, 2.5, 2.6)) s.flags |= experiment::kSampleHold;
        lane.push_back(s);
    });
    const std::vector<std::span<const experiment::Sample>> lanes{lane};
    io::writeRecording(path.toStdString(), r.info, lanes);
    QFile::remove(truth);
    return path;
}

// Receives the URLs QDesktopServices would hand to the file manager.
class UrlCatcher : public QObject {
    Q_OBJECT
public:
    QList<QUrl> urls;
public slots:
    void open(const QUrl& url) { urls << url; }
};

// Digits in a number as shown (the significant ones and leading zeros).
int digitCount(const QString& text) {
    int n = 0;
    for (QChar c : text) n += c.isDigit() ? 1 : 0;
    return n;
}

// The width the widest cell of column c asks for (its delegate's size hint).
int contentWidth(const QTableWidget& t, int c) {
    QStyleOptionViewItem opt;
    opt.initFrom(&t);
    int w = 0;
    for (int r = 0; r < t.rowCount(); ++r) w = std::max(w, t.itemDelegate()->sizeHint(opt, t.model()->index(r, c)).width());
    return w;
}

CalibrateDialog* openDialog(MainWindow& w) {
    auto* act = w.findChild<QAction*>("actionCalibrate");
    if (!act || !act->isEnabled()) return nullptr;
    act->trigger();
    return w.calibrateDialog();
}

// Distinct colours in a grab: a blank (or unpainted) dialog has a handful.
int colourCount(const QImage& img) {
    QSet<QRgb> seen;
    for (int y = 0; y < img.height(); y += 3) {
        for (int x = 0; x < img.width(); x += 3) seen.insert(img.pixel(x, y));
    }
    return static_cast<int>(seen.size());
}
}  // namespace

class TestCalibrate : public uitest::WindowFixture {
    Q_OBJECT
private slots:
    void fitCancelFitAgainAndApply() {
        MainWindow& w = window();
        QCOMPARE(w.parameters().get("plant.bulk_modulus"), kNominalBeta_Pa);
        const QString rec = recordTruth(tmp("truth.csv"));
        QVERIFY(!rec.isEmpty());

        CalibrateDialog* d = openDialog(w);
        QVERIFY(d);
        QCOMPARE(d->objectName(), QString("calibrateDialog"));
        QVERIFY(d->isVisible());
        // Usable at 1024x700: the content fits without scrolling, every button on screen.
        d->resize(1024, 700);
        QTest::qWait(20);
        auto* scroll = d->findChild<QScrollArea*>("calibrateScroll");
        QVERIFY(scroll);
        QVERIFY(!scroll->horizontalScrollBar()->isVisible());
        QVERIFY(!scroll->verticalScrollBar()->isVisible());
        for (const char* name : {"calibrateStart", "calibrateCancel", "calibrateApply", "calibrateClose"}) {
            auto* b = d->findChild<QPushButton*>(name);
            QVERIFY2(b && b->isVisible(), name);
            QVERIFY2(d->rect().contains(QRect(b->mapTo(d, QPoint(0, 0)), b->size())), name);
        }

        auto* start = d->findChild<QPushButton*>("calibrateStart");
        auto* cancel = d->findChild<QPushButton*>("calibrateCancel");
        auto* apply = d->findChild<QPushButton*>("calibrateApply");
        auto* progress = d->findChild<QProgressBar*>("calibrateProgress");
        auto* params = d->findChild<QTableWidget*>("calibrateParameters");
        auto* results = d->findChild<QTableWidget*>("calibrateResults");
        QVERIFY(start && cancel && apply && progress && params && results);
        QVERIFY(!apply->isEnabled());  // no result yet
        QVERIFY(!cancel->isEnabled());

        // Nothing to fit yet, then the recordings: a wrong suffix and a missing file refused.
        QVERIFY(!d->start());
        QVERIFY(!d->addRecording(tmp("notes.txt")));
        QVERIFY(!d->addRecording(tmp("missing.csv")));
        QVERIFY(d->addRecording(rec));
        QVERIFY(!d->addRecording(rec));  // once
        QCOMPARE(d->recordings(), QStringList{QFileInfo(rec).absoluteFilePath()});
        QVERIFY(!d->start());  // no parameter ticked

        // The typical keys come first with the engine's default bounds (nominal / 3 .. x 3),
        // with their labels, the bulk modulus in GPa (not "10000 bar"), four digits.
        QCOMPARE(params->item(0, 1)->text(), QString("Bulk modulus"));
        QVERIFY(params->item(0, 1)->toolTip().contains("plant.bulk_modulus"));
        QCOMPARE(params->item(0, 2)->text(), QString("GPa"));
        QCOMPARE(params->item(0, 3)->text(), QString("1"));
        const auto bounds = calibrate::parseFitParameter("plant.bulk_modulus", w.parameters());
        QCOMPARE(params->item(0, 4)->text(), QString("0.3333"));
        QCOMPARE(params->item(0, 5)->text(), QString("3"));
        QCOMPARE(bounds.hi, 3e9);
        // Bounds are validated: low above high is refused and marked.
        QVERIFY(d->setParameterChecked("plant.bulk_modulus", true));
        QVERIFY(!d->setBounds("plant.bulk_modulus", "2", "0.5"));
        QVERIFY(!params->item(0, 4)->toolTip().isEmpty());
        QVERIFY(!d->start());
        QVERIFY(d->setBounds("plant.bulk_modulus", "0.5", "2"));  // GPa
        QVERIFY(params->item(0, 4)->toolTip().isEmpty());
        // A parameter from the full list gets a row of its own; unticked, it is not fitted.
        QVERIFY(d->setParameterChecked("plant.mass", true));
        QVERIFY(d->setParameterChecked("plant.mass", false));
        QCOMPARE(d->checkedParameters(), std::vector<std::string>{"plant.bulk_modulus"});

        // 1) Global over four parameters (about 2100 evaluations, far more than the test
        // waits for): cancelled once it is under way. The GUI thread keeps its event loop
        // running meanwhile: a 10 ms timer keeps firing.
        const std::vector<std::string> more{"valve.flow_gain", "plant.coulomb_friction", "plant.viscous_damping"};
        for (const auto& k : more) QVERIFY(d->setParameterChecked(k, true));
        d->setMethod(calibrate::FitMethod::Global);
        start->click();
        QVERIFY(d->isRunning());
        QVERIFY(!start->isEnabled());
        QVERIFY(cancel->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(progress->value() >= 3, 60000);
        int ticks = 0;
        QTimer beat;
        connect(&beat, &QTimer::timeout, [&] { ++ticks; });
        beat.start(10);
        QElapsedTimer clock;
        clock.start();
        QTest::qWait(500);
        // A blocked GUI thread would deliver none until the fit ended; 10 of ~50 leaves room
        // for a loaded CI machine (the fit uses every core).
        QVERIFY2(ticks >= 10, qPrintable(QString("%1 timer ticks in %2 ms").arg(ticks).arg(clock.elapsed())));
        QVERIFY(d->isRunning());
        QVERIFY(d->costPointCount() > 0);  // the live cost curve
        cancel->click();
        QTRY_VERIFY_WITH_TIMEOUT(!d->isRunning(), 30000);
        QVERIFY(d->result().has_value());
        QVERIFY(d->result()->interrupted);
        QVERIFY2(d->statusText().contains("cancelled"), qPrintable(d->statusText()));
        QVERIFY(apply->isEnabled());  // the best point so far may be applied
        QVERIFY(start->isEnabled());
        // A stopped fit assessed no interval: shown as such, not flagged as the data's verdict.
        QCOMPARE(results->rowCount(), 4);
        for (int row = 0; row < 4; ++row) {
            QVERIFY2(results->item(row, 5)->text().startsWith("not assessed"), qPrintable(results->item(row, 5)->text()));
            QCOMPARE(results->item(row, 4)->text(), QString("not determined"));
            QCOMPARE(results->item(row, 0)->background().style(), Qt::NoBrush);
        }

        // 2) Local, to the end: the bulk modulus, and vspc.alpha, which only the controller
        // reads (the fit replays the recorded commands): the data cannot determine it.
        for (const auto& k : more) QVERIFY(d->setParameterChecked(k, false));
        QVERIFY(d->setParameterChecked("vspc.alpha", true));
        const double alpha0 = w.parameters().get("vspc.alpha");
        d->setMethod(calibrate::FitMethod::Local);
        QSignalSpy finished(d, &CalibrateDialog::fitFinished);
        QVERIFY(d->start());
        QVERIFY(!apply->isEnabled());  // the cancelled result is gone
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 240000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QVERIFY(d->result().has_value());
        const calibrate::FitResult& r = *d->result();
        QVERIFY(!r.interrupted);
        QCOMPARE(r.parameters.size(), std::size_t{2});
        QCOMPARE(r.parameters[0].key, std::string("plant.bulk_modulus"));
        QCOMPARE(r.parameters[1].key, std::string("vspc.alpha"));
        const double fitted = r.parameters[0].value;
        // The same model made the recording: the fit lands close to the truth; a third of the
        // 25 % start error is a loose bound that still fails a fit that did not move.
        QVERIFY2(std::abs(fitted - kTrueBeta_Pa) < std::abs(kNominalBeta_Pa - kTrueBeta_Pa) / 3.0,
                 qPrintable(QString("fitted %1 Pa, truth %2 Pa").arg(fitted).arg(kTrueBeta_Pa)));
        QVERIFY(r.costAfter < r.costBefore);
        QCOMPARE(results->rowCount(), 2);
        QCOMPARE(results->item(0, 0)->text(), QString("Bulk modulus"));
        QVERIFY2(results->item(0, 5)->text().startsWith("yes"), qPrintable(results->item(0, 5)->text()));
        QCOMPARE(results->item(0, 5)->background().style(), Qt::NoBrush);
        // The flat one: flagged in words and colour, the whole row.
        QCOMPARE(results->item(1, 0)->text(), QString("VSPC valve opening α"));
        QVERIFY2(results->item(1, 5)->text().startsWith("NO"), qPrintable(results->item(1, 5)->text()));
        for (int c = 0; c < results->columnCount(); ++c) {
            QCOMPARE(results->item(1, c)->background().color(), QColor(0xf8, 0xd7, 0xda));
        }
        QVERIFY(results->item(1, 5)->font().bold());
        QCOMPARE(results->item(0, 1)->text(), QString("GPa"));
        QCOMPARE(results->item(0, 2)->text(), QString("1"));
        QCOMPARE(results->item(0, 3)->text(), ui::formatNumber(fitted * 1e-9));
        QVERIFY(digitCount(results->item(0, 3)->text()) <= 5);
        QVERIFY(!results->item(0, 4)->text().isEmpty());
        QVERIFY(!results->item(0, 5)->text().isEmpty());
        QCOMPARE(progress->value(), progress->maximum());
        // The overlay: measured, before and after, decimated (3000 rows -> at most 2000).
        for (auto s : {calibrate::FitSignal::Position, calibrate::FitSignal::P1}) {
            d->setOverlaySignal(s);
            for (int n : d->overlayPointCounts()) {
                QVERIFY(n > 100);
                QVERIFY(n <= CalibrateDialog::kMaxPlotPoints);
            }
        }

        // A look at it: results, cost curve and overlay drawn, nothing blank.
        const QString dir = qEnvironmentVariable("EHSS_SCREENSHOT_DIR");
        const QString shot = dir.isEmpty() ? QStringLiteral("/tmp/ehss-calibrate.png") : QDir(dir).filePath("ehss-calibrate.png");
        QTest::qWait(50);
        const QImage img = d->grab().toImage();
        QCOMPARE(img.size(), d->size() * img.devicePixelRatio());
        QVERIFY(colourCount(img) > 50);
        QVERIFY(img.save(shot));

        // Apply: the window's parameters, the event log, the saved setup.
        QVERIFY(apply->isEnabled());
        apply->click();
        QCOMPARE(w.parameters().get("plant.bulk_modulus"), fitted);
        QCOMPARE(w.parameters().get("vspc.alpha"), alpha0);  // not identifiable: kept
        QVERIFY2(d->statusText().contains("kept (not identifiable): VSPC valve opening α"), qPrintable(d->statusText()));
        QVERIFY(!apply->isEnabled());  // applied once
        const QStringList log = w.eventLogLines();
        bool named = false;
        for (const QString& l : log) {
            named = named || (l.contains("calibrate") && l.contains("plant.bulk_modulus") && l.contains("10000 ->"));
        }
        QVERIFY2(named, qPrintable(log.join('\n')));
        QVERIFY(w.saveSetupFile(tmp("setup.json")));
        QCOMPARE(session::loadSetup(tmp("setup.json").toStdString()).params.get("plant.bulk_modulus"), fitted);
    }

    // File > Open recordings folder creates the folder and opens it; Calibrate's Add… starts
    // there; the list shows each recording's duration, supply and trips; the fit warns of the
    // trip (its rows left out); at the default 1000x680 every row and column of the results
    // shows, in labels, units and four digits; Save fitted values writes a parameter file
    // that File > Load parameters reads.
    void recordingsTripsWarningsLayoutAndSave() {
        MainWindow& w = window();
        const QString folder = tmp("recordings");
        settings().setValue("recordings/folder", folder);
        QVERIFY(!QFileInfo::exists(folder));
        UrlCatcher catcher;
        QDesktopServices::setUrlHandler(QStringLiteral("file"), &catcher, "open");
        auto* openFolder = w.findChild<QAction*>("actionOpenRecordingsFolder");
        QVERIFY(openFolder);
        openFolder->trigger();
        QDesktopServices::unsetUrlHandler(QStringLiteral("file"));
        QCOMPARE(catcher.urls, QList<QUrl>{QUrl::fromLocalFile(folder)});
        QVERIFY(QFileInfo(folder).isDir());

        const QString tripped = recordWithTrip(QDir(folder).filePath("rig-run-tripped.csv"));
        const QString clean = recordTruth(tmp("truth.csv"));
        QVERIFY(!tripped.isEmpty() && !clean.isEmpty());
        CalibrateDialog* d = openDialog(w);
        QVERIFY(d);
        QCOMPARE(d->size(), QSize(1000, 680));
        // Add… opens in the recordings folder; the file chosen there is added.
        d->findChild<QPushButton*>("calibrateAddFile")->click();
        QFileDialog* files = nullptr;
        QTRY_VERIFY((files = w.findChild<QFileDialog*>("fileDialog-calibrate")) != nullptr);
        QCOMPARE(files->directory().absolutePath(), QDir(folder).absolutePath());
        files->selectFile(tripped);
        static_cast<QDialog*>(files)->accept();  // QFileDialog's own accept() is protected
        QCOMPARE(d->recordings(), QStringList{QFileInfo(tripped).absoluteFilePath()});
        QVERIFY(d->addRecording(clean));
        QVERIFY(!d->addRecording(tmp("settings.ini")));  // not a recording

        auto* list = d->findChild<QTableWidget*>("calibrateRecordings");
        QVERIFY(list);
        QCOMPARE(list->rowCount(), 2);
        QStringList headers;
        for (int c = 0; c < list->columnCount(); ++c) headers << list->horizontalHeaderItem(c)->text();
        QCOMPARE(headers, (QStringList{"File", "Duration", "Supply", "Trips, holds"}));
        QCOMPARE(list->item(0, 0)->text(), QString("rig-run-tripped.csv"));
        QCOMPARE(list->item(0, 1)->text(), QString("3 s"));
        QCOMPARE(list->item(0, 2)->text(), QString("Load sensing"));
        QCOMPARE(list->item(0, 3)->text(), QString("trip at 1 s, gaps, hold"));
        QVERIFY2(list->item(0, 3)->toolTip().startsWith("Tripped (left out of the fit):\n  at t = 1 s for 300 ms (300 rows)\n"
                                                        "Ticks without rows"),
                 qPrintable(list->item(0, 3)->toolTip()));
        QCOMPARE(list->item(1, 3)->text(), QString("none"));
        for (int c = 0; c < list->columnCount(); ++c) {  // every column in view, none cut
            QVERIFY2(list->columnViewportPosition(c) + list->columnWidth(c) <= list->viewport()->width(), qPrintable(headers[c]));
            QVERIFY2(list->columnWidth(c) >= contentWidth(*list, c), qPrintable(headers[c]));
        }

        // The seven typical parameters, a short local fit (stopped by the evaluation limit, so
        // assessed): every row and column of its results at 1000x680.
        for (const char* key : {"plant.bulk_modulus", "valve.flow_gain", "plant.coulomb_friction", "plant.viscous_damping",
                                "plant.leakage_internal", "plant.load_force", "supply.tau_pump"}) {
            QVERIFY(d->setParameterChecked(key, true));
        }
        d->setMethod(calibrate::FitMethod::Local);
        d->setMaxEvaluations(16);
        QSignalSpy finished(d, &CalibrateDialog::fitFinished);
        QVERIFY(d->start());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 240000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        const calibrate::FitResult r = *d->result();
        QVERIFY(!r.interrupted);
        QCOMPARE(r.parameters.size(), std::size_t{7});

        // The warning: the file, the span, what the fit did with it.
        auto* warnings = d->findChild<QTextEdit*>("calibrateWarnings");
        QVERIFY(warnings && warnings->isVisible());
        QVERIFY2(d->warningText().contains("rig-run-tripped.csv: tripped at t = 1 s for 0.3 s (300 rows): those rows are "
                                           "left out of the fit"),
                 qPrintable(d->warningText()));
        QVERIFY2(d->warningText().contains("rig-run-tripped.csv: no rows after t = 1.999 s for 0.05 s (50 ticks missing)"),
                 qPrintable(d->warningText()));
        QVERIFY2(d->warningText().contains("rig-run-tripped.csv: paused (hold) at t = 2.5 s for 0.1 s (100 rows): kept"),
                 qPrintable(d->warningText()));
        QVERIFY(!d->warningText().contains("truth.csv"));
        QVERIFY2(d->statusText().contains("3 warning"), qPrintable(d->statusText()));

        QTest::qWait(50);
        const QString dir = qEnvironmentVariable("EHSS_SCREENSHOT_DIR");
        d->grab().save(dir.isEmpty() ? QStringLiteral("/tmp/ehss-calibrate-results.png")
                                     : QDir(dir).filePath("ehss-calibrate-results.png"));
        auto* scroll = d->findChild<QScrollArea*>("calibrateScroll");
        QVERIFY(!scroll->horizontalScrollBar()->isVisible());
        QVERIFY(!scroll->verticalScrollBar()->isVisible());
        auto* results = d->findChild<QTableWidget*>("calibrateResults");
        QCOMPARE(results->rowCount(), 7);
        QVERIFY(!results->horizontalScrollBar()->isVisible());
        QVERIFY(!results->verticalScrollBar()->isVisible());
        const QFontMetrics fm = results->horizontalHeader()->fontMetrics();
        for (int c = 0; c < results->columnCount(); ++c) {
            const QString h = results->horizontalHeaderItem(c)->text();
            QVERIFY2(results->columnViewportPosition(c) + results->columnWidth(c) <= results->viewport()->width(), qPrintable(h));
            QVERIFY2(results->columnWidth(c) >= contentWidth(*results, c), qPrintable(h));  // no cell cut
            QVERIFY2(results->columnWidth(c) >= fm.horizontalAdvance(h) + 8, qPrintable(h));     // nor its header
        }
        for (int row = 0; row < results->rowCount(); ++row) {
            QVERIFY2(results->rowViewportPosition(row) + results->rowHeight(row) <= results->viewport()->height(),
                     qPrintable(results->item(row, 0)->text()));
            // Labels, not keys; values in four significant digits.
            QVERIFY(!results->item(row, 0)->text().contains('.'));
            for (int c : {2, 3}) {
                const QString v = results->item(row, c)->text();
                QVERIFY2(digitCount(v) <= 5 && !v.contains('e'), qPrintable(v));
            }
        }
        QCOMPARE(results->item(0, 0)->text(), QString("Bulk modulus"));
        QCOMPARE(results->item(0, 1)->text(), QString("GPa"));
        QCOMPARE(results->item(1, 1)->text(), QString("mm²/V"));
        QCOMPARE(results->item(4, 1)->text(), QString("L/(min·bar)"));

        // Save fitted values… (the file dialog's way): the values Apply would set.
        auto* save = d->findChild<QPushButton*>("calibrateSave");
        QVERIFY(save && save->isEnabled());
        save->click();
        QFileDialog* saveDialog = nullptr;
        QTRY_VERIFY((saveDialog = w.findChild<QFileDialog*>("fileDialog-parameters")) != nullptr);
        saveDialog->selectFile(tmp("fitted.json"));
        static_cast<QDialog*>(saveDialog)->accept();
        QTRY_VERIFY(QFileInfo::exists(tmp("fitted.json")));
        QVERIFY2(d->statusText().contains("fitted.json"), qPrintable(d->statusText()));
        std::size_t identifiable = 0;
        for (const auto& p : r.parameters) identifiable += p.identifiable ? 1 : 0;
        QFile written(tmp("fitted.json"));
        QVERIFY(written.open(QIODevice::ReadOnly));
        QCOMPARE(nlohmann::json::parse(written.readAll().toStdString()).size(), identifiable);
        // With the non-identifiable too: every fitted value, read back by File > Load parameters.
        d->setApplyNonIdentifiable(true);
        QVERIFY(d->saveFittedValues(tmp("all.json")));
        QVERIFY(w.loadParameterFile(tmp("all.json")));
        for (const auto& p : r.parameters) QCOMPARE(w.parameters().get(p.key), p.value);
        QVERIFY(!d->saveFittedValues(tmp("no-such-dir/x.json")));
        QVERIFY2(d->statusText().startsWith("Not saved"), qPrintable(d->statusText()));
    }

    // File > Load parameters: a fit's --out file applied as edits; a bad file changes nothing.
    void loadParameterFileAppliesItsValues() {
        MainWindow& w = fresh();
        std::ofstream(tmp("fitted.json").toStdString()) << R"({"plant.bulk_modulus": 1.2e9, "valve.flow_gain": 7e-7})";
        QVERIFY(w.loadParameterFile(tmp("fitted.json")));
        QCOMPARE(w.parameters().get("plant.bulk_modulus"), 1.2e9);
        QCOMPARE(w.parameters().get("valve.flow_gain"), 7e-7);
        QVERIFY(w.eventLogLines().join("\n").contains("fitted.json"));
        std::ofstream(tmp("bad.json").toStdString()) << R"({"plant.bulk_modulus": 5})";
        QVERIFY(!w.loadParameterFile(tmp("bad.json")));
        QTRY_VERIFY(w.findChild<QMessageBox*>("errorDialog") != nullptr);
        QVERIFY(w.lastError().contains("plant.bulk_modulus"));
        closeDialogs(w, "errorDialog");
        QCOMPARE(w.parameters().get("plant.bulk_modulus"), 1.2e9);
    }

    // German texts are longer: the dialog still fits 1024x700 without scrolling.
    void germanFitsAt1024x700() {
        ui::Translations de;
        QVERIFY(de.install("de"));
        MainWindow& w = fresh();
        CalibrateDialog* d = openDialog(w);
        QVERIFY(d);
        QCOMPARE(d->windowTitle(), QString("Modell an Aufzeichnungen kalibrieren"));
        d->resize(1024, 700);
        QTest::qWait(20);
        auto* scroll = d->findChild<QScrollArea*>("calibrateScroll");
        QVERIFY(!scroll->horizontalScrollBar()->isVisible());
        QVERIFY(!scroll->verticalScrollBar()->isVisible());
        for (const char* name : {"calibrateStart", "calibrateCancel", "calibrateApply", "calibrateClose"}) {
            auto* b = d->findChild<QPushButton*>(name);
            QVERIFY2(b->isVisible() && d->rect().contains(QRect(b->mapTo(d, QPoint(0, 0)), b->size())), name);
            QVERIFY2(b->width() >= b->sizeHint().width(), name);  // the German label not cut
        }
        const QString dir = qEnvironmentVariable("EHSS_SCREENSHOT_DIR");
        d->grab().save(dir.isEmpty() ? QStringLiteral("/tmp/ehss-calibrate-de.png") : QDir(dir).filePath("ehss-calibrate-de.png"));
    }

    // The shown run as a recording, and the window destroyed in the middle of a fit.
    void shownRunAndDestroyWhileFitting() {
        MainWindow& w = window();
        CalibrateDialog* d = openDialog(w);
        QVERIFY(d);
        QVERIFY(!d->addShownRun());  // no run yet
        const QString shortExp = tmp("short.json");
        std::ofstream(shortExp.toStdString())
            << R"({"id": "short", "duration_s": 1.5, "reference": {"type": "steps", "start_m": 0.05, "moves": [[0.2, 0.5, 0.1]]}})";
        QVERIFY(w.selectExperiment(shortExp));
        auto* addRun = d->findChild<QPushButton*>("calibrateAddRun");
        QVERIFY(!addRun->isEnabled());
        QVERIFY(runToEnd(w));
        QTRY_VERIFY(addRun->isEnabled());
        addRun->click();
        QCOMPARE(d->recordings().size(), 1);
        QVERIFY(QFileInfo::exists(d->recordings().front()));
        QVERIFY(!d->addShownRun());  // once
        QVERIFY(d->setParameterChecked("valve.flow_gain", true));
        d->setMethod(calibrate::FitMethod::Global);
        QVERIFY(d->start());
        auto* progress = d->findChild<QProgressBar*>("calibrateProgress");
        QTRY_VERIFY_WITH_TIMEOUT(progress->value() >= 1, 60000);
        QVERIFY(d->isRunning());
        // The next window replaces this one: the dialog goes with it, its worker stopped and
        // joined within about one evaluation (no crash, no thread left behind).
        QElapsedTimer t;
        t.start();
        window().setDiscardOnClose(true);
        fresh();
        QVERIFY2(t.elapsed() < 20000, qPrintable(QString("%1 ms").arg(t.elapsed())));
        QVERIFY(window().calibrateDialog() == nullptr);
    }
};

QTEST_MAIN(TestCalibrate)
#include "tst_calibrate.moc"
