// The Slurm scripts of packaging/slurm end to end on a single-node Slurm this test starts on
// the machine itself (SlurmCluster.h): submit-study.sh submits a 4-task array sweep of harmonic
// over vspc.alpha (8 points, vspc lane) and the merge job after it, and the merged study.json
// equals `ehss-cli sweep` of the same arguments run here, point for point. Then one shard file
// is deleted and `submit-study.sh --resubmit` re-runs that array index alone and merges again:
// the same study, the other shards untouched. A study whose tasks fail leaves no shard file (not
// even a partial one) and its merge job is cancelled. A daemon that does not start, a job that
// fails or a wait that runs out (60 s of Slurm time in all) fails the test with the daemons'
// logs and the jobs' output; the daemons are stopped at the end whatever happened.
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QMap>
#include <QtTest>

#include <algorithm>
#include <memory>

#include <nlohmann/json.hpp>

#include "SlurmCluster.h"

using ehss::clustertest::Command;
using ehss::clustertest::fileTail;
using ehss::clustertest::runCommand;
using ehss::clustertest::SlurmCluster;

namespace {

const QString kCli = QStringLiteral(EHSS_CLI_PATH);
const QString kSubmit = QStringLiteral(EHSS_SLURM_SCRIPTS_DIR "/submit-study.sh");
// 8 points, 2 per task; the vspc lane only, so a point takes a few tens of milliseconds.
const QStringList kSweepArgs{"--param", "vspc.alpha=0.6:0.95:0.05", "--supply", "vspc"};
constexpr int kTasks = 4;

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// "sweep_job=12\nmerge_job=13\n" -> {sweep_job: 12, merge_job: 13}
QMap<QString, QString> keyValues(const QString& out) {
    QMap<QString, QString> m;
    for (const QString& line : out.split('\n', Qt::SkipEmptyParts)) {
        if (line.contains('='))
            m[line.section('=', 0, 0).trimmed()] = line.section('=', 1).trimmed();
    }
    return m;
}

// Every job's output in OUTDIR/logs, for a failure message.
QString jobLogs(const QString& outdir) {
    QString text;
    const QDir d(outdir + "/logs");
    for (const QString& f : d.entryList(QDir::Files, QDir::Name)) {
        text += "\n----- " + d.filePath(f) + "\n" + fileTail(d.filePath(f), 3000);
    }
    return text.isEmpty() ? "\n(no job output in " + d.path() + ")" : text;
}

bool active(const QString& state) {
    return state == "PENDING" || state == "RUNNING" || state == "CONFIGURING" ||
           state == "COMPLETING";
}

}  // namespace

class TestSlurmStudy : public QObject {
    Q_OBJECT

    std::unique_ptr<SlurmCluster> cluster_;
    QTemporaryDir work_;
    nlohmann::json local_;
    qint64 slurmBudgetMs_ = 60000;  // for every job wait together

    QString failure(const QString& what, const QString& outdir) const {
        return what + "\n===== job output" + jobLogs(outdir) + "\n===== daemon logs" +
               cluster_->logs();
    }

    Command submit(const QStringList& args) {
        const Command c =
            runCommand("/bin/bash", QStringList{kSubmit} + args, cluster_->environment(), 60000);
        const auto kv = keyValues(c.out);
        for (const char* k : {"sweep_job", "merge_job"}) {
            if (kv.contains(k)) cluster_->track(kv[k]);
        }
        return c;
    }

    // Waits until OUTDIR/study.json is there and the jobs have ended (a job still COMPLETING
    // after its output is written counts as queued for --resubmit); "" or what went wrong.
    QString waitForStudy(const QString& outdir, const QString& sweepJob, const QString& mergeJob) {
        QElapsedTimer t;
        t.start();
        const QString study = outdir + "/study.json";
        QString why = "no " + study + " and its jobs ended within the 60 s Slurm time budget";
        while (t.elapsed() < slurmBudgetMs_) {
            const QStringList merge = cluster_->jobStates(mergeJob);
            const QStringList states = cluster_->jobStates(sweepJob) + merge;
            const bool ended = std::none_of(states.begin(), states.end(), active);
            const bool done = QFile::exists(study);
            if (done && ended) {
                why.clear();
                break;
            }
            if (!done && !merge.isEmpty() && !active(merge.front()) && !QFile::exists(study)) {
                why = "merge job " + mergeJob + " ended " + merge.front() + " without " + study;
                break;
            }
            QThread::msleep(200);
        }
        slurmBudgetMs_ -= t.elapsed();
        qInfo("%s: %.1f s of Slurm time", qPrintable(outdir),
              static_cast<double>(t.elapsed()) / 1e3);
        return why.isEmpty() ? "" : failure(why, outdir);
    }

    // The merged study against the local sweep: "" or the first difference.
    QString compareWithLocal(const QString& outdir) const {
        nlohmann::json merged;
        try {
            merged = nlohmann::json::parse(readAll(outdir + "/study.json").toStdString());
        } catch (const std::exception& e) {
            return failure(QString("study.json is not JSON: ") + e.what(), outdir);
        }
        if (merged["points"].size() != 8) {
            return failure(
                QString("study.json has %1 points, expected 8").arg(merged["points"].size()),
                outdir);
        }
        if (!merged["missing"].empty())
            return failure(
                "study.json misses points " + QString::fromStdString(merged["missing"].dump()),
                outdir);
        for (const char* k :
             {"points", "pareto", "sweep", "experiment", "controller", "profile", "parameters"}) {
            if (merged[k] != local_[k])
                return failure(QString("study.json's '%1' differs from the local sweep's").arg(k),
                               outdir);
        }
        return "";
    }

private slots:
    void initTestCase() {
        const Command local =
            runCommand(kCli, QStringList{"sweep", "harmonic"} + kSweepArgs + QStringList{"--json"},
                       QProcessEnvironment::systemEnvironment(), 120000);
        QVERIFY2(local.exitCode == 0, qPrintable(local.err));
        local_ = nlohmann::json::parse(local.out.toStdString());
        QCOMPARE(local_["points"].size(), std::size_t{8});
        QVERIFY(work_.isValid());
        QElapsedTimer t;
        t.start();
        cluster_ = std::make_unique<SlurmCluster>();
        const QString error = cluster_->start(30000);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        qInfo("single-node Slurm on %s up (node idle) in %.1f s", qPrintable(cluster_->host()),
              static_cast<double>(t.elapsed()) / 1e3);
    }

    void studyEqualsLocalSweep() {
        const QString outdir = work_.filePath("study");
        const Command c = submit(QStringList{"--outdir", outdir, "--tasks", QString::number(kTasks),
                                             "--cli", kCli, "harmonic"} +
                                 kSweepArgs);
        QVERIFY2(c.exitCode == 0, qPrintable(failure("submit-study.sh failed: " + c.err, outdir)));
        const auto kv = keyValues(c.out);
        QVERIFY2(kv.contains("sweep_job") && kv.contains("merge_job"), qPrintable(c.out + c.err));
        const QString error = waitForStudy(outdir, kv["sweep_job"], kv["merge_job"]);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        QCOMPARE(cluster_->jobStates(kv["sweep_job"]), QStringList(kTasks, "COMPLETED"));
        QCOMPARE(cluster_->jobStates(kv["merge_job"]), QStringList{"COMPLETED"});
        for (int i = 0; i < kTasks; ++i) {
            const auto shard = nlohmann::json::parse(
                readAll(outdir + QString("/shard-%1.json").arg(i)).toStdString());
            QCOMPARE(shard["shard"]["index"].get<int>(), i + 1);
            QCOMPARE(shard["shard"]["count"].get<int>(), kTasks);
        }
        const QString diff = compareWithLocal(outdir);
        QVERIFY2(diff.isEmpty(), qPrintable(diff));
        QVERIFY(QFile::exists(outdir + "/study.csv"));
    }

    // A lost shard (a failed or deleted task's): --resubmit runs that array index alone.
    void resubmitCompletesTheStudy() {
        const QString outdir = work_.filePath("study");
        QVERIFY2(QFile::exists(outdir + "/study.json"), "needs the study of studyEqualsLocalSweep");
        QMap<int, QByteArray> before;
        for (int i = 0; i < kTasks; ++i)
            before[i] = readAll(outdir + QString("/shard-%1.json").arg(i));
        QVERIFY(QFile::remove(outdir + "/shard-2.json"));
        QVERIFY(QFile::remove(outdir + "/study.json"));
        const Command c = submit({"--resubmit", "--outdir", outdir});
        QVERIFY2(c.exitCode == 0,
                 qPrintable(failure("submit-study.sh --resubmit failed: " + c.err, outdir)));
        QVERIFY2(c.err.contains("1 of 4 shard files missing (array indices 2)"), qPrintable(c.err));
        const auto kv = keyValues(c.out);
        QVERIFY2(kv.contains("sweep_job") && kv.contains("merge_job"), qPrintable(c.out + c.err));
        const QString error = waitForStudy(outdir, kv["sweep_job"], kv["merge_job"]);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        // One task, index 2; the other shards are the files of the first submission.
        QCOMPARE(cluster_->jobStates(kv["sweep_job"]), QStringList{"COMPLETED"});
        QCOMPARE(cluster_->jobStates(kv["merge_job"]), QStringList{"COMPLETED"});
        QCOMPARE(QDir(outdir + "/logs").entryList({"sweep-" + kv["sweep_job"] + "_*.out"}),
                 QStringList{"sweep-" + kv["sweep_job"] + "_2.out"});
        for (int i = 0; i < kTasks; ++i) {
            QVERIFY2(readAll(outdir + QString("/shard-%1.json").arg(i)) == before[i],
                     qPrintable(QString::number(i)));
        }
        const QString diff = compareWithLocal(outdir);
        QVERIFY2(diff.isEmpty(), qPrintable(diff));
        // Complete now: nothing to re-submit.
        const Command again = submit({"--resubmit", "--outdir", outdir});
        QVERIFY2(again.exitCode == 0, qPrintable(again.err));
        QVERIFY2(again.err.contains("nothing to re-submit"), qPrintable(again.err));
    }

    // Tasks whose sweep fails (CVODE limited to one internal step cannot finish a tick: every
    // point fails, and the sweep prints its document, then exits 1): no shard file, no temporary
    // file left, the merge job cancelled.
    void failedTasksLeaveNoShard() {
        const QString outdir = work_.filePath("failing");
        const Command c =
            submit(QStringList{"--outdir", outdir, "--tasks", "2", "--cli", kCli, "harmonic"} +
                   kSweepArgs + QStringList{"--integrator", "cvode", "--max-steps", "1"});
        QVERIFY2(c.exitCode == 0, qPrintable(failure("submit-study.sh failed: " + c.err, outdir)));
        const auto kv = keyValues(c.out);
        QVERIFY2(kv.contains("sweep_job") && kv.contains("merge_job"), qPrintable(c.out + c.err));
        QElapsedTimer t;
        t.start();
        QStringList tasks, merge;
        while (t.elapsed() < slurmBudgetMs_) {
            tasks = cluster_->jobStates(kv["sweep_job"]);
            merge = cluster_->jobStates(kv["merge_job"]);
            if (tasks.size() == 2 && !active(tasks[0]) && !active(tasks[1]) && !merge.isEmpty() &&
                !active(merge[0])) {
                break;
            }
            QThread::msleep(200);
        }
        slurmBudgetMs_ -= t.elapsed();
        qInfo("failing study: %.1f s of Slurm time", static_cast<double>(t.elapsed()) / 1e3);
        const QString states = "tasks " + tasks.join(',') + ", merge " + merge.join(',');
        QVERIFY2(tasks == QStringList(2, "FAILED"), qPrintable(failure(states, outdir)));
        QVERIFY2(merge == QStringList{"CANCELLED"}, qPrintable(failure(states, outdir)));
        const QStringList left = QDir(outdir).entryList(QDir::Files | QDir::Hidden);
        QCOMPARE(left, (QStringList{"study.args", "study.jobs", "study.sbatch-opts"}));
        QVERIFY2(jobLogs(outdir).contains("failed"), qPrintable(jobLogs(outdir)));
    }

    void cleanupTestCase() {
        QElapsedTimer t;
        t.start();
        cluster_.reset();
        qInfo("daemons stopped in %.1f s", static_cast<double>(t.elapsed()) / 1e3);
    }
};

QTEST_GUILESS_MAIN(TestSlurmStudy)
#include "tst_slurm_study.moc"
