// ehss-cli end to end: exit codes (0 ok, 2 bad usage or input, 1 run failure), the JSON
// report, and error messages that name the field, value, unit and range.
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <QFile>

#include <sys/stat.h>

#include "CliProcess.h"
#include "ScopedTmpfs.h"

#include <nlohmann/json.hpp>

namespace {

using Result = ehss::test::CliResult;
Result cli(const QStringList& args) { return ehss::test::runCli(args); }

}  // namespace

class TestCli : public QObject {
    Q_OBJECT
private slots:
    void runHarmonicJson() {
        const Result r = cli({"run", "harmonic", "--json"});
        QCOMPARE(r.exitCode, 0);
        const auto j = nlohmann::json::parse(r.out.toStdString());  // exactly one object
        QCOMPARE(j["experiment"].get<std::string>(), std::string("harmonic"));
        QCOMPARE(j["controller"].get<std::string>(), std::string("absmc"));
        QCOMPARE(j["duration_s"].get<double>(), 15.0);
        for (const char* s : {"fixed", "vspc", "load_sensing"}) {
            QVERIFY(j["supplies"][s]["energy_J"].get<double>() > 0);
            QVERIFY(j["supplies"][s]["max_abs_error_m"].get<double>() < 2e-3);
        }
        QVERIFY(std::abs(j["paper_style"]["fixed_J"].get<double>() - 20e3) < 1e-6);
        QVERIFY(j["solver"]["steps"].get<long>() > 0);
    }

    void setAndSupplyOptions() {
        const Result r = cli({"run", "multistep", "--supply", "load_sensing", "--controller", "pid",
                              "--set", "vspc.alpha=0.7", "--json", "--integrator", "cvode"});
        QCOMPARE(r.exitCode, 0);
        const auto j = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(j["alpha"].get<double>(), 0.7);
        QCOMPARE(j["supplies"].size(), std::size_t(1));
        QCOMPARE(j["integrator"].get<std::string>(), std::string("cvode"));
    }

    void listShowsEveryParameter() {
        const Result r = cli({"list"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains("vspc.alpha"));
        QVERIFY(r.out.contains("[0.05, 1]"));
        QVERIFY(r.out.contains("harmonic-alpha-0.7"));
    }

    void badInput_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("code");
        QTest::addColumn<QString>("message");
        QTest::newRow("no command") << QStringList{} << 2 << "usage";
        QTest::newRow("unknown command") << QStringList{"fly"} << 2 << "unknown command 'fly'";
        QTest::newRow("unknown experiment") << QStringList{"run", "sine"} << 2 << "unknown experiment 'sine'";
        QTest::newRow("out of range") << QStringList{"run", "harmonic", "--set", "vspc.alpha=2"} << 2
                                      << "'vspc.alpha' = 2 is out of range; allowed range [0.05, 1]";
        QTest::newRow("overflowing parameter") << QStringList{"run", "harmonic", "--set", "vspc.alpha=1e999"} << 2
                                               << "parameter 'vspc.alpha' = '1e999' is out of range; expected a number in [0.05, 1]";
        QTest::newRow("unknown parameter") << QStringList{"run", "harmonic", "--set", "alpha=0.5"} << 2
                                           << "unknown parameter 'alpha' (did you mean 'vspc.alpha'?)";
        QTest::newRow("unknown controller") << QStringList{"run", "harmonic", "--controller", "lqr"} << 2
                                            << "allowed: absmc, smc, pid";
        QTest::newRow("bad substeps") << QStringList{"run", "harmonic", "--rk4-substeps", "0"} << 2
                                      << "--rk4-substeps = '0'";
        QTest::newRow("missing value") << QStringList{"run", "harmonic", "--set"} << 2 << "needs a value";
        QTest::newRow("unknown option") << QStringList{"run", "harmonic", "--fast"} << 2 << "unknown option '--fast'";
        QTest::newRow("bad unit id") << QStringList{"run", "harmonic", "--backend", "modbus://127.0.0.1:1", "--unit-id", "256"}
                                     << 2 << "--unit-id = '256' is out of range; allowed [0, 255]";
        QTest::newRow("fractional unit id") << QStringList{"run", "harmonic", "--unit-id", "1.5"} << 2
                                            << "--unit-id = '1.5' is not a whole number; allowed [0, 255]";
        QTest::newRow("overflowing number") << QStringList{"run", "harmonic", "--unit-id", "1e999"} << 2
                                            << "--unit-id = '1e999' is out of range; allowed [0, 255]";
        QTest::newRow("nan number") << QStringList{"run", "harmonic", "--unit-id", "nan"} << 2
                                    << "--unit-id = 'nan' is out of range; allowed [0, 255]";
        QTest::newRow("trailing garbage") << QStringList{"run", "harmonic", "--unit-id", "7x"} << 2
                                          << "--unit-id = '7x' is not a number";
        QTest::newRow("missing params file") << QStringList{"run", "harmonic", "--params", "/nonexistent/p.json"} << 2
                                             << "cannot open the parameter file for reading: No such file or directory";
    }
    void badInput() {
        QFETCH(QStringList, args);
        QFETCH(int, code);
        QFETCH(QString, message);
        const Result r = cli(args);
        QCOMPARE(r.exitCode, code);
        QVERIFY2(QString(r.err).contains(message), r.err.constData());
        QVERIFY(r.out.isEmpty() || args.isEmpty());
    }

    // Every file the CLI reads: a bad one exits 2 with the file, the key or position and the
    // problem; never a raw library message, never a crash (50,000 levels of nesting).
    void badFiles_data() {
        QTest::addColumn<QString>("name");     // created in a temporary directory
        QTest::addColumn<QByteArray>("text");  // "<dir>": name is a directory; "<zero>": a link to /dev/zero
        QTest::addColumn<QStringList>("args");  // "%1": the path of name
        QTest::addColumn<QString>("message");
        const QByteArray deep = QByteArray("{\"a\":").repeated(50000) + "1" + QByteArray("}").repeated(50000);
        const QByteArray shard = R"({"sweep": {"total_points": 1}, "points": [%1]})";
        auto withPoint = [&](const char* p) { return QByteArray(shard).replace("%1", p); };
        const QStringList run{"run", "%1"}, params{"run", "harmonic", "--params", "%1"}, merge{"merge", "%1"};
        QTest::newRow("experiment number overflow") << "e.json" << QByteArray(R"({"reference": {"type": "harmonic", "offset_m": 1e999}})")
                                                    << run << "line 1, column 48: number '1e999' does not fit a double";
        QTest::newRow("experiment id not a string") << "e.json" << QByteArray(R"({"id": 5, "reference": {"type": "harmonic"}})")
                                                    << run << "'id' must be a string, got number 5";
        QTest::newRow("experiment title not a string") << "e.json" << QByteArray(R"({"title": [1], "reference": {"type": "harmonic"}})")
                                                       << run << "'title' must be a string, got array [1]";
        QTest::newRow("reference type not a string") << "e.json" << QByteArray(R"({"reference": {"type": 3}})")
                                                     << run << "reference: 'type' must be a string, got number 3";
        QTest::newRow("reference id not a string") << "e.json" << QByteArray(R"({"reference": {"type": "builtin", "id": 3}})")
                                                   << run << "reference: 'id' must be a string, got number 3";
        QTest::newRow("reference file not a string") << "e.json" << QByteArray(R"({"reference": {"type": "csv", "file": true}})")
                                                     << run << "reference: 'file' must be a string, got boolean true";
        QTest::newRow("returning a string") << "e.json" << QByteArray(R"({"reference": {"type": "ramp", "returning": "yes"}})")
                                            << run << "reference: 'returning' must be true or false, got string \"yes\"";
        QTest::newRow("experiment is a directory") << "d.json" << QByteArray("<dir>") << run
                                                   << "cannot read the experiment file: it is a directory";
        QTest::newRow("experiment 50000 deep") << "e.json" << deep << run << "line 1, column 321: nesting deeper than 64 levels";
        QTest::newRow("experiment parameters too deep") << "e.json"
            << QByteArray(R"({"reference": {"type": "harmonic"}, "parameters": {"a": {"b": {"c": {"d": {"e": 1}}}}}})")
            << run << "parameters: parameter object 'a.b.c.d' is nested 5 levels deep";
        QTest::newRow("experiment long value capped") << "e.json"
            << QByteArray(R"({"reference": {"type": "harmonic", "offset_m": ")") + QByteArray(8000, 'x') + "\"}}" << run
            << "'offset_m' must be a number, got \"" + QString(79, 'x') + "...";
        QTest::newRow("csv past the duration cap") << "t.csv" << QByteArray("0,0\n1,0.1\n2,0.2\n1e9,0.3\n") << run
                                                   << "duration (the last sample time) = 1e+09 s is out of range (0, 86400] s";
        QTest::newRow("params number overflow") << "p.json" << QByteArray(R"({"vspc.alpha": 1e999})") << params
                                                << "line 1, column 16: number '1e999' does not fit a double";
        QTest::newRow("params is a directory") << "p.json" << QByteArray("<dir>") << params
                                               << "cannot read the parameter file: it is a directory";
        QTest::newRow("params 50000 deep") << "p.json" << deep << params << "nesting deeper than 64 levels";
        QTest::newRow("shard number overflow") << "s.json" << withPoint(R"({"index": 0, "x": -1e400})") << merge
                                               << "number '-1e400' does not fit a double";
        QTest::newRow("shard point not an object") << "s.json" << withPoint("5") << merge
                                                   << "/points/0 must be an object, got number 5";
        QTest::newRow("shard ok not a boolean") << "s.json" << withPoint(R"({"index": 0, "ok": "yes"})") << merge
                                                << "/points/0/ok must be true or false, got string \"yes\"";
        QTest::newRow("shard index not a number") << "s.json" << withPoint(R"({"index": "0"})") << merge
                                                  << "/points/0/index must be a whole number >= 0, got string \"0\"";
        QTest::newRow("shard interrupted not a boolean") << "s.json"
            << QByteArray(R"({"sweep": {"total_points": 1}, "points": [], "interrupted": 1})") << merge
            << "/interrupted must be true or false, got number 1";
        const QStringList setup{"run", "--setup", "%1"};
        QTest::newRow("setup unknown key") << "s.json" << QByteArray(R"({"controler": "pid"})") << setup
                                           << "unknown key 'controler'";
        QTest::newRow("setup is a directory") << "s.json" << QByteArray("<dir>") << setup
                                              << "cannot read the setup file: it is a directory";
        QTest::newRow("setup 50000 deep") << "s.json" << deep << setup << "nesting deeper than 64 levels";
        QTest::newRow("setup number overflow") << "s.json" << QByteArray(R"({"speed": 1e999})") << setup
                                               << "line 1, column 11: number '1e999' does not fit a double";
        QTest::newRow("setup speed not a number") << "s.json" << QByteArray(R"({"speed": "fast"})") << setup
                                                  << "key 'speed' must be a number, got \"fast\"";
        QTest::newRow("setup bad backend") << "s.json" << QByteArray("{\"backend\": \"tcp://rig:502\"}") << setup
                                           << "backend 'tcp://rig:502': unknown scheme 'tcp'";
        QTest::newRow("setup bad parameter") << "s.json" << QByteArray(R"({"parameters": {"vspc.alpha": 7}})") << setup
                                             << "vspc.alpha";
        QTest::newRow("shard is a directory") << "s.json" << QByteArray("<dir>") << merge
                                              << "cannot read the sweep document: it is a directory";
        // A file without end (a link to a device): refused before it is read, not read until
        // memory runs out (issue 20 item 15: anything that is not a regular file).
        QTest::newRow("params is /dev/zero") << "z.json" << QByteArray("<zero>") << params
                                             << "cannot read the parameter file: it is a character device, not a regular file";
        QTest::newRow("csv recording is /dev/zero") << "z.csv" << QByteArray("<zero>") << QStringList{"replay", "%1"}
                                                    << "cannot read the recording: it is a character device, not a regular file";
        QTest::newRow("mat recording is /dev/zero") << "z.mat" << QByteArray("<zero>") << QStringList{"replay", "%1"}
                                                    << "cannot read the recording: it is a character device, not a regular file";
    }
    void badFiles() {
        QFETCH(QString, name);
        QFETCH(QByteArray, text);
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath(name);
        if (text == "<dir>") {
            QVERIFY(QDir().mkdir(path));
        } else if (text == "<zero>") {
            QVERIFY(QFile::link("/dev/zero", path));
        } else {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(text);
        }
        args.replaceInStrings("%1", path);
        const Result r = cli(args);
        QCOMPARE(r.exitCode, 2);
        const QString err = QString::fromUtf8(r.err);
        QVERIFY2(err.contains(path + ": ") && err.contains(message), r.err.constData());
        QVERIFY2(!err.contains("json.exception") && err.size() < 600, r.err.constData());
    }

    // Issue 20 item 15: a named pipe blocked open() for ever (no writer ever comes). Every file
    // the CLI reads or records is refused with exit 2 unless it is a regular file (or, for
    // --record, a new path); each row would hang without the check (killed after 2 min: -1).
    void namedPipesAreRefused_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QStringList>("args");  // "%1": the pipe
        QTest::addColumn<QString>("message");   // "%1": the pipe
        QTest::newRow("--record") << "r.csv" << QStringList{"run", "harmonic", "--record", "%1"}
                                  << "--record '%1' is a named pipe (FIFO), not a regular file";
        QTest::newRow("--record .mat") << "r.mat" << QStringList{"run", "harmonic", "--record", "%1"}
                                       << "--record '%1' is a named pipe (FIFO), not a regular file";
        QTest::newRow("replay input") << "r.csv" << QStringList{"replay", "%1"}
                                      << "%1: cannot read the recording: it is a named pipe (FIFO), not a regular file";
        QTest::newRow("reference CSV") << "t.csv" << QStringList{"run", "%1"}
                                       << "%1: cannot read the CSV reference file: it is a named pipe (FIFO)";
        QTest::newRow("--params") << "p.json" << QStringList{"run", "harmonic", "--params", "%1"}
                                  << "%1: cannot read the parameter file: it is a named pipe (FIFO)";
    }
    void namedPipesAreRefused() {
        QFETCH(QString, name);
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath(name);
        QCOMPARE(::mkfifo(path.toLocal8Bit().constData(), 0600), 0);
        args.replaceInStrings("%1", path);
        QElapsedTimer clock;
        clock.start();
        const Result r = cli(args);
        qInfo("exit %d after %lld ms", r.exitCode, static_cast<long long>(clock.elapsed()));
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(QString::fromUtf8(r.err).contains(message.arg(path)), r.err.constData());
        QVERIFY(QFileInfo(path).exists() && !QFileInfo(path).isFile());  // the pipe is left alone
    }

    // A setup saved by ehss-lab runs the run it describes: the same figures as the equivalent
    // plain run; options given with it override it.
    void runSetupMatchesPlainRun() {
        QTemporaryDir dir;
        const QString path = dir.filePath("setup.json");
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"format": "ehss-lab-setup", "version": 1,)"
                R"("experiment": {"reference": {"type": "builtin", "id": "multistep"}},)"
                R"("controller": "pid", "supplies": ["load_sensing", "vspc"], "profile": "reference",)"
                R"("backend": "sim", "rig": {"register_map": "", "reply_timeout_ms": 20, "unit_id": -1},)"
                R"("speed": 1, "parameters": {"vspc.alpha": 0.7, "supply.p_fix": 4500000}, "events": []})");
        f.close();
        const Result s = cli({"run", "--setup", path, "--json"});
        QCOMPARE(s.exitCode, 0);
        const Result p = cli({"run", "multistep", "--controller", "pid", "--supply", "load_sensing", "--json",
                              "--set", "vspc.alpha=0.7"});
        QCOMPARE(p.exitCode, 0);
        auto js = nlohmann::json::parse(s.out.toStdString()), jp = nlohmann::json::parse(p.out.toStdString());
        QCOMPARE(js["supplies"].size(), std::size_t{2});
        QCOMPARE(js["supplies"]["load_sensing"].dump(), jp["supplies"]["load_sensing"].dump());
        QCOMPARE(js["alpha"].get<double>(), 0.7);
        QCOMPARE(js["controller"].get<std::string>(), std::string("pid"));
        QCOMPARE(js["duration_s"].get<double>(), jp["duration_s"].get<double>());
        // Options override the setup: the controller, the supplies, then each --set on its parameters.
        const Result o = cli({"run", "--setup", path, "--json", "--controller", "absmc", "--supply", "fixed",
                              "--set", "vspc.alpha=0.5"});
        QCOMPARE(o.exitCode, 0);
        const auto jo = nlohmann::json::parse(o.out.toStdString());
        QCOMPARE(jo["controller"].get<std::string>(), std::string("absmc"));
        QCOMPARE(jo["supplies"].size(), std::size_t{1});
        QVERIFY(jo["supplies"].contains("fixed"));
        QCOMPARE(jo["alpha"].get<double>(), 0.5);
        // An experiment and a setup together are refused.
        const Result both = cli({"run", "harmonic", "--setup", path});
        QCOMPARE(both.exitCode, 2);
        QVERIFY2(both.err.contains("not both"), both.err.constData());
    }

    void unknownCommandListsEveryCommand() {
        const Result r = cli({"fly"});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("unknown command 'fly'; allowed: list, run, bench, sweep, merge, replay, fit, "
                                "twin-baseline, paper, --help, --version"),
                 r.err.constData());
        const Result h = cli({"--help"});  // the same table
        for (const char* c : {"list", "run", "bench", "sweep", "merge", "replay", "paper"}) {
            QVERIFY2(h.out.contains(QByteArray("\n  ") + c + " "), c);
        }
    }

    // --json prints exactly one object also when the rig cannot be activated (nothing listens
    // on port 1): ok = false with the error, exit 1.
    void hardwareActivationFailureJson() {
        const Result r = cli({"run", "harmonic", "--backend", "modbus://127.0.0.1:1", "--json", "--no-rt"});
        QCOMPARE(r.exitCode, 1);
        const auto j = nlohmann::json::parse(r.out.toStdString());  // throws unless exactly one object
        QVERIFY(j.is_object());
        QCOMPARE(j["ok"].get<bool>(), false);
        QVERIFY2(j["error"].get<std::string>().find("127.0.0.1") != std::string::npos, r.out.constData());
        QVERIFY(r.err.contains("run failed"));
    }

    void runFailureExitsOne() {
        // CVODE allowed one internal step per tick gives up at once: a run failure, exit 1,
        // with the time and state in the message.
        const Result r = cli({"run", "harmonic", "--integrator", "cvode", "--max-steps", "1"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("run failed") && r.err.contains("CV_TOO_MUCH_WORK") && r.err.contains("t = "),
                 r.err.constData());
    }


    // A recording on a full disk (a real one: a small tmpfs, ScopedTmpfs.h) fails the run: exit
    // 1, the run's JSON still printed with the reason from errno in "recording.error", and a
    // MAT file that fills the disk while consolidating keeps its complete chunked form.
    void recordOnFullDisk_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("size");
        QTest::newRow("mat, 200 kB: chunks fail") << "x.mat" << "200k";
        QTest::newRow("csv, 200 kB: rows fail") << "x.csv" << "200k";
        QTest::newRow("mat, 12 MB: consolidation fails") << "x.mat" << "12m";
    }
    void recordOnFullDisk() {
        QFETCH(QString, file);
        QFETCH(QString, size);
        QTemporaryDir dir;
        const ehss::test::ScopedTmpfs disk(dir.path().toStdString(), size.toStdString());
        QVERIFY2(disk.mounted(), disk.error().c_str());
        const QString path = dir.filePath(file);
        const Result r = cli({"run", "harmonic", "--record", path, "--json"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("No space left on device") && r.err.contains(path.toUtf8()), r.err.constData());
        const auto j = nlohmann::json::parse(r.out.toStdString());
        const std::string error = j["recording"]["error"].get<std::string>();
        QVERIFY2(error.find("No space left on device") != std::string::npos, error.c_str());
        QCOMPARE(j["experiment"].get<std::string>(), std::string("harmonic"));
        QVERIFY(!QFile::exists(path + ".tmp"));
        if (size == "12m") {
            // Never replaced by a truncated consolidation: the chunked file replays whole.
            QVERIFY2(error.find("chunked recording") != std::string::npos, error.c_str());
            const Result rep = cli({"replay", path, "--json"});
            QCOMPARE(rep.exitCode, 0);
            const auto rj = nlohmann::json::parse(rep.out.toStdString());
            QCOMPARE(rj["complete"].get<bool>(), false);
            QCOMPARE(rj["rows"].get<int>(), 15000);
        } else if (file.endsWith(".csv")) {
            // The rows that fitted, without the "# end" trailer: incomplete, not "complete".
            const Result rep = cli({"replay", path, "--json"});
            QCOMPARE(rep.exitCode, 0);
            const auto rj = nlohmann::json::parse(rep.out.toStdString());
            QCOMPARE(rj["complete"].get<bool>(), false);
            QVERIFY(rj["rows"].get<int>() > 0 && rj["rows"].get<int>() < 15000);
        } else {
            // Cut back to what was written whole: the header, no rows (not a 0-byte file).
            const Result rep = cli({"replay", path});
            QCOMPARE(rep.exitCode, 2);
            QVERIFY2(rep.err.contains(path.toUtf8()), rep.err.constData());
        }
    }

    // A recording that fails without root (issue 20 item 11): the file capped by a file size
    // limit (EFBIG, errno 27). stop (the default): the batch run ends at the next tick, failed,
    // the error naming the file and errno; continue: it runs to its end after a warning event,
    // and fails all the same (ok false, exit 1). The CSV keeps its header and whole rows.
    void recordUnderFileSizeLimit_data() {
        QTest::addColumn<QString>("policy");
        QTest::newRow("stop") << "stop";
        QTest::newRow("continue") << "continue";
    }
    void recordUnderFileSizeLimit() {
        QFETCH(QString, policy);
        QTemporaryDir dir;
        const QString path = dir.filePath("capped.csv");
        // 400 kB: the header and about 1.5 s of three lanes' rows.
        const Result r = ehss::test::runCli({"run", "harmonic", "--record", path, "--on-record-failure", policy, "--json"},
                                            QProcessEnvironment::systemEnvironment(), 400 * 1024);
        QCOMPARE(r.exitCode, 1);
        const auto j = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(j["ok"].get<bool>(), false);
        const std::string error = j["error"].get<std::string>();
        QVERIFY2(error.rfind("recording failed: " + path.toStdString() + ": ", 0) == 0 &&
                     error.find("File too large (errno 27)") != std::string::npos,
                 error.c_str());
        QCOMPARE(j["recording"]["on_failure"].get<std::string>(), policy.toStdString());
        QVERIFY2(r.err.contains(path.toUtf8()) && r.err.contains("errno 27"), r.err.constData());
        std::string kinds;
        for (const auto& e : j["events"]) kinds += e["kind"].get<std::string>() + " ";
        if (policy == "stop") {
            QVERIFY2(j["duration_s"].get<double>() < 14.0, j.dump().substr(0, 300).c_str());  // not 15 s
            QCOMPARE(j["state"].get<std::string>(), std::string("finished_incomplete"));
            QVERIFY2(kinds.find("failure") != std::string::npos, kinds.c_str());
        } else {
            QCOMPARE(j["state"].get<std::string>(), std::string("finished_complete"));
            QVERIFY2(kinds.find("warning") != std::string::npos, kinds.c_str());
        }
        const Result rep = cli({"replay", path, "--json"});
        QCOMPARE(rep.exitCode, 0);
        const auto rj = nlohmann::json::parse(rep.out.toStdString());
        QCOMPARE(rj["complete"].get<bool>(), false);
        QVERIFY(rj["rows"].get<int>() > 100);
    }

    // A recording whose header lists no supplies: a clear error (exit 2), not SIGSEGV.
    void replayHeaderWithoutSupplies() {
        QTemporaryDir dir;
        const QString path = dir.filePath("none.csv");
        {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("# {\"format\": \"ehss-lab recording 1\", \"sample_time_s\": 0.001, \"supplies\": [],\n"
                    "#  \"parameters\": {}}\nt_s,xd_m,xd_dot_m_s\n0,0,0\n0.001,0,0\n# end: 2 rows\n");
        }
        const Result r = cli({"replay", path});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(path.toUtf8()) && r.err.contains("lists no supply"), r.err.constData());
    }

    void versionAndHelp() {
        const Result v = cli({"--version"});
        QCOMPARE(v.exitCode, 0);
        QVERIFY(v.out.startsWith("ehss-cli " EHSS_VERSION_STRING));
        const Result h = cli({"run", "--help"});
        QCOMPARE(h.exitCode, 0);
        QVERIFY(h.out.contains("--integrator"));
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
