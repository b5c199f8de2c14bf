// The alpha explorer under the offscreen platform: the Pareto front (non-dominated in energy
// and mean tracking error, per supply) from made-up points and drawn as a staircase from a
// real short sweep; hovering a point reads out its alpha, experiment, controller, plant
// profile, energy and errors; a click marks the loaded run and a Shift+click the overlay, in
// the legend and above the plots; every trace has a style of its own; round tick labels.
// EHSS_SHOT_DIR=<dir> saves the grabbed explorer there.
#include <QCheckBox>
#include <QDir>
#include <QLabel>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QtTest>

#include <cmath>
#include <set>
#include <tuple>

#include "AlphaExplorer.h"
#include "experiment/Experiment.h"
#include "plot/Plot.h"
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
    void sweep() {
        ex_->setConfigProvider([] {
            experiment::RunnerConfig c;
            c.experiment = experiment::makeBuiltinExperiment("harmonic");
            c.experiment.duration_s = 2.0;
            return c;
        });
        ex_->setRange(0.5, 0.8, 0.1);
        QSignalSpy done(ex_.get(), &AlphaExplorer::sweepFinished);
        QVERIFY(ex_->startSweep());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
        QCOMPARE(ex_->points().size(), std::size_t{4});
        QTest::qWait(30);  // chart layout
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

        // The axes fit the points (errors differ by 1 % of their size here: a padding relative
        // to the values, not to their spread, would squeeze the points into the middle).
        double lo = 1e300, hi = -1e300;
        for (const auto& p : ex_->points()) {
            for (const auto& l : p.lanes) {
                if (l.supply == 0) continue;
                lo = std::min(lo, l.meanError_m * 1e3);
                hi = std::max(hi, l.meanError_m * 1e3);
            }
        }
        QVERIFY(hi > lo);
        QVERIFY2(errorPlot->xMax() - errorPlot->xMin() <= 1.31 * (hi - lo),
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

        // Round ticks on all four axes.
        for (ui::Plot* p : {ex_->errorPlot(), ex_->marginPlot()}) {
            for (Qt::Orientation o : {Qt::Horizontal, Qt::Vertical}) {
                QVERIFY2(niceStepOf(p->tickLabels(o)) > 0, qPrintable(p->tickLabels(o).join(" | ")));
            }
        }
        // A new sweep clears the marks.
        sweep();
        QVERIFY(!ex_->loadedAlpha() && !ex_->overlayAlpha());
        QCOMPARE(ex_->errorPlot()->pointCount(AlphaExplorer::kLoadedMark), 0);
        QVERIFY(ex_->errorPlot()->pointText(AlphaExplorer::kLoadedMark).isEmpty());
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
