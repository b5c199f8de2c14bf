// Min/max decimation: the envelope survives (a one-sample spike is kept), the point count is
// bounded by two per column, small inputs pass through unchanged, time order is kept.
// Sub-pixel simplification: every dropped point lies within the tolerance of the kept line,
// a spike and the extremes of a sine survive, a straight line collapses to its ends, NaN
// points split the line and are kept. Gaps (no samples for more than the threshold) become
// breaks, with negative times (the approach) and held times; the lane scan finds the run
// phases and the sample period reading only new samples.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "Decimate.h"

using namespace ehss;

namespace {
std::vector<experiment::Sample> sine(std::size_t n, std::size_t spikeAt) {
    std::vector<experiment::Sample> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        v[i].t_s = static_cast<double>(i) * 1e-3;
        v[i].x_m = std::sin(static_cast<double>(i) * 1e-3);
        if (i == spikeAt) v[i].x_m = 5.0;
    }
    return v;
}
double getX(const experiment::Sample& s) { return s.x_m; }
}  // namespace

class TestDecimate : public QObject {
    Q_OBJECT
private slots:
    void envelopeAndBound_data() {
        QTest::addColumn<int>("n");
        QTest::addColumn<int>("columns");
        QTest::addColumn<int>("spike");
        QTest::newRow("10k-to-600") << 10000 << 600 << 4321;
        QTest::newRow("60k-to-1280") << 60000 << 1280 << 59998;
        QTest::newRow("small-passthrough") << 500 << 600 << 17;
        QTest::newRow("spike-first") << 20000 << 300 << 0;
    }
    void envelopeAndBound() {
        QFETCH(int, n);
        QFETCH(int, columns);
        QFETCH(int, spike);
        const auto v = sine(static_cast<std::size_t>(n), static_cast<std::size_t>(spike));
        QList<QPointF> out;
        ui::decimateMinMax(v.data(), v.size(), getX, v.front().t_s, v.back().t_s, columns, out);
        if (n <= 2 * columns) QCOMPARE(out.size(), static_cast<qsizetype>(n));
        // Two per column, plus the last sample's column (t1 itself maps to column `columns`).
        QVERIFY(out.size() <= 2 * columns + 2);
        double maxY = -1e9;
        for (qsizetype i = 0; i < out.size(); ++i) {
            maxY = std::max(maxY, out[i].y());
            if (i > 0) QVERIFY(out[i].x() > out[i - 1].x());
        }
        QCOMPARE(maxY, 5.0);  // the spike is kept exactly
        QCOMPARE(out.front().x(), v.front().t_s);
    }
    // Distance of q from the polyline kept, in tolerance units (x / tolX, y / tolY).
    static double distanceToPolyline(const QList<QPointF>& line, QPointF q, double tx, double ty) {
        double best = 1e300;
        for (qsizetype i = 0; i + 1 < line.size(); ++i) {
            const double ax = line[i].x() / tx, ay = line[i].y() / ty;
            const double bx = line[i + 1].x() / tx - ax, by = line[i + 1].y() / ty - ay;
            const double px = q.x() / tx - ax, py = q.y() / ty - ay;
            const double len2 = bx * bx + by * by;
            const double u = len2 > 0 ? std::clamp((px * bx + py * by) / len2, 0.0, 1.0) : 0.0;
            best = std::min(best, std::hypot(px - u * bx, py - u * by));
        }
        return best;
    }
    void simplifyKeepsTheDrawnLine() {
        const auto v = sine(20000, 12345);
        QList<QPointF> dec;
        ui::decimateMinMax(v.data(), v.size(), getX, v.front().t_s, v.back().t_s, 1200, dec);
        QList<QPointF> simple = dec;
        // A quarter pixel of a 1200 x 200 px plot showing 20 s and the values -1.2 .. 5.2.
        const double tx = 0.25 * 20.0 / 1200.0, ty = 0.25 * 6.4 / 200.0;
        ui::simplifyPolyline(simple, tx, ty);
        QVERIFY2(simple.size() < dec.size() / 4, qPrintable(QString("%1 of %2 kept").arg(simple.size()).arg(dec.size())));
        QCOMPARE(simple.front(), dec.front());
        QCOMPARE(simple.back(), dec.back());
        double maxY = -1e9, minY = 1e9, worst = 0.0;
        for (const QPointF& q : simple) {
            maxY = std::max(maxY, q.y());
            minY = std::min(minY, q.y());
        }
        for (const QPointF& q : dec) worst = std::max(worst, distanceToPolyline(simple, q, tx, ty));
        QVERIFY2(worst <= 1.0 + 1e-9, qPrintable(QString("a dropped point is %1 tolerances off").arg(worst)));
        QCOMPARE(maxY, 5.0);  // the spike
        double rawMin = 1e9;
        for (const QPointF& q : dec) rawMin = std::min(rawMin, q.y());
        // The sine's rounded trough may lose its lowest points, but by less than the tolerance.
        QVERIFY2(minY - rawMin <= ty, qPrintable(QString("trough %1 vs %2").arg(minY).arg(rawMin)));
        for (qsizetype i = 1; i < simple.size(); ++i) QVERIFY(simple[i].x() > simple[i - 1].x());
    }
    void simplifyStraightLineAndBreaks() {
        QList<QPointF> line;
        for (int i = 0; i <= 1000; ++i) line.append(QPointF(i * 1e-3, 2.0 + 3.0 * i * 1e-3));
        ui::simplifyPolyline(line, 1e-3, 1e-3);
        QCOMPARE(line.size(), qsizetype{2});
        QCOMPARE(line.back(), QPointF(1.0, 5.0));

        QList<QPointF> broken;
        for (int i = 0; i < 100; ++i) broken.append(QPointF(i, 1.0));
        broken[50].setY(std::numeric_limits<double>::quiet_NaN());
        ui::simplifyPolyline(broken, 0.1, 0.1);
        // Each run keeps its two ends; the NaN stays between them.
        QCOMPARE(broken.size(), qsizetype{5});
        QVERIFY(std::isnan(broken[2].y()));
        QCOMPARE(broken[1].x(), 49.0);
        QCOMPARE(broken[3].x(), 51.0);

        QList<QPointF> tiny{{0, 0}, {1, 1}};
        ui::simplifyPolyline(tiny, 1.0, 1.0);
        QCOMPARE(tiny.size(), qsizetype{2});
        QList<QPointF> bad{{0, 0}, {1, 5}, {2, 0}};
        ui::simplifyPolyline(bad, 0.0, 1.0);  // no tolerance: unchanged
        QCOMPARE(bad.size(), qsizetype{3});
    }
    // Several channels in one pass give exactly what one pass per channel gives.
    void multiChannelMatchesSingle() {
        const auto v = sine(30000, 777);
        const ui::SampleGetter gets[3] = {getX, [](const experiment::Sample& s) { return s.t_s * s.t_s; },
                                          [](const experiment::Sample& s) { return -3.0 * s.x_m; }};
        QList<QPointF> multi[3];
        QList<QPointF>* outs[3] = {&multi[0], &multi[1], &multi[2]};
        ui::decimateMinMaxMulti(v.data(), v.size(), gets, 3, 0.0, 30.0, 700, outs);
        for (int k = 0; k < 3; ++k) {
            QList<QPointF> single;
            ui::decimateMinMax(v.data(), v.size(), gets[k], 0.0, 30.0, 700, single);
            QCOMPARE(multi[k], single);
            QVERIFY(multi[k].size() > 700);
        }
    }
    // The incremental decimator on a growing history with a sliding 20 s window gives exactly
    // what a fresh one gives, reads only the new samples (plus the last column again), keeps a
    // spike, and recomputes when the source's generation changes or the view pans left.
    void incrementalMatchesFreshAndReadsOnlyNewSamples() {
        auto all = sine(60000, 41234);
        const ui::SampleGetter gets[2] = {getX, [](const experiment::Sample& s) { return 2.0 * s.x_m + s.t_s; }};
        const double window = 20.0;
        const int columns = 1000;
        ui::IncrementalDecimator live;
        const ui::IncrementalDecimator::Source src{&all, 7, 0};
        std::size_t maxScanned = 0;
        bool spikeSeen = false;
        for (std::size_t n = 10; n <= all.size(); n += 33) {  // 33 new samples per frame
            const double end = all[n - 1].t_s;
            const double hi = std::max(end, window), lo = hi - window;
            QList<QPointF> a[2], b[2];
            QList<QPointF>* oa[2] = {&a[0], &a[1]};
            QList<QPointF>* ob[2] = {&b[0], &b[1]};
            live.run(src, all.data(), n, gets, 2, lo, hi, columns, oa);
            if (n > 1000) maxScanned = std::max(maxScanned, live.lastScanned());
            ui::IncrementalDecimator fresh;
            fresh.run(src, all.data(), n, gets, 2, lo, hi, columns, ob);
            if (n % 3301 == 10 || n + 33 > all.size()) {  // compare every ~100th frame and the last
                QCOMPARE(a[0], b[0]);
                QCOMPARE(a[1], b[1]);
            }
            QVERIFY(a[0].size() <= 2 * (columns + 3));
            for (const QPointF& q : a[0]) spikeSeen = spikeSeen || q.y() == 5.0;
        }
        QVERIFY(spikeSeen);
        // 33 new samples, the last column again (20 ms of 1 kHz data per column here), no more.
        QVERIFY2(maxScanned <= 33 + 2 * 20 + 2, qPrintable(QString("scanned %1 per frame").arg(maxScanned)));

        // A window length that is not a binary fraction (0.7 s): t1 - t0 wobbles in the last
        // bit as the window slides, and the cache must still be reused.
        {
            ui::IncrementalDecimator d;
            std::size_t worst = 0;
            for (std::size_t n = 2000; n <= 20000; n += 33) {
                const double hi = all[n - 1].t_s, lo = hi - 0.7;
                QList<QPointF> o1;
                QList<QPointF>* po[1] = {&o1};
                d.run(src, all.data(), n, gets, 1, lo, hi, 350, po);
                if (n > 2000) worst = std::max(worst, d.lastScanned());
            }
            QVERIFY2(worst <= 33 + 2 * 2 + 2, qPrintable(QString("scanned %1 per frame").arg(worst)));
        }

        // A new generation of the same store: everything in view is read again.
        QList<QPointF> o;
        QList<QPointF>* oo[1] = {&o};
        live.run({&all, 8, 0}, all.data(), all.size(), gets, 1, 40.0, 60.0, columns, oo);
        QVERIFY(live.lastScanned() >= 19000);
        // Same again: only the last column is redone.
        o.clear();
        live.run({&all, 8, 0}, all.data(), all.size(), gets, 1, 40.0, 60.0, columns, oo);
        QVERIFY(live.lastScanned() <= 40);
        // Pan left: recomputed, and equal to a fresh decimation.
        o.clear();
        live.run({&all, 8, 0}, all.data(), all.size(), gets, 1, 10.0, 30.0, columns, oo);
        QVERIFY(live.lastScanned() >= 19000);
        QList<QPointF> f;
        QList<QPointF>* of[1] = {&f};
        ui::IncrementalDecimator().run({&all, 8, 0}, all.data(), all.size(), gets, 1, 10.0, 30.0, columns, of);
        QCOMPARE(o, f);
        QCOMPARE(o.front().x() < 10.0, true);  // one column left of the view: lines reach the edge
    }
    // A lane at 1 kHz from t0 with a hole [holeFrom, holeTo) where no sample arrived.
    static std::vector<experiment::Sample> withHole(double t0, double t1, double holeFrom, double holeTo) {
        std::vector<experiment::Sample> v;
        for (std::int64_t k = std::llround(t0 * 1e3); k < std::llround(t1 * 1e3); ++k) {
            const double t = static_cast<double>(k) * 1e-3;
            if (t >= holeFrom && t < holeTo) continue;
            experiment::Sample s;
            s.t_s = t;
            s.x_m = std::sin(t);
            v.push_back(s);
        }
        return v;
    }
    static int breaks(const QList<QPointF>& pts) {
        return static_cast<int>(std::count_if(pts.begin(), pts.end(), [](QPointF p) { return std::isnan(p.y()); }));
    }
    // A hole longer than the gap threshold gives one break, between the samples either side
    // (incremental and fresh alike, the approach's negative times included); holes below it or
    // without a threshold give none.
    void gapsBecomeBreaks_data() {
        QTest::addColumn<double>("t0");
        QTest::addColumn<double>("holeFrom");
        QTest::addColumn<double>("holeTo");
        QTest::addColumn<int>("columns");
        QTest::addColumn<double>("gap");
        QTest::addColumn<int>("expected");
        QTest::newRow("comm-loss-1s-decimated") << 0.0 << 4.0 << 5.0 << 600 << 0.003 << 1;
        QTest::newRow("comm-loss-in-approach") << -3.0 << -2.0 << -1.5 << 600 << 0.003 << 1;
        QTest::newRow("across-zero") << -3.0 << -0.2 << 0.3 << 600 << 0.003 << 1;
        QTest::newRow("passthrough-small-input") << 0.0 << 4.0 << 5.0 << 6000 << 0.003 << 1;
        QTest::newRow("two-periods-is-no-gap") << 0.0 << 4.0 << 4.001 << 6000 << 0.003 << 0;
        QTest::newRow("no-threshold") << 0.0 << 4.0 << 5.0 << 600 << ui::kNoGap << 0;
    }
    void gapsBecomeBreaks() {
        QFETCH(double, t0);
        QFETCH(double, holeFrom);
        QFETCH(double, holeTo);
        QFETCH(int, columns);
        QFETCH(double, gap);
        QFETCH(int, expected);
        const auto v = withHole(t0, t0 + 10.0, holeFrom, holeTo);
        const ui::SampleGetter gets[1] = {getX};
        const ui::IncrementalDecimator::Source src{&v, 1, 0};
        // Grown in frames of 77 samples with the whole history in view, then compared.
        ui::IncrementalDecimator live;
        QList<QPointF> a;
        for (std::size_t n = 77; n < v.size() + 77; n += 77) {
            a.clear();
            QList<QPointF>* oa[1] = {&a};
            live.run(src, v.data(), std::min(n, v.size()), gets, 1, t0, t0 + 10.0, columns, oa, gap);
        }
        QList<QPointF> b;
        QList<QPointF>* ob[1] = {&b};
        ui::IncrementalDecimator().run(src, v.data(), v.size(), gets, 1, t0, t0 + 10.0, columns, ob, gap);
        QList<QPointF> c;
        ui::decimateMinMax(v.data(), v.size(), getX, t0, t0 + 10.0, columns, c, gap);
        QCOMPARE(breaks(a), expected);
        QCOMPARE(breaks(b), expected);
        QCOMPARE(breaks(c), expected);
        for (const QList<QPointF>* pts : {&a, &b, &c}) {
            for (qsizetype i = 0; i < pts->size(); ++i) {
                if (!std::isnan((*pts)[i].y())) continue;
                // The break sits inside the hole, between the last sample before it and the
                // first after it, so nothing is drawn across the hole.
                QVERIFY(i > 0 && i + 1 < pts->size());
                QVERIFY((*pts)[i - 1].x() < holeFrom);
                QVERIFY((*pts)[i + 1].x() >= holeTo);
                QVERIFY((*pts)[i].x() > (*pts)[i - 1].x() && (*pts)[i].x() < (*pts)[i + 1].x());
            }
        }
        // Apart from the breaks the incremental result is the fresh one.
        QCOMPARE(a.size(), b.size());
        for (qsizetype i = 0; i < a.size(); ++i) {
            QCOMPARE(a[i].x(), b[i].x());
            QCOMPARE(std::isnan(a[i].y()), std::isnan(b[i].y()));
            if (!std::isnan(a[i].y())) QCOMPARE(a[i].y(), b[i].y());
        }
    }
    // A rolling window sliding over negative times (the approach) reuses its columns as over
    // positive ones, and matches a decimation from scratch on the same column grid. (hi - lo
    // of a sliding window wobbles in the last bits; the live decimator keeps its first width,
    // so the reference is given that width first, with no samples, then recomputes all.)
    void incrementalWithNegativeTimes() {
        const auto v = withHole(-8.0, 4.0, 100.0, 100.0);
        const ui::SampleGetter gets[1] = {getX};
        const ui::IncrementalDecimator::Source src{&v, 3, 0};
        ui::IncrementalDecimator live;
        std::size_t worst = 0;
        const double lo0 = v[999].t_s - 2.0, hi0 = v[999].t_s;
        for (std::size_t n = 1000; n <= v.size(); n += 50) {
            const double hi = v[n - 1].t_s, lo = hi - 2.0;
            QList<QPointF> a, b;
            QList<QPointF>* oa[1] = {&a};
            QList<QPointF>* ob[1] = {&b};
            live.run(src, v.data(), n, gets, 1, lo, hi, 400, oa, 0.003);
            if (n > 1000) worst = std::max(worst, live.lastScanned());
            ui::IncrementalDecimator fresh;
            fresh.run({nullptr, 0, 0}, v.data(), 0, gets, 1, lo0, hi0, 400, ob, 0.003);
            fresh.run(src, v.data(), n, gets, 1, lo, hi, 400, ob, 0.003);
            QVERIFY(fresh.lastScanned() >= std::min<std::size_t>(n, 2000) - 10);  // recomputed
            QCOMPARE(a, b);
            if (lo > v.front().t_s) QVERIFY(a.front().x() < lo + 0.01);  // a column left of the view
        }
        // 50 new samples and the last 5 ms column again.
        QVERIFY2(worst <= 50 + 2 * 5 + 2, qPrintable(QString("scanned %1 per frame").arg(worst)));
    }
    // Approach, then the experiment with a trip and a hold inside: the intervals and the
    // period come out the same whether the lane is scanned at once or frame by frame, and a
    // frame reads only its new samples.
    void laneScanFindsPhasesIncrementally() {
        std::vector<experiment::Sample> v;
        auto add = [&](double t, std::uint32_t flags) {
            experiment::Sample s;
            s.t_s = t;
            s.flags = flags;
            v.push_back(s);
        };
        for (int k = -2000; k < 0; ++k) add(k * 1e-3, experiment::kSampleApproach);
        for (int k = 0; k < 3000; ++k) add(k * 1e-3, k >= 1200 && k < 1500 ? experiment::kSampleTripped : 0u);
        for (int k = 0; k < 400; ++k) add(3.0, experiment::kSampleHold);  // paused: t frozen
        for (int k = 3000; k < 4000; ++k) add(k * 1e-3, experiment::kSampleSaturated);
        const std::vector<ui::LaneScan::Interval> expected = {
            {-2.0, 0.0, experiment::kSampleApproach}, {1.2, 1.5, experiment::kSampleTripped}};
        ui::LaneScan once;
        once.update({&v, 5, 0}, v.data(), v.size());
        QCOMPARE(once.intervals().size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
            QCOMPARE(once.intervals()[i].flag, expected[i].flag);
            QVERIFY(std::abs(once.intervals()[i].t0_s - expected[i].t0_s) < 1e-9);
            QVERIFY(std::abs(once.intervals()[i].t1_s - expected[i].t1_s) < 1e-9);
        }
        QVERIFY(std::abs(once.period_s() - 1e-3) < 1e-9);
        QVERIFY(std::abs(once.gap_s() - 3e-3) < 1e-9);

        ui::LaneScan framed;
        std::size_t worst = 0;
        for (std::size_t n = 0; n <= v.size(); n += 33) {
            framed.update({&v, 5, 0}, v.data(), n);
            worst = std::max(worst, framed.lastScanned());
        }
        framed.update({&v, 5, 0}, v.data(), v.size());
        QCOMPARE(framed.intervals(), once.intervals());
        QVERIFY(worst <= 33);
        // While the trip lasts its interval ends at the newest sample.
        ui::LaneScan live;
        live.update({&v, 5, 0}, v.data(), 2000 + 1300);
        QCOMPARE(live.intervals().size(), std::size_t{2});
        QVERIFY(std::abs(live.intervals()[1].t1_s - 1.299) < 1e-9);
        // A new generation starts over.
        live.update({&v, 6, 0}, v.data(), 10);
        QCOMPARE(live.intervals().size(), std::size_t{1});
        QCOMPARE(live.period_s(), 0.0);  // too few steps yet: no gap threshold
        QCOMPARE(live.gap_s(), ui::kNoGap);
    }
    void emptyInput() {
        QList<QPointF> out;
        ui::decimateMinMax(nullptr, 0, getX, 0.0, 1.0, 100, out);
        QVERIFY(out.isEmpty());
    }
};

QTEST_APPLESS_MAIN(TestDecimate)
#include "tst_decimate.moc"
