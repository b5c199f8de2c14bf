// Parameter sweeps (experiment/Sweep.h): spec validation before any work, grid order, results
// independent of the number of jobs, shards that merge back to the full study, seeded Monte
// Carlo inside the parameter's range, the Pareto summary, and the one worker pool (results
// independent of the thread count, a throwing job reported, never std::terminate).
#include <QtTest>

#include <algorithm>

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "experiment/Sweep.h"
#include "experiment/WorkerPool.h"

using namespace ehss;
using experiment::SweepSpec;

namespace {

experiment::RunnerConfig shortRun() {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::experimentFromJson(
        nlohmann::json::parse(R"({"id": "short", "duration_s": 0.3,
                                  "reference": {"type": "harmonic", "frequency_Hz": 1.0}})"),
        "short", ".");
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    return cfg;
}

sim::IntegratorConfig rk4() {
    sim::IntegratorConfig c;
    c.rk4Substeps = 5;
    return c;
}

nlohmann::json run(SweepSpec spec, int jobs) {
    experiment::SweepOptions o;
    o.jobs = jobs;
    const auto cfg = shortRun();
    return experiment::sweepDocument(spec, {{"experiment", "short"}},
                                     experiment::runSweep(spec, cfg, rk4(), o), false);
}

}  // namespace

class TestSweep : public QObject {
    Q_OBJECT
private slots:
    void badSpecs_data() {
        QTest::addColumn<QString>("spec");
        QTest::addColumn<QString>("expected");
        QTest::newRow("no equals") << "vspc.alpha" << "expected KEY=LIST";
        QTest::newRow("unknown key") << "vspc.alfa=0.5" << "unknown parameter 'vspc.alfa'";
        QTest::newRow("empty") << "vspc.alpha=" << "no values given";
        QTest::newRow("zero step") << "vspc.alpha=0.5:1.0:0" << "STEP is zero";
        QTest::newRow("wrong sign") << "vspc.alpha=1.0:0.5:0.05" << "wrong sign";
        QTest::newRow("bad number") << "vspc.alpha=0.5:x:0.1" << "'x' is not a number";
        QTest::newRow("out of range") << "vspc.alpha=0.5,1.2" << "'vspc.alpha' = 1.2 is out of range";
        QTest::newRow("empty item") << "vspc.alpha=0.5,,0.7" << "empty item";
        QTest::newRow("sd not positive") << "vspc.alpha=normal(0.8,0)" << "SD > 0";
        QTest::newRow("uniform reversed") << "vspc.alpha=uniform(0.9,0.7)" << "LO < HI";
        QTest::newRow("unknown distribution") << "vspc.alpha=lognormal(1,2)" << "unknown distribution";
        QTest::newRow("unclosed") << "vspc.alpha=normal(0.8,0.1" << "closing ')'";
    }
    void badSpecs() {
        QFETCH(QString, spec);
        QFETCH(QString, expected);
        try {
            experiment::parseSweepAxis(spec.toStdString());
            QFAIL("no error");
        } catch (const model::ParameterError& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
        }
    }

    void badCombinations_data() {
        QTest::addColumn<QStringList>("axes");
        QTest::addColumn<int>("samples");
        QTest::addColumn<QString>("expected");
        QTest::newRow("three grid axes") << QStringList{"vspc.alpha=0.5", "vspc.sigma1=0.1", "vspc.sigma2=0.1"} << 0 << "one or two";
        QTest::newRow("mixed") << QStringList{"vspc.alpha=0.5", "vspc.sigma1=normal(0.2,0.01)"} << 5 << "cannot mix";
        QTest::newRow("mc without samples") << QStringList{"vspc.alpha=normal(0.8,0.01)"} << 0 << "--samples";
        QTest::newRow("samples on grid") << QStringList{"vspc.alpha=0.5"} << 4 << "--samples is for";
        QTest::newRow("twice") << QStringList{"vspc.alpha=0.5", "vspc.alpha=0.6"} << 0 << "swept twice";
    }
    void badCombinations() {
        QFETCH(QStringList, axes);
        QFETCH(int, samples);
        QFETCH(QString, expected);
        SweepSpec s;
        for (const auto& a : axes) s.axes.push_back(experiment::parseSweepAxis(a.toStdString()));
        s.samples = samples;
        try {
            s.validate();
            QFAIL("no error");
        } catch (const model::ParameterError& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
        }
    }

    void badShards_data() {
        QTest::addColumn<QString>("text");
        QTest::newRow("zero") << "0/4";
        QTest::newRow("beyond") << "5/4";
        QTest::newRow("no slash") << "3";
        QTest::newRow("fraction") << "1.5/4";
        QTest::newRow("words") << "a/b";
    }
    void badShards() {
        QFETCH(QString, text);
        int i = 0, n = 0;
        QVERIFY_THROWS_EXCEPTION(model::ParameterError, experiment::parseShard(text.toStdString(), i, n));
    }

    void gridOrderAndValues() {
        SweepSpec s;
        s.axes.push_back(experiment::parseSweepAxis("vspc.alpha=0.5:1.0:0.05"));
        QCOMPARE(s.axes[0].values.size(), std::size_t(11));
        QCOMPARE(s.axes[0].values[9], 0.95);  // rounded, not 0.9500000000000001
        s.axes.push_back(experiment::parseSweepAxis("supply.p_margin=10e5,14e5"));
        const auto pts = experiment::sweepPoints(s, model::ParameterSet{});
        QCOMPARE(pts.size(), std::size_t(22));
        QCOMPARE(pts[1].values, (std::vector<double>{0.5, 14e5}));  // last axis fastest
        QCOMPARE(pts[2].values, (std::vector<double>{0.55, 10e5}));
    }

    // Same points, same numbers, whatever the number of jobs; shards merge to the whole.
    void deterministicAcrossJobsAndShards() {
        SweepSpec s;
        s.axes.push_back(experiment::parseSweepAxis("vspc.alpha=0.6,0.8,1.0"));
        s.axes.push_back(experiment::parseSweepAxis("supply.p_margin=10e5,14e5"));
        const auto one = run(s, 1);
        const auto three = run(s, 3);
        QCOMPARE(one["points"].size(), std::size_t(6));
        QVERIFY(one["points"] == three["points"]);
        std::vector<nlohmann::json> shards;
        for (int i = 1; i <= 4; ++i) {
            SweepSpec part = s;
            part.shardIndex = i;
            part.shardCount = 4;
            shards.push_back(run(part, 2));
        }
        const auto merged = experiment::mergeSweepDocuments(shards, {"1", "2", "3", "4"});
        QVERIFY(merged["missing"].empty());
        QVERIFY(merged["points"] == one["points"]);
        QVERIFY(merged["pareto"] == one["pareto"]);
        // An incomplete set reports what is missing; a different study is refused.
        const auto partial = experiment::mergeSweepDocuments({shards[0], shards[2]}, {"1", "3"});
        QCOMPARE(partial["missing"], nlohmann::json({1, 3, 5}));
        auto other = shards[1];
        other["sweep"]["total_points"] = 7;
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                                 experiment::mergeSweepDocuments({shards[0], other}, {"1", "x"}));
    }

    // A shard claiming more points than a study can have is refused, not listed as 1e15
    // missing indices (found by fuzz_merge: merge ran until it ran out of memory).
    void mergeRefusesAnImpossiblePointCount() {
        const auto doc = nlohmann::json::parse(R"({"sweep": {"total_points": 1000000000000000}, "points": []})");
        try {
            experiment::mergeSweepDocuments({doc}, {"shard.json"});
            QFAIL("accepted");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(QString(e.what()).startsWith("shard.json: /sweep/total_points must be a whole number in [0, 100000]"),
                     e.what());
        }
        auto ok = doc;
        ok["sweep"]["total_points"] = 2u;  // unsigned, as parsed from a file
        QCOMPARE(experiment::mergeSweepDocuments({ok}, {"shard.json"})["missing"], nlohmann::json({0, 1}));
    }

    // A document without its points array (found by fuzz_merge, tests/fuzz/corpus/merge/
    // crash-no-points: the const operator[] of the missing key aborted on its assertion).
    void mergeRefusesADocumentWithoutPoints() {
        const auto doc = nlohmann::json::parse(R"({"sweep":{"tntasupply.p_marl_points":1},"po?ints":[{"index":0}]})");
        try {
            experiment::mergeSweepDocuments({doc}, {"shard.json"});
            QFAIL("accepted");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(QString(e.what()).startsWith("shard.json: /points is missing"), e.what());
        }
    }

    // An ok point without its supplies (found by fuzz_merge, corpus/merge/
    // crash-ok-point-without-supplies.json): the Pareto summary skips it instead of aborting.
    void paretoSkipsAnOkPointWithoutSupplies() {
        const auto doc = nlohmann::json::parse(R"({"sweep": {"total_points": 2}, "points": [{"index": 0, "ok": true},
            {"index": 1, "ok": true, "supplies": {"vspc": {"energy_J": 5.0, "rms_error_m": 1e-3}}}]})");
        const auto merged = experiment::mergeSweepDocuments({doc}, {"shard.json"});
        QCOMPARE(merged["pareto"]["vspc"]["energy_vs_tracking_error"].size(), std::size_t{1});
        QCOMPARE(merged["pareto"]["vspc"]["energy_vs_tracking_error"][0]["index"].get<int>(), 1);
    }

    // A merged point without values, supplies or savings (or with a supply that is no object)
    // gives empty CSV cells (found by fuzz_merge: the const operator[] of a missing key
    // failed its assertion, undefined behaviour in a release build).
    void csvRowOfAPointWithMissingMembers() {
        const auto bare = nlohmann::json::parse(R"({"index": 3})");
        const std::string row = experiment::sweepCsvRow({"vspc.alpha"}, bare);
        QVERIFY2(row.rfind("3,,", 0) == 0 && row.size() >= 3 && row.substr(row.size() - 3) == ",0\n", row.c_str());
        const std::string header = experiment::sweepCsvHeader({"vspc.alpha"});
        QCOMPARE(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
        const auto odd = nlohmann::json::parse(R"({"index": 1, "ok": true, "supplies": {"vspc": 5}, "values": {}})");
        const std::string oddRow = experiment::sweepCsvRow({"vspc.alpha"}, odd);
        QVERIFY2(oddRow.rfind("1,,", 0) == 0 && oddRow.substr(oddRow.size() - 3) == ",1\n", oddRow.c_str());
    }

    void monteCarloSeededAndInRange() {
        SweepSpec s;
        s.axes.push_back(experiment::parseSweepAxis("vspc.alpha=normal(0.95,0.1)"));  // truncated at 1
        s.axes.push_back(experiment::parseSweepAxis("supply.p_margin=uniform(10e5,16e5)"));
        s.samples = 200;
        s.seed = 7;
        const auto a = experiment::sweepPoints(s, model::ParameterSet{});
        const auto b = experiment::sweepPoints(s, model::ParameterSet{});
        s.seed = 8;
        const auto c = experiment::sweepPoints(s, model::ParameterSet{});
        QCOMPARE(a.size(), std::size_t(200));
        int above = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            QCOMPARE(a[i].values, b[i].values);
            QVERIFY(a[i].values[0] >= 0.05 && a[i].values[0] <= 1.0);
            QVERIFY(a[i].values[1] >= 10e5 && a[i].values[1] <= 16e5);
            above += a[i].values[0] > 0.95;
        }
        QVERIFY(a[0].values != c[0].values);
        // Truncation at 1.0 = mean + 0.5 SD: P(0.95 < x <= 1 | x <= 1) = 0.19/0.69 = 0.28;
        // 200 draws: 56 +- 6.3 (1 sigma), accept 5 sigma.
        QVERIFY2(above > 24 && above < 88, qPrintable(QString::number(above)));
    }

    void paretoFront() {
        auto point = [](std::size_t i, double e, double err, double margin) {
            return nlohmann::json{{"index", i}, {"ok", true},
                                  {"supplies", {{"load_sensing", {{"energy_J", e}, {"rms_error_m", err},
                                                                  {"max_pressure_margin_Pa", margin}}}}}};
        };
        const std::vector<nlohmann::json> pts = {point(0, 10, 1.0, 9), point(1, 8, 2.0, 7), point(2, 9, 3.0, 8),
                                                 point(3, 6, 5.0, 5)};
        const auto p = experiment::paretoSummary(pts)["load_sensing"];
        std::vector<std::size_t> front;
        for (const auto& f : p["energy_vs_tracking_error"]) front.push_back(f["index"]);
        QCOMPARE(front, (std::vector<std::size_t>{3, 1, 0}));  // point 2 is dominated by 1
        front.clear();
        for (const auto& f : p["energy_vs_pressure_margin"]) front.push_back(f["index"]);
        QCOMPARE(front, (std::vector<std::size_t>{3, 1, 2, 0}));  // more energy buys more margin
    }

    void workerPoolCapturesExceptions_data() {
        QTest::addColumn<int>("jobs");
        QTest::newRow("1 thread") << 1;
        QTest::newRow("3 threads") << 3;
        QTest::newRow("more threads than jobs") << 64;
    }
    void workerPoolCapturesExceptions() {
        QFETCH(int, jobs);
        std::vector<int> slot(20, -1);
        std::vector<std::size_t> order;
        experiment::WorkerPoolOptions o;
        o.jobs = jobs;
        o.onJobDone = [&](std::size_t i, const experiment::JobOutcome&, std::size_t ended) {
            order.push_back(i);
            QCOMPARE(ended, order.size());
        };
        const auto outcomes = experiment::runJobs(
            slot.size(),
            [&](std::size_t i) {
                if (i == 7) throw std::runtime_error("point 7 diverged");
                if (i == 11) throw 42;  // not a std::exception
                slot[i] = static_cast<int>(i * i);
            },
            o);
        QCOMPARE(outcomes.size(), slot.size());
        QCOMPARE(order.size(), slot.size());  // every job ended once, none lost
        for (std::size_t i = 0; i < slot.size(); ++i) {
            if (i == 7 || i == 11) {
                QCOMPARE(outcomes[i].state, experiment::JobState::Failed);
                QCOMPARE(slot[i], -1);
            } else {
                QCOMPARE(outcomes[i].state, experiment::JobState::Done);
                QCOMPARE(slot[i], static_cast<int>(i * i));  // the same whatever the thread count
            }
        }
        QCOMPARE(QString::fromStdString(outcomes[7].error), QString("point 7 diverged"));
        QCOMPARE(QString::fromStdString(outcomes[11].error), QString("unknown exception"));
    }

    void workerPoolStopsOnCallbackErrorAndStopFlag() {
        experiment::WorkerPoolOptions o;
        o.jobs = 1;  // one thread: the order is the index order
        o.onJobDone = [](std::size_t i, const experiment::JobOutcome&, std::size_t) {
            if (i == 2) throw std::runtime_error("disk full");
        };
        auto outcomes = experiment::runJobs(6, [](std::size_t) {}, o);
        QCOMPARE(outcomes[1].state, experiment::JobState::Done);
        QCOMPARE(outcomes[2].state, experiment::JobState::Failed);
        QCOMPARE(QString::fromStdString(outcomes[2].error), QString("disk full"));
        QCOMPARE(outcomes[3].state, experiment::JobState::NotRun);  // no new job after the failure
        std::atomic<bool> stop{true};
        experiment::WorkerPoolOptions s;
        s.jobs = 4;
        s.stop = &stop;
        for (const auto& r : experiment::runJobs(5, [](std::size_t) {}, s)) QCOMPARE(r.state, experiment::JobState::NotRun);
        QCOMPARE(experiment::runJobs(0, [](std::size_t) {}, s).size(), std::size_t{0});
    }

    // A failing onPointDone (the CLI writes a CSV row there) on a worker thread ended in
    // std::terminate; now the sweep stops and throws the message on the calling thread.
    void failingCallbackStopsTheSweepCleanly() {
        SweepSpec spec;
        spec.axes.push_back(experiment::parseSweepAxis("vspc.alpha=0.6,0.7,0.8,0.9"));
        experiment::SweepOptions o;
        o.jobs = 2;
        o.onPointDone = [](const experiment::SweepPoint&, const nlohmann::json&, std::size_t, std::size_t) {
            throw std::runtime_error("--csv: No space left on device");
        };
        try {
            experiment::runSweep(spec, shortRun(), rk4(), o);
            QFAIL("the failure was not reported");
        } catch (const std::runtime_error& e) {
            QVERIFY2(QString(e.what()).contains("No space left on device") && QString(e.what()).startsWith("sweep point "),
                     e.what());
        }
    }
};

QTEST_GUILESS_MAIN(TestSweep)
#include "tst_sweep.moc"
