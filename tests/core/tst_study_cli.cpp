// ehss-cli sweep / merge / replay / paper / run --record|--profile end to end: bad input is
// refused (exit 2) before any work with a message naming the field, an interrupted sweep keeps
// its finished points on disk (exit 130), shards merge into the full study, recordings replay.
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "CliProcess.h"

#include <csignal>

#include <nlohmann/json.hpp>

namespace {

using Result = ehss::test::CliResult;
Result cli(const QStringList& args) { return ehss::test::runCli(args); }

// This environment without any Slurm array variable (the test may itself run inside a Slurm
// job), plus the given ones ("NAME=VALUE").
QProcessEnvironment slurmEnv(const QStringList& vars) {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const QString& k : env.keys()) {
        if (k.startsWith("SLURM_ARRAY_")) env.remove(k);
    }
    for (const QString& v : vars) env.insert(v.section('=', 0, 0), v.section('=', 1));
    return env;
}

int lines(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return 0;
    return f.readAll().count('\n');
}

}  // namespace

class TestStudyCli : public QObject {
    Q_OBJECT
private slots:
    void badInput_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("expected");
        QTest::newRow("zero step") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=0.5:1:0"} << "STEP is zero";
        QTest::newRow("empty range") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=0.9:0.5:0.1"} << "wrong sign";
        QTest::newRow("unknown parameter") << QStringList{"sweep", "harmonic", "--param", "vspc.alfa=0.5"} << "unknown parameter 'vspc.alfa'";
        QTest::newRow("bad distribution") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=normal(0.8)", "--samples", "3"} << "takes two numbers";
        QTest::newRow("no samples") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=uniform(0.6,0.9)"} << "--samples";
        QTest::newRow("bad shard") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=0.5", "--shard", "0/2"} << "--shard '0/2'";
        QTest::newRow("unwritable csv") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=0.5", "--csv", "/nonexistent-dir/x.csv"} << "--csv '/nonexistent-dir/x.csv': cannot write in directory '/nonexistent-dir'";
        QTest::newRow("out is a directory") << QStringList{"sweep", "harmonic", "--param", "vspc.alpha=0.5", "--out", "/tmp"} << "--out '/tmp' is a directory";
        QTest::newRow("merge csv unwritable") << QStringList{"merge", "/nonexistent-a.json", "--csv", "/nonexistent-dir/m.csv"} << "--csv '/nonexistent-dir/m.csv': cannot write in directory";
        QTest::newRow("bad record path") << QStringList{"run", "harmonic", "--record", "/nonexistent-dir/x.mat"} << "does not exist";
        QTest::newRow("bad record extension") << QStringList{"run", "harmonic", "--record", "x.h5"} << ".csv or .mat";
        QTest::newRow("bad profile") << QStringList{"run", "harmonic", "--profile", "ideal"} << "allowed: reference, nonideal";
        QTest::newRow("replay missing") << QStringList{"replay", "/nonexistent-dir/x.csv"} << "no such recording";
    }
    void badInput() {
        QFETCH(QStringList, args);
        QFETCH(QString, expected);
        const Result r = cli(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(expected.toUtf8()), r.err.constData());
        QVERIFY(r.out.isEmpty());  // refused before any work
    }

    // --shard slurm[/N] with bad or missing array variables: exit 2 naming the variable, its
    // value and what is allowed, before any work.
    void slurmShardBadEnvironment_data() {
        QTest::addColumn<QString>("shard");
        QTest::addColumn<QStringList>("vars");
        QTest::addColumn<QString>("expected");
        const QStringList ok{"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_MIN=0", "SLURM_ARRAY_TASK_MAX=3",
                             "SLURM_ARRAY_TASK_COUNT=4"};
        QTest::newRow("not in an array job") << "slurm" << QStringList{}
            << "--shard slurm: SLURM_ARRAY_TASK_ID is not set (run inside a Slurm array job, sbatch --array=0-3)";
        QTest::newRow("no count") << "slurm" << ok.mid(0, 3) << "--shard slurm: SLURM_ARRAY_TASK_COUNT is not set";
        QTest::newRow("no min") << "slurm" << QStringList{ok[0], ok[2], ok[3]} << "SLURM_ARRAY_TASK_MIN is not set";
        QTest::newRow("id not a number") << "slurm" << QStringList{"SLURM_ARRAY_TASK_ID=x1"} + ok.mid(1)
            << "--shard slurm: SLURM_ARRAY_TASK_ID = 'x1' is not a number";
        QTest::newRow("id empty") << "slurm" << QStringList{"SLURM_ARRAY_TASK_ID="} + ok.mid(1)
            << "SLURM_ARRAY_TASK_ID = '' is not a number";
        QTest::newRow("negative id") << "slurm" << QStringList{"SLURM_ARRAY_TASK_ID=-1"} + ok.mid(1)
            << "SLURM_ARRAY_TASK_ID = '-1' is out of range; allowed [0, 4e+06]";
        QTest::newRow("count too large") << "slurm" << ok.mid(0, 3) + QStringList{"SLURM_ARRAY_TASK_COUNT=20000"}
            << "SLURM_ARRAY_TASK_COUNT = '20000' is out of range; allowed [1, 10000]";
        QTest::newRow("id outside min..max") << "slurm" << QStringList{"SLURM_ARRAY_TASK_ID=7"} + ok.mid(1)
            << "SLURM_ARRAY_TASK_ID = '7' is out of range; allowed [0, 3]";
        QTest::newRow("array 1,3") << "slurm"
            << QStringList{"SLURM_ARRAY_TASK_ID=3", "SLURM_ARRAY_TASK_MIN=1", "SLURM_ARRAY_TASK_MAX=3",
                           "SLURM_ARRAY_TASK_COUNT=2"}
            << "task ids 1..3 are not one contiguous range of SLURM_ARRAY_TASK_COUNT = 2 tasks";
        QTest::newRow("slurm/N without id") << "slurm/4" << QStringList{}
            << "--shard slurm/4: SLURM_ARRAY_TASK_ID is not set";
        QTest::newRow("slurm/N id = N") << "slurm/4" << QStringList{"SLURM_ARRAY_TASK_ID=4"}
            << "SLURM_ARRAY_TASK_ID = '4' is out of range; allowed [0, 3] (with slurm/N the array task ids 0..N-1 are shards 1..N)";
        QTest::newRow("slurm/0") << "slurm/0" << ok << "--shard slurm/0: N = '0' is out of range; allowed [1, 10000]";
        QTest::newRow("slurm/2.5") << "slurm/2.5" << ok << "--shard slurm/2.5: N = '2.5' is not a whole number";
        QTest::newRow("slurm/") << "slurm/" << ok << "--shard slurm/: N = '' is not a number";
    }
    void slurmShardBadEnvironment() {
        QFETCH(QString, shard);
        QFETCH(QStringList, vars);
        QFETCH(QString, expected);
        const Result r = ehss::test::runCli({"sweep", "harmonic", "--param", "vspc.alpha=0.5", "--shard", shard},
                                            slurmEnv(vars));
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(expected.toUtf8()), r.err.constData());
        QVERIFY(r.out.isEmpty());
    }

    // Each Slurm form selects shard 2 of 4: the same document as --shard 2/4.
    void slurmShardIsTheArrayTask_data() {
        QTest::addColumn<QString>("shard");
        QTest::addColumn<QStringList>("vars");
        QTest::newRow("array 0-3") << "slurm"
            << QStringList{"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_MIN=0", "SLURM_ARRAY_TASK_MAX=3",
                           "SLURM_ARRAY_TASK_COUNT=4"};
        QTest::newRow("array 1-4") << "slurm"
            << QStringList{"SLURM_ARRAY_TASK_ID=2", "SLURM_ARRAY_TASK_MIN=1", "SLURM_ARRAY_TASK_MAX=4",
                           "SLURM_ARRAY_TASK_COUNT=4"};
        QTest::newRow("resubmitted task 1 of 0-3") << "slurm/4"
            << QStringList{"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_MIN=1", "SLURM_ARRAY_TASK_MAX=1",
                           "SLURM_ARRAY_TASK_COUNT=1"};
        QTest::newRow("resubmitted tasks 1,3 of 0-3") << "slurm/4"
            << QStringList{"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_MIN=1", "SLURM_ARRAY_TASK_MAX=3",
                           "SLURM_ARRAY_TASK_COUNT=2"};
    }
    void slurmShardIsTheArrayTask() {
        QFETCH(QString, shard);
        QFETCH(QStringList, vars);
        const QStringList base{"sweep", "harmonic", "--param", "vspc.alpha=0.6:0.95:0.05", "--supply", "vspc",
                               "--jobs", "1", "--json", "--shard"};
        const Result want = ehss::test::runCli(base + QStringList{"2/4"}, slurmEnv({}));
        QCOMPARE(want.exitCode, 0);
        const Result got = ehss::test::runCli(base + QStringList{shard}, slurmEnv(vars));
        QCOMPARE(got.exitCode, 0);
        QVERIFY2(got.err.contains(QString("--shard %1: shard 2/4").arg(shard).toUtf8()), got.err.constData());
        const auto a = nlohmann::json::parse(want.out.toStdString());
        const auto b = nlohmann::json::parse(got.out.toStdString());
        QCOMPARE(b["shard"]["index"].get<int>(), 2);
        QCOMPARE(b["shard"]["count"].get<int>(), 4);
        QCOMPARE(b["points"].size(), std::size_t{2});  // indices 1 and 5 of the 8 points
        QVERIFY(a["points"] == b["points"]);
    }

    void shardsMergeToTheFullStudy() {
        QTemporaryDir dir;
        const QStringList base{"sweep", "alpha-study", "--param", "vspc.alpha=0.6,0.8,1.0", "--supply", "load_sensing",
                               "--set", "plant.mass=15", "--json"};
        const Result full = cli(base + QStringList{"--jobs", "2"});
        QCOMPARE(full.exitCode, 0);
        QStringList files;
        for (int i = 1; i <= 2; ++i) {
            const Result s = cli(base + QStringList{"--jobs", "1", "--shard", QString("%1/2").arg(i)});
            QCOMPARE(s.exitCode, 0);
            const QString f = dir.filePath(QString("s%1.json").arg(i));
            QFile out(f);
            QVERIFY(out.open(QIODevice::WriteOnly));
            out.write(s.out);
            files << f;
        }
        const Result m = cli(QStringList{"merge"} + files + QStringList{"--json"});
        QCOMPARE(m.exitCode, 0);
        const auto a = nlohmann::json::parse(full.out.toStdString());
        const auto b = nlohmann::json::parse(m.out.toStdString());
        QVERIFY(a["points"] == b["points"]);
        QVERIFY(a["pareto"] == b["pareto"]);
        const Result partial = cli({"merge", files[0]});
        QCOMPARE(partial.exitCode, 1);
        QVERIFY(partial.err.contains("missing"));
    }

    // SIGINT after the first finished point: no new point starts, the finished ones are in the
    // CSV and the JSON (bounded waits only).
    void interruptedSweepKeepsFinishedPoints() {
        QTemporaryDir dir;
        const QString csv = dir.filePath("i.csv"), json = dir.filePath("i.json");
        QProcess p;
        p.start(QStringLiteral(EHSS_CLI_PATH),
                {"sweep", "harmonic", "--param", "vspc.alpha=0.5:1.0:0.01", "--jobs", "1", "--csv", csv, "--out", json});
        QVERIFY(p.waitForStarted(10000));
        for (int i = 0; i < 600 && lines(csv) < 2; ++i) QTest::qWait(50);  // header + one point
        QVERIFY(lines(csv) >= 2);
        ::kill(static_cast<pid_t>(p.processId()), SIGINT);
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitCode(), 130);
        const auto doc = nlohmann::json::parse(QFile(json).exists() ? [&] {
            QFile f(json);
            f.open(QIODevice::ReadOnly);
            return f.readAll().toStdString();
        }() : std::string("{}"));
        QVERIFY(doc.value("interrupted", false));
        const auto finished = doc["points"].size();
        QVERIFY(finished >= 1 && finished < 51);
        QCOMPARE(doc["missing"].size(), 51 - finished);
        QCOMPARE(static_cast<std::size_t>(lines(csv)), 1 + finished);
    }

    void recordReplayAndPaper() {
        QTemporaryDir dir;
        const QString mat = dir.filePath("run.mat");
        const Result r = cli({"run", "harmonic", "--profile", "nonideal", "--record", mat, "--json"});
        QCOMPARE(r.exitCode, 0);
        const auto run = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(run["profile"].get<std::string>(), std::string("nonideal"));
        const Result rep = cli({"replay", mat, "--json"});
        QCOMPARE(rep.exitCode, 0);
        const auto j = nlohmann::json::parse(rep.out.toStdString());
        QVERIFY(j["complete"].get<bool>());
        // Replay of the recorded ps trace vs the runner's paper-style figure: 0.5 % (tick
        // trapezoid vs exact quadrature).
        const double v = j["paper_style"]["vspc_J"].get<double>(), v0 = run["paper_style"]["vspc_J"].get<double>();
        QVERIFY2(std::abs(v - v0) < 5e-3 * v0, qPrintable(QString("%1 vs %2").arg(v).arg(v0)));
        const Result paper = cli({"paper", "--json"});
        QCOMPARE(paper.exitCode, 0);
        const auto pj = nlohmann::json::parse(paper.out.toStdString());
        QVERIFY(pj["figures"].size() > 10);
        for (const auto& f : pj["figures"]) {
            // Every disagreement carries a reason.
            if (!f["agrees_reference"].get<bool>() || !f["agrees_nonideal"].get<bool>()) QVERIFY(f.contains("reason"));
        }
    }
};

QTEST_GUILESS_MAIN(TestStudyCli)
#include "tst_study_cli.moc"
