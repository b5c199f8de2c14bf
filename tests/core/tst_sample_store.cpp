// The bounded sample store (SampleStore.h): however many samples are appended, a lane keeps
// at most its window at full resolution plus a bounded min/max history; the window is the
// newest samples, unaltered and consecutive; every kept sample is a real one; the history
// holds the true minimum and maximum of every envelope channel over what it replaced, also
// within each bucket (a zoom into the past sees the peaks); lanes filled in lockstep keep the
// same ticks; a lane that stops receiving samples does not stop the others being bounded.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "session/SampleStore.h"

using namespace ehss;
using experiment::Sample;

namespace {

// Tick k of lane l: smooth signals with seeded noise and rare spikes of either sign.
Sample makeSample(std::uint64_t k, int lane, std::mt19937& rng) {
    std::normal_distribution<double> noise(0.0, 1.0);
    std::uniform_int_distribution<int> spike(0, 4999);
    const double t = 1e-3 * static_cast<double>(k);
    Sample s;
    s.tick = k;
    s.lane = lane;
    s.supply = lane;
    s.t_s = t;
    s.xd_m = 0.05 * std::sin(0.7 * t);
    s.x_m = s.xd_m + 1e-4 * noise(rng);
    s.v_m_s = 0.035 * std::cos(0.7 * t) + 1e-3 * noise(rng);
    s.p1_Pa = 5e6 + 1e5 * noise(rng) + (spike(rng) == 0 ? 8e6 : 0.0);
    s.p2_Pa = 4e6 + 1e5 * noise(rng) - (spike(rng) == 0 ? 3e6 : 0.0);
    s.ps_Pa = 1e7 + 2e5 * std::sin(3.0 * t + lane);
    s.psd_Pa = 9e6 + 1e5 * noise(rng);
    s.psCmd_Pa = s.psd_Pa + 1e4 * noise(rng);
    s.u_V = 2.0 * std::sin(5.0 * t) + 0.1 * noise(rng);
    s.urv_V = 1.0 + 0.05 * noise(rng);
    s.pumpFlow_m3_s = 1e-4 * (1.0 + 0.1 * noise(rng));
    s.margin_Pa = s.ps_Pa - s.p1_Pa;
    s.supply_J = 10.0 * t;
    return s;
}

using Getter = double (*)(const Sample&);
struct Named {
    const char* name;
    Getter get;
};
const Named kChannels[] = {
    {"x", [](const Sample& s) { return s.x_m; }},
    {"xd", [](const Sample& s) { return s.xd_m; }},
    {"e", [](const Sample& s) { return s.x_m - s.xd_m; }},
    {"v", [](const Sample& s) { return s.v_m_s; }},
    {"p1", [](const Sample& s) { return s.p1_Pa; }},
    {"p2", [](const Sample& s) { return s.p2_Pa; }},
    {"ps", [](const Sample& s) { return s.ps_Pa; }},
    {"psd", [](const Sample& s) { return s.psd_Pa; }},
    {"psCmd", [](const Sample& s) { return s.psCmd_Pa; }},
    {"u", [](const Sample& s) { return s.u_V; }},
    {"urv", [](const Sample& s) { return s.urv_V; }},
    {"flow", [](const Sample& s) { return s.pumpFlow_m3_s; }},
    {"margin", [](const Sample& s) { return s.margin_Pa; }},
};

bool sameSample(const Sample& a, const Sample& b) {
    return a.tick == b.tick && a.lane == b.lane && a.t_s == b.t_s && a.x_m == b.x_m && a.xd_m == b.xd_m &&
           a.p1_Pa == b.p1_Pa && a.p2_Pa == b.p2_Pa && a.u_V == b.u_V && a.margin_Pa == b.margin_Pa &&
           a.supply_J == b.supply_J;
}

}  // namespace

class TestSampleStore : public QObject {
    Q_OBJECT
private slots:
    void boundedWithTrueExtremes_data() {
        QTest::addColumn<int>("lanes");
        QTest::addColumn<int>("recent");
        QTest::addColumn<int>("history");
        QTest::addColumn<int>("bucket");
        QTest::addColumn<int>("windows");  // samples appended per lane, in windows
        QTest::newRow("3-lanes-10-windows") << 3 << 2000 << 1024 << 16 << 10;
        QTest::newRow("3-lanes-60-windows-merging") << 3 << 1000 << 600 << 8 << 60;
        QTest::newRow("1-lane-200-windows") << 1 << 500 << 400 << 4 << 200;
        QTest::newRow("odd-sizes") << 2 << 777 << 333 << 5 << 37;
    }
    void boundedWithTrueExtremes() {
        QFETCH(int, lanes);
        QFETCH(int, recent);
        QFETCH(int, history);
        QFETCH(int, bucket);
        QFETCH(int, windows);
        session::SampleStore store;
        std::vector<int> supplies;
        for (int l = 0; l < lanes; ++l) supplies.push_back(l);
        store.setLanes(supplies);
        store.setLimits({static_cast<std::size_t>(recent), static_cast<std::size_t>(history),
                         static_cast<std::size_t>(bucket)});
        std::mt19937 rng(20261216);
        const std::uint64_t n = static_cast<std::uint64_t>(recent) * static_cast<std::uint64_t>(windows);
        std::vector<std::vector<Sample>> truth(static_cast<std::size_t>(lanes));
        for (std::uint64_t k = 0; k < n; ++k) {
            for (int l = 0; l < lanes; ++l) {
                const Sample s = makeSample(k, l, rng);
                truth[static_cast<std::size_t>(l)].push_back(s);
                store.append(s);
            }
            for (int l = 0; l < lanes; ++l) QVERIFY(store.lane(l).size() <= store.maxKeptPerLane());
        }
        QCOMPARE(store.totalSamples(), n * static_cast<std::uint64_t>(lanes));
        for (int l = 0; l < lanes; ++l) {
            const auto kept = store.lane(l);
            const auto& all = truth[static_cast<std::size_t>(l)];
            const std::size_t hist = store.historyCount(l);
            const std::size_t rec = kept.size() - hist;
            QVERIFY(hist > 0);
            // The window: the newest samples, consecutive, at least recentSamples of them.
            QVERIFY2(rec >= static_cast<std::size_t>(recent) && rec < 2 * static_cast<std::size_t>(recent) + 2 * bucket,
                     qPrintable(QString::number(rec)));
            for (std::size_t i = 0; i < rec; ++i) QVERIFY(sameSample(kept[hist + i], all[all.size() - rec + i]));
            QCOMPARE(store.fullResolutionFrom_s(l), all[all.size() - rec].t_s);
            // The history: bounded, real samples in time order, the same ticks in every lane.
            QVERIFY2(hist <= static_cast<std::size_t>(history) + 2 + 26 * static_cast<std::size_t>(lanes),
                     qPrintable(QString::number(hist)));
            for (std::size_t i = 0; i < hist; ++i) {
                QVERIFY(sameSample(kept[i], all[kept[i].tick]));
                if (i > 0) QVERIFY(kept[i].tick > kept[i - 1].tick);
                QCOMPARE(kept[i].tick, store.lane(0)[i].tick);
            }
            QCOMPARE(kept.front().tick, std::uint64_t{0});  // the first sample survives
            // Peaks are never lost: over what the history replaced, every envelope channel's
            // true minimum and maximum are among the kept samples, exactly.
            const std::size_t replaced = all.size() - rec;
            for (const Named& c : kChannels) {
                double tLo = c.get(all[0]), tHi = tLo, kLo = c.get(kept[0]), kHi = kLo;
                for (std::size_t i = 0; i < replaced; ++i) tLo = std::min(tLo, c.get(all[i])), tHi = std::max(tHi, c.get(all[i]));
                for (std::size_t i = 0; i < hist; ++i) kLo = std::min(kLo, c.get(kept[i])), kHi = std::max(kHi, c.get(kept[i]));
                QVERIFY2(kLo == tLo && kHi == tHi, c.name);
            }
        }
    }

    // A zoom into the past sees the peaks at the bucket resolution: the samples between two
    // consecutive kept ones lie in one bucket (the first and last of each are kept), whose
    // maximum is kept and at most a bucket (historyBucketSamples ticks) away.
    void zoomedPastKeepsLocalPeaks() {
        session::SampleStore store;
        store.setLanes({0});
        store.setLimits({1000, 800, 10});
        std::mt19937 rng(7);
        std::vector<Sample> all;
        for (std::uint64_t k = 0; k < 40000; ++k) {
            all.push_back(makeSample(k, 0, rng));
            store.append(all.back());
        }
        const auto kept = store.lane(0);
        const std::size_t hist = store.historyCount(0);
        const std::size_t w = store.historyBucketSamples(0);
        QVERIFY(w >= 10);
        // For each kept sample, the true p1 maximum over the ticks strictly between it and the
        // next kept one never exceeds the larger p1 among the kept samples of the surrounding
        // bucket span [tick - w, tick + 2 w]: the local peak is kept within a bucket.
        for (std::size_t i = 0; i + 1 < hist; ++i) {
            double trueMax = -INFINITY;
            for (std::uint64_t k = kept[i].tick + 1; k < kept[i + 1].tick; ++k) trueMax = std::max(trueMax, all[k].p1_Pa);
            if (trueMax == -INFINITY) continue;
            const double lo = static_cast<double>(kept[i].tick) - static_cast<double>(w);
            const double hi = static_cast<double>(kept[i + 1].tick) + static_cast<double>(w);
            double keptMax = -INFINITY;
            for (std::size_t j = 0; j < hist; ++j) {
                const double t = static_cast<double>(kept[j].tick);
                if (t >= lo && t <= hi) keptMax = std::max(keptMax, kept[j].p1_Pa);
            }
            QVERIFY2(trueMax <= keptMax, qPrintable(QStringLiteral("between ticks %1 and %2").arg(kept[i].tick).arg(kept[i + 1].tick)));
        }
        // The cursor in the past finds a kept sample near the time asked.
        const Sample* s = store.nearest(0, 12.3456);
        QVERIFY(s);
        QVERIFY(std::abs(s->t_s - 12.3456) <= 1e-3 * static_cast<double>(w));
        QVERIFY(sameSample(*s, all[s->tick]));
    }

    // A lane that stops receiving samples (or never receives any) does not hold the others
    // back: each lane is bounded on its own, and one with fewer samples than its window keeps
    // them all at full resolution.
    void stalledLaneDoesNotUnbound() {
        session::SampleStore store;
        store.setLanes({0, 1, 2, 3});
        store.setLimits({500, 300, 8});
        std::mt19937 rng(3);
        std::vector<Sample> lane1;
        for (std::uint64_t k = 0; k < 30000; ++k) {
            store.append(makeSample(k, 0, rng));
            if (k < 2000) {
                lane1.push_back(makeSample(k, 1, rng));
                store.append(lane1.back());
            }
            if (k < 300) store.append(makeSample(k, 2, rng));
        }
        QVERIFY(store.lane(0).size() <= store.maxKeptPerLane());
        QVERIFY(store.historyCount(0) > 0);
        const auto l1 = store.lane(1);
        const std::size_t h1 = store.historyCount(1);
        QVERIFY(h1 > 0 && l1.size() - h1 >= 500);  // its newest 500 at full resolution
        QVERIFY(sameSample(l1.back(), lane1.back()));
        QCOMPARE(store.lane(2).size(), std::size_t{300});  // under its window: all of it, as appended
        QCOMPARE(store.historyCount(2), std::size_t{0});
        QCOMPARE(store.lane(3).size(), std::size_t{0});
        QCOMPARE(store.keptSamples(), store.lane(0).size() + l1.size() + 300);
    }

    // The default limits bound an 8-hour run at 1 kHz to a fixed size whatever its length.
    void defaultBoundIsSmall() {
        session::SampleStore store;
        store.setLanes({0, 1, 2});
        const std::size_t perLane = store.maxKeptPerLane();
        QVERIFY(perLane < 8 * 3600 * 1000 / 100);  // under 1 % of an 8-hour run at 1 kHz
        QVERIFY(perLane * sizeof(Sample) * 3 < 150u * 1024u * 1024u);  // below half the 300 MB budget
        store.reserve(8ull * 3600ull * 1000ull);  // what a run of 28800 s asks for: capped
        QCOMPARE(store.lane(0).size(), std::size_t{0});
    }

    void windowFromRunTime() {
        QCOMPARE(session::SampleStore::samplesFor(120.0, 1e-3), std::size_t{120000});
        QCOMPARE(session::SampleStore::samplesFor(1e-6, 1e-3), std::size_t{1});
        for (const auto& [w, ts] : {std::pair{0.0, 1e-3}, std::pair{-1.0, 1e-3}, std::pair{1e6, 1e-3},
                                    std::pair{10.0, 0.0}, std::pair{10.0, std::numeric_limits<double>::quiet_NaN()}}) {
            try {
                session::SampleStore::samplesFor(w, ts);
                QFAIL("accepted");
            } catch (const std::invalid_argument& e) {
                const QString m = QString::fromUtf8(e.what());
                QVERIFY2(m.contains(QLatin1String(" s")) && (m.contains(QLatin1String("window")) || m.contains(QLatin1String("sample_time"))),
                         e.what());
            }
        }
        session::SampleStore store;
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, store.setLimits({0, 10, 10}));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, store.setLimits({10, 10, 0}));
    }
};

QTEST_GUILESS_MAIN(TestSampleStore)
#include "tst_sample_store.moc"
