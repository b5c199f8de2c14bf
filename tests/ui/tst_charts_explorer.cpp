// The alpha explorer under the offscreen platform: the Pareto front (non-dominated in energy
// and mean tracking error, per supply) from made-up points and drawn as a staircase from a
// real short sweep; hovering a point reads out its alpha, experiment, controller, plant
// profile, energy and errors; a click marks the loaded run and a Shift+click the overlay, in
// the legend and above the plots; every trace has a style of its own; round tick labels.
// The verdict of a finished sweep: on harmonic (reference plant) alpha has no tracking cost,
// the panel says so, offers alpha-study and keeps the 0.0483 - 0.0488 mm cluster a cluster on
// a round axis of at least 0.02 mm; on alpha-study it marks each supply's knee and offers
// nothing; a change of experiment in the main window clears the sweep, and the offer selects
// alpha-study there and sweeps it.
// EHSS_SHOT_DIR=<dir> saves the grabbed explorer there.
#include <QCheckBox>
#include <QDir>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <set>
#include <tuple>

#include "AlphaExplorer.h"
#include "MainWindow.h"
#include "experiment/Experiment.h"
#include "plot/Plot.h"
#include "plot/NiceTicks.h"
#include "tst_charts_ticks.h"

using namespace ehss;
using ui::AlphaExplorer;

namespace {

// Points with (alpha, vspc error mm, vspc energy kJ); the load-sensing lane the same, halved.
std::vector<ui::SweepPoint> made(const QList<QList<double>>& rows) {
    std::vector<ui::SweepPoint> v;
    for (const auto& r : rows) {
        ui::SweepPoint p;
        p.alpha = r[0];
        p.lanes.push_back({1, r[2] * 1e3, r[1] * 1e-3, 2 * r[1] * 1e-3, 1e5});
        p.lanes.push_back({2, r[2] * 0.5e3, r[1] * 1e-3, 2 * r[1] * 1e-3, 1e5});
        p.ok = r.size() < 4 || r[3] != 0.0;
        v.push_back(p);
    }
    return v;
}

// The same by brute force: not beaten in both by any other point (ties in both keep the first).
std::vector<int> bruteFront(const std::vector<ui::SweepPoint>& pts, int supply) {
    std::vector<std::tuple<double, double, int>> f;
    auto lane = [&](int i) {
        for (const auto& l : pts[static_cast<std::size_t>(i)].lanes) {
            if (l.supply == supply) return l;
        }
        return ui::SweepPoint::Lane{};
    };
    for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
        if (!pts[static_cast<std::size_t>(i)].ok) continue;
        bool beaten = false;
        for (int j = 0; j < static_cast<int>(pts.size()) && !beaten; ++j) {
            if (j == i || !pts[static_cast<std::size_t>(j)].ok) continue;
            const auto a = lane(i), b = lane(j);
            const bool noWorse = b.meanError_m <= a.meanError_m && b.energy_J <= a.energy_J;
            const bool better = b.meanError_m < a.meanError_m || b.energy_J < a.energy_J;
            beaten = noWorse && (better || j < i);
        }
        if (!beaten) f.emplace_back(lane(i).meanError_m, lane(i).energy_J, i);
    }
    std::sort(f.begin(), f.end());
    std::vector<int> out;
    for (const auto& t : f) out.push_back(std::get<2>(t));
    return out;
}

}  // namespace

class TestChartsExplorer : public QObject {
    Q_OBJECT
    std::unique_ptr<AlphaExplorer> ex_;

    // Sweeps 0.5 .. 0.8 on a 2 s harmonic run (a few seconds of simulation in all).
    void sweep(const char* id = "harmonic", double duration_s = 2.0, double to = 0.8) {
        ex_->setConfigProvider([id, duration_s] {
            experiment::RunnerConfig c;
            c.experiment = experiment::makeBuiltinExperiment(id);
            c.experiment.duration_s = duration_s;
            return c;
        });
        ex_->setRange(0.5, to, 0.1);
        QSignalSpy done(ex_.get(), &AlphaExplorer::sweepFinished);
        QVERIFY(ex_->startSweep());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
        QCOMPARE(ex_->points().size(), static_cast<std::size_t>(std::lround((to - 0.5) / 0.1)) + 1);
        QTest::qWait(30);  // chart layout
    }
    // At least four labelled ticks at round values on every axis of both plots.
    void checkRoundAxes() {
        for (ui::Plot* p : {ex_->errorPlot(), ex_->marginPlot()}) {
            for (Qt::Orientation o : {Qt::Horizontal, Qt::Vertical}) {
                const QStringList labels = p->tickLabels(o);
                QVERIFY2(niceStepOf(labels) > 0 && labels.size() >= 4,
                         qPrintable(QString("%1 %2: %3 over %4 .. %5")
                                        .arg(p->widget()->objectName(), o == Qt::Horizontal ? "x" : "y",
                                             labels.join(" | "))
                                        .arg(o == Qt::Horizontal ? p->xMin() : p->yMin())
                                        .arg(o == Qt::Horizontal ? p->xMax() : p->yMax())));
            }
        }
    }
    void hover(ui::Plot* p, QPoint at) {
        QMouseEvent move(QEvent::MouseMove, QPointF(at), p->mouseTarget()->mapToGlobal(QPointF(at)), Qt::NoButton,
                         Qt::NoButton, Qt::NoModifier);
        QApplication::sendEvent(p->mouseTarget(), &move);
    }

private slots:
    void init() {
        ex_ = std::make_unique<AlphaExplorer>();
        ex_->resize(520, 760);
        ex_->show();
        QVERIFY(QTest::qWaitForWindowExposed(ex_.get()));
    }
    void cleanup() { ex_.reset(); }

    void paretoFront_data() {
        QTest::addColumn<QList<QList<double>>>("rows");
        QTest::addColumn<QList<int>>("front");
        // (alpha, error mm, energy kJ[, ok])
        QTest::newRow("trade-off-all-on-front") << QList<QList<double>>{{0.5, 0.1, 9}, {0.6, 0.2, 7}, {0.7, 0.3, 5}}
                                                << QList<int>{0, 1, 2};
        QTest::newRow("one-dominated") << QList<QList<double>>{{0.5, 0.1, 9}, {0.6, 0.25, 8}, {0.7, 0.2, 6}}
                                       << QList<int>{0, 2};
        QTest::newRow("one-beats-all") << QList<QList<double>>{{0.5, 0.3, 9}, {0.6, 0.1, 2}, {0.7, 0.2, 6}}
                                       << QList<int>{1};
        QTest::newRow("same-error-lower-energy") << QList<QList<double>>{{0.5, 0.2, 9}, {0.6, 0.2, 4}, {0.7, 0.4, 3}}
                                                 << QList<int>{1, 2};
        QTest::newRow("failed-point-left-out") << QList<QList<double>>{{0.5, 0.1, 1, 0}, {0.6, 0.2, 7}, {0.7, 0.3, 5}}
                                               << QList<int>{1, 2};
        QTest::newRow("empty") << QList<QList<double>>{} << QList<int>{};
    }
    void paretoFront() {
        QFETCH(QList<QList<double>>, rows);
        QFETCH(QList<int>, front);
        const auto pts = made(rows);
        for (int supply : {1, 2}) {
            const std::vector<int> got = AlphaExplorer::paretoFront(pts, supply);
            QCOMPARE(QList<int>(got.begin(), got.end()), front);
            QCOMPARE(got, bruteFront(pts, supply));
        }
    }

    // A real sweep: the front of each supply is drawn as a staircase through exactly the
    // non-dominated points, as its own line trace.
    void sweepDrawsFrontHoverAndMarks() {
        sweep();
        ui::Plot* errorPlot = ex_->errorPlot();
        for (int supply : {1, 2}) {
            const auto front = AlphaExplorer::paretoFront(ex_->points(), supply);
            QCOMPARE(front, bruteFront(ex_->points(), supply));
            const int trace = supply == 1 ? AlphaExplorer::kVspcFront : AlphaExplorer::kLsFront;
            QVERIFY(!errorPlot->traceStyle(trace).scatter);
            QCOMPARE(errorPlot->pointCount(trace), static_cast<int>(2 * front.size() - 1));
        }

        // The axis holds the points (errors differ by 1 % of their size here: the axis is kept
        // at least 0.02 mm wide, so they stay a cluster rather than a fake trade-off).
        double lo = 1e300, hi = -1e300;
        for (const auto& p : ex_->points()) {
            for (const auto& l : p.lanes) {
                if (l.supply == 0) continue;
                lo = std::min(lo, l.meanError_m * 1e3);
                hi = std::max(hi, l.meanError_m * 1e3);
            }
        }
        QVERIFY(hi > lo);
        QVERIFY2(errorPlot->xMin() <= lo && errorPlot->xMax() >= hi && errorPlot->xMax() - errorPlot->xMin() >= 0.02 - 1e-12,
                 qPrintable(QString("%1 .. %2 for %3 .. %4").arg(errorPlot->xMin()).arg(errorPlot->xMax()).arg(lo).arg(hi)));

        // Hover the second load-sensing point: its read-out.
        const QPoint at = errorPlot->pointPosition(AlphaExplorer::kLsPoints, 1);
        hover(errorPlot, at);
        const QString text = errorPlot->cursorText();
        const auto& p1 = ex_->points()[1];
        for (const QString& must : {QString("alpha = %1").arg(p1.alpha), QString("Load sensing"),
                                    QString("%1 kJ").arg(p1.lanes[2].energy_J * 1e-3, 0, 'f', 3),
                                    QString("mean |e| %1 mm").arg(p1.lanes[2].meanError_m * 1e3, 0, 'f', 3),
                                    QString("max margin"), QString("experiment: "), QString("controller: absmc"),
                                    QString("plant: reference")}) {
            QVERIFY2(text.contains(must), qPrintable(text + "\nlacks: " + must));
        }
        QVERIFY(text.contains("experiment: harmonic"));
        // Off the points: no read-out, and no vertical time cursor on a scatter plot.
        hover(errorPlot, at + QPoint(40, 40));
        QTRY_VERIFY(errorPlot->cursorText().isEmpty() || !errorPlot->cursorText().contains("alpha"));

        // A click asks to load, Shift+click to load as the overlay; the window marks a point
        // once its run has loaded (here at once, as MainWindow::loadSweepRun does on success).
        QSignalSpy load(ex_.get(), &AlphaExplorer::loadRequested);
        connect(ex_.get(), &AlphaExplorer::loadRequested, ex_.get(),
                [this](double alpha, bool asOverlay) { ex_->markLoaded(alpha, asOverlay); });
        QTest::mouseClick(errorPlot->mouseTarget(), Qt::LeftButton, {}, errorPlot->pointPosition(0, 0));
        QCOMPARE(load.count(), 1);
        QCOMPARE(ex_->loadedAlpha(), std::optional<double>(ex_->points()[0].alpha));
        QTest::mouseClick(errorPlot->mouseTarget(), Qt::LeftButton, Qt::ShiftModifier,
                          errorPlot->pointPosition(AlphaExplorer::kLsPoints, 3));
        QCOMPARE(load.count(), 2);
        QCOMPARE(ex_->overlayAlpha(), std::optional<double>(ex_->points()[3].alpha));
        for (ui::Plot* p : {ex_->errorPlot(), ex_->marginPlot()}) {
            QCOMPARE(p->pointText(AlphaExplorer::kLoadedMark), QString("loaded 0.5"));
            QCOMPARE(p->pointText(AlphaExplorer::kOverlayMark), QString("overlay 0.8"));
            QCOMPARE(p->pointCount(AlphaExplorer::kLoadedMark), 2);  // both supplies' points ringed
            QCOMPARE(p->pointCount(AlphaExplorer::kOverlayMark), 2);
        }
        const QString above = ex_->findChild<QLabel*>("alphaLoaded")->text();
        QVERIFY2(above.contains("0.5") && above.contains("overlay: alpha = 0.8"), qPrintable(above));
        hover(errorPlot, errorPlot->pointPosition(AlphaExplorer::kVspcPoints, 0));
        QTRY_VERIFY(errorPlot->cursorText().contains("loaded in the charts"));

        const QString dir = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!dir.isEmpty()) ex_->grab().save(QDir(dir).filePath("alpha-explorer.png"));

        checkRoundAxes();
        // A new sweep clears the marks.
        sweep();
        QVERIFY(!ex_->loadedAlpha() && !ex_->overlayAlpha());
        QCOMPARE(ex_->errorPlot()->pointCount(AlphaExplorer::kLoadedMark), 0);
        QVERIFY(ex_->errorPlot()->pointText(AlphaExplorer::kLoadedMark).isEmpty());
    }

    // The verdict from the sweep's own numbers (made-up points): a spread below 0.01 mm or
    // below 10 % of the mean error is no cost; the knee is the point farthest from the chord.
    void trackingCostAndKnee_data() {
        QTest::addColumn<QList<QList<double>>>("rows");
        QTest::addColumn<bool>("cost");
        QTest::addColumn<int>("knee");
        // (alpha, error mm, energy kJ)
        QTest::newRow("harmonic-like: 1 % of 0.048 mm")
            << QList<QList<double>>{{0.5, 0.0483, 30}, {0.75, 0.0485, 26}, {1.0, 0.0488, 22}} << false << -2;
        QTest::newRow("20 % but below 0.01 mm")
            << QList<QList<double>>{{0.5, 0.020, 30}, {0.75, 0.022, 26}, {1.0, 0.024, 22}} << false << -2;
        QTest::newRow("0.05 mm but 5 % of 1 mm")
            << QList<QList<double>>{{0.5, 1.00, 30}, {0.75, 1.02, 26}, {1.0, 1.05, 22}} << false << -2;
        QTest::newRow("alpha-study-like knee at 0.9")
            << QList<QList<double>>{{0.6, 0.30, 30}, {0.7, 0.31, 26}, {0.8, 0.33, 23}, {0.9, 0.40, 21}, {1.0, 2.4, 20.5}}
            << true << 3;
        QTest::newRow("two points: a cost, no knee") << QList<QList<double>>{{0.5, 0.3, 30}, {1.0, 0.6, 20}} << true << -1;
        QTest::newRow("failed point left out")
            << QList<QList<double>>{{0.5, 0.0483, 30}, {0.75, 5.0, 26, 0}, {1.0, 0.0488, 22}} << false << -2;
    }
    void trackingCostAndKnee() {
        QFETCH(QList<QList<double>>, rows);
        QFETCH(bool, cost);
        QFETCH(int, knee);
        const auto pts = made(rows);
        for (int supply : {1, 2}) {
            const ui::TrackingCost c = AlphaExplorer::trackingCost(pts, supply);
            QCOMPARE(c.has, cost);
            if (knee != -2) QCOMPARE(AlphaExplorer::knee(pts, supply), knee);
        }
    }

    // Readable ranges: never narrower than the minimum span or a fifth of the values, never
    // below zero for values that are not, ends on round values.
    void readableRanges_data() {
        QTest::addColumn<double>("lo");
        QTest::addColumn<double>("hi");
        QTest::addColumn<double>("minSpan");
        QTest::addColumn<bool>("valueAxis");
        for (bool value : {false, true}) {
            const char* axis = value ? "y" : "x";
            QTest::addRow("%s harmonic errors", axis) << 0.0483 << 0.0488 << 0.02 << value;
            QTest::addRow("%s alpha-study errors", axis) << 1.08 << 8.76 << 0.02 << value;
            QTest::addRow("%s energies", axis) << 19.7 << 31.2 << 0.1 << value;
            QTest::addRow("%s one point", axis) << 0.05 << 0.05 << 0.02 << value;
            QTest::addRow("%s near zero", axis) << 0.001 << 0.004 << 0.02 << value;
            QTest::addRow("%s negative", axis) << -3.2 << 4.1 << 1.0 << value;
        }
    }
    void readableRanges() {
        QFETCH(double, lo);
        QFETCH(double, hi);
        QFETCH(double, minSpan);
        QFETCH(bool, valueAxis);
        double a = lo, b = hi;
        AlphaExplorer::readableRange(a, b, 0.15, minSpan, valueAxis ? Qt::Vertical : Qt::Horizontal);
        QVERIFY2(a <= lo && b >= hi, qPrintable(QString("%1 .. %2").arg(a).arg(b)));
        QVERIFY(b - a >= std::max(minSpan, 0.2 * hi) - 1e-12);
        QVERIFY(a >= 0.0 || lo < 0.0);
        // Both ends are ticks of a 1-2-5 step that cuts the range into three or four parts (y)
        // or four to ten (x: niceRange with five asked for).
        bool onTicks = false;
        for (int parts = 1; parts <= 10 && !onTicks; ++parts) {
            const double step = ui::niceStep(a, b, parts);
            const double n = std::round((b - a) / step);
            onTicks = std::abs(a / step - std::round(a / step)) < 1e-9 && std::abs(b / step - std::round(b / step)) < 1e-9 &&
                      std::abs((b - a) / step - n) < 1e-9 && (valueAxis ? n >= 3 && n <= 4 : n >= 4 && n <= 10);
        }
        QVERIFY2(onTicks, qPrintable(QString("%1 .. %2").arg(a).arg(b)));
    }

    // harmonic on the reference plant: alpha moves the error by 1 % (0.0483 - 0.0488 mm). The
    // panel says there is no tracking cost, offers alpha-study, marks no knee, and the error
    // axis stays at least 0.02 mm wide with round labels.
    void harmonicSweepSaysNoTrackingCost() {
        QVERIFY(ex_->costNote().isEmpty());
        sweep("harmonic", 2.0, 1.0);
        const QString note = ex_->costNote();
        QVERIFY2(note.contains("Alpha has no tracking cost on harmonic") && note.contains("alpha-study") &&
                     note.contains("alpha 0.5 - 1"),
                 qPrintable(note));
        QVERIFY(!note.contains("Knee"));
        for (int supply : {1, 2}) QVERIFY(!AlphaExplorer::trackingCost(ex_->points(), supply).has);
        QVERIFY(ex_->studyOffered());
        QCOMPARE(ex_->errorPlot()->pointCount(AlphaExplorer::kVspcKnee), 0);
        QCOMPARE(ex_->errorPlot()->pointCount(AlphaExplorer::kLsKnee), 0);
        QVERIFY(ex_->errorPlot()->xMax() - ex_->errorPlot()->xMin() >= 0.02 - 1e-12);
        checkRoundAxes();
        const QString dir = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!dir.isEmpty()) ex_->grab().save(QDir(dir).filePath("alpha-explorer-harmonic.png"));
        // The offer asks for alpha-study.
        QSignalSpy asked(ex_.get(), &AlphaExplorer::experimentRequested);
        auto* offer = ex_->findChild<QPushButton*>("alphaOfferStudy");
        QVERIFY(offer && offer->isVisible());
        QTest::mouseClick(offer, Qt::LeftButton);
        QCOMPARE(asked.count(), 1);
        QCOMPARE(asked.at(0).at(0).toString(), QString("alpha-study"));
    }

    // alpha-study on its non-ideal plant: alpha costs tracking; each supply's knee is marked
    // on the error plot with its alpha, the note names it, nothing is offered.
    void alphaStudySweepShowsTheKnee() {
        sweep("alpha-study", 5.0, 1.0);
        const QString note = ex_->costNote();
        QVERIFY2(note.contains("Alpha costs tracking on alpha-study") && note.contains("Knee"), qPrintable(note));
        QVERIFY(!note.contains("no tracking cost"));
        QVERIFY(!ex_->studyOffered());
        ui::Plot* p = ex_->errorPlot();
        int knees = 0;
        for (int supply : {1, 2}) {
            const int trace = supply == 1 ? AlphaExplorer::kVspcKnee : AlphaExplorer::kLsKnee;
            if (!AlphaExplorer::trackingCost(ex_->points(), supply).has) {
                QCOMPARE(p->pointCount(trace), 0);
                continue;
            }
            const int k = AlphaExplorer::knee(ex_->points(), supply);
            QVERIFY(k > 0 && k + 1 < static_cast<int>(ex_->points().size()));  // inside the range, not an end
            QCOMPARE(p->pointCount(trace), 1);
            const QString alpha = QString::number(ex_->points()[static_cast<std::size_t>(k)].alpha, 'g', 3);
            QCOMPARE(p->pointText(trace), QString("knee %1").arg(alpha));
            QVERIFY2(note.contains(QString("at alpha %1").arg(alpha)), qPrintable(note));
            ++knees;
        }
        QVERIFY(knees >= 1);
        checkRoundAxes();
        const QString dir = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!dir.isEmpty()) ex_->grab().save(QDir(dir).filePath("alpha-explorer-alpha-study.png"));
    }

    // Clearing (what the window does when the experiment changes) drops points, marks and the
    // verdict; a sweep still running is stopped and posts nothing afterwards.
    void clearSweepDropsEverything() {
        sweep();
        ex_->markLoaded(ex_->points()[0].alpha, false);
        QVERIFY(!ex_->costNote().isEmpty());
        ex_->clearSweep();
        QVERIFY(ex_->points().empty());
        QVERIFY(!ex_->loadedAlpha());
        QVERIFY(ex_->costNote().isEmpty() && !ex_->studyOffered());
        for (int t : {AlphaExplorer::kVspcPoints, AlphaExplorer::kLsPoints, AlphaExplorer::kLoadedMark,
                      AlphaExplorer::kVspcFront, AlphaExplorer::kVspcKnee}) {
            QCOMPARE(ex_->errorPlot()->pointCount(t), 0);
        }
        QVERIFY(ex_->message().contains("cleared"));
        QCOMPARE(ex_->errorPlot()->xMin(), 0.0);  // no axis range left over either
        QCOMPARE(ex_->errorPlot()->xMax(), 1.0);
        // While sweeping: stopped, and nothing of it arrives later.
        ex_->setRange(0.5, 1.0, 0.05);
        QVERIFY(ex_->startSweep());
        ex_->clearSweep();
        QVERIFY(!ex_->isRunning());
        QTest::qWait(300);
        QVERIFY(ex_->points().empty());
        QVERIFY(ex_->findChild<QPushButton*>("alphaRun")->isEnabled());
    }

    // In the main window: another experiment clears the explorer; the offer selects alpha-study
    // and sweeps it.
    void windowClearsOnExperimentChangeAndFollowsTheOffer() {
        ex_.reset();
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        auto w = std::make_unique<ui::MainWindow>(&settings);
        w->resize(1280, 800);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        AlphaExplorer* ex = w->explorer();
        ex->setRange(0.7, 1.0, 0.1);
        QSignalSpy done(ex, &AlphaExplorer::sweepFinished);
        QVERIFY(ex->startSweep());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
        QCOMPARE(ex->points().size(), std::size_t{4});
        QVERIFY2(ex->studyOffered(), qPrintable(ex->costNote()));
        QVERIFY(w->selectExperiment("multistep"));
        QVERIFY(ex->points().empty());
        QVERIFY(ex->costNote().isEmpty());
        QVERIFY(ex->errorPlot()->pointCount(AlphaExplorer::kVspcPoints) == 0);
        // Back on harmonic, sweep, and follow the offer.
        QVERIFY(w->selectExperiment("harmonic"));
        QVERIFY(ex->startSweep());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 120000);
        QVERIFY(ex->studyOffered());
        QTest::mouseClick(ex->findChild<QPushButton*>("alphaOfferStudy"), Qt::LeftButton);
        QCOMPARE(QString::fromStdString(w->experiment().id), QString("alpha-study"));
        QVERIFY(ex->isRunning());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 3, 180000);
        QVERIFY2(ex->costNote().contains("Alpha costs tracking on alpha-study"), qPrintable(ex->costNote()));
        w->setDiscardOnClose(true);
        w->close();
    }

    // No two traces of a plot look alike: markers differ in shape, colour or fill; lines in
    // colour or dash; none of the ring marks is a supply's marker.
    void everyTraceHasItsOwnStyle() {
        for (ui::Plot* p : {ex_->errorPlot(), ex_->marginPlot()}) {
            std::set<std::tuple<bool, int, QRgb, bool, int>> seen;
            for (int t = 0; t < p->traceCount(); ++t) {
                const ui::TraceStyle s = p->traceStyle(t);
                const auto key = s.scatter ? std::make_tuple(true, static_cast<int>(s.marker), s.color.rgba(), s.hollow, 0)
                                           : std::make_tuple(false, 0, s.color.rgba(), false, static_cast<int>(s.style));
                QVERIFY2(seen.insert(key).second, qPrintable(QString("trace %1 (%2) repeats a style").arg(t).arg(s.name)));
            }
            const ui::TraceStyle vspc = p->traceStyle(AlphaExplorer::kVspcPoints), ls = p->traceStyle(AlphaExplorer::kLsPoints);
            QVERIFY(vspc.marker != ls.marker);  // told apart without the colours too
        }
    }
};

QTEST_MAIN(TestChartsExplorer)
#include "tst_charts_explorer.moc"
