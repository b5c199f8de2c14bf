// The GUI on the hardware backend, end to end against ehss-virtual-rig on loopback: the rig
// connection dialog (host, port, unit id, reply timeout, register map; Check and OK refuse a
// bad map), then a live run over Modbus whose samples track and whose status bar shows the
// fieldbus figures. Offscreen; every wait bounded. EHSS_SHOT_DIR=DIR saves the dialog and the
// window during the run as PNGs.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QtTest>

#include <QProgressBar>
#include <QStatusBar>
#include <QTimer>

#include <algorithm>
#include <cmath>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include "EnergyPanel.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "io/Recorder.h"
#include "io/Recording.h"
#include "RigConnectionDialog.h"
#include "RigTestSupport.h"
#include "RunBanner.h"
#include "ChartsPanel.h"
#include "plot/Plot.h"

using namespace ehss;
using namespace ehss::rigtest;

namespace {
// A window on a rig, its settings and recordings in a temporary folder, the hardware start
// confirmed (the session's question answered).
struct RigWindow {
    QTemporaryDir dir;
    QSettings settings{dir.filePath("settings.ini"), QSettings::IniFormat};
    ui::MainWindow w{&settings};
    explicit RigWindow(ServerProcess& rig) {
        settings.setValue("recordings/folder", dir.filePath("recordings"));
        w.setDiscardOnClose(true);
        w.show();
        if (!w.setBackendUrl(QString::fromStdString(rig.url()))) qFatal("backend refused");
        w.confirmHardwareStart();
    }
};
}  // namespace

class TestUiRig : public QObject {
    Q_OBJECT
private slots:
    // A rig that accepts the connection and never answers (a listening socket nobody reads):
    // the start connects on a worker thread, so a timer on the GUI thread keeps firing while
    // it is under way; the busy indicator shows, Start is disabled, and when the activation
    // gives up (its 3 s connect timeout) the start is refused with a message, nothing changed.
    void blackholedRigLeavesTheGuiResponsive() {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        QVERIFY(fd >= 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        socklen_t len = sizeof a;
        QVERIFY(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::listen(fd, 4) == 0);
        QVERIFY(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0);
        const QString url = QString("modbus://127.0.0.1:%1").arg(ntohs(a.sin_port));
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        settings.setValue("recordings/folder", dir.filePath("recordings"));
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.show();
        QVERIFY(w.setBackendUrl(url));
        w.confirmHardwareStart();
        int beatsWhileConnecting = 0;
        QTimer beat;
        beat.setInterval(10);
        connect(&beat, &QTimer::timeout, this, [&] { beatsWhileConnecting += w.bridge()->isStarting() ? 1 : 0; });
        beat.start();
        QVERIFY(w.startRun());  // under way, not blocking
        QVERIFY(w.bridge()->isStarting());
        QVERIFY(!w.bridge()->isActive());
        QVERIFY(!w.findChild<QAction*>("actionStart")->isEnabled());
        auto* busy = w.findChild<QProgressBar*>("connectingProgress");
        QVERIFY(busy && busy->isVisible());
        QVERIFY2(w.statusBar()->currentMessage().contains("Connecting to " + url), qPrintable(w.statusBar()->currentMessage()));
        QTRY_VERIFY_WITH_TIMEOUT(w.findChild<QMessageBox*>("errorDialog") != nullptr, 20000);
        QVERIFY(!w.bridge()->isStarting());
        QVERIFY(!w.bridge()->isActive());
        QVERIFY(!w.bridge()->hasRun());  // nothing of a run was kept
        // A GUI thread blocked in the connect would never see the start under way.
        QVERIFY2(beatsWhileConnecting >= 5, qPrintable(QString::number(beatsWhileConnecting)));
        QVERIFY(!busy->isVisible());
        QVERIFY(w.findChild<QAction*>("actionStart")->isEnabled());
        const QString refusal = w.findChild<QMessageBox*>("errorDialog")->text();
        QVERIFY2(refusal.count("activation failed") == 1 && refusal.count(url) == 1, qPrintable(refusal));  // once each
        QVERIFY(w.eventLogLines().join("\n").contains("start refused"));
        // The recording opened before the connect held nothing: it is not left behind.
        QVERIFY(QDir(dir.filePath("recordings")).exists());
        QVERIFY2(QDir(dir.filePath("recordings")).entryList(QDir::Files).isEmpty(),
                 qPrintable(QDir(dir.filePath("recordings")).entryList(QDir::Files).join(", ")));
        ::close(fd);
    }

    void connectionDialogThenLiveRunOverModbus() {
        auto rigProc = startRig({"--supply", "load_sensing"});
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        settings.setValue("recordings/folder", dir.filePath("recordings"));  // made by the start
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.show();
        QVERIFY(w.setBackendUrl(QString::fromStdString(rigProc.url())));

        // The dialog opens on the current host and port.
        ui::RigConnectionDialog* d = w.openRigConnectionDialog();
        QVERIFY(d && d->isVisible());
        QCOMPARE(d->findChild<QLineEdit*>("rigHost")->text(), QString("127.0.0.1"));
        QCOMPARE(d->findChild<QSpinBox*>("rigPort")->value(), rigProc.port());
        auto* map = d->findChild<QLineEdit*>("rigRegisterMap");
        auto* result = d->findChild<QLabel*>("rigCheckResult");
        // A register map that does not exist: Check names it, OK keeps the dialog open.
        map->setText(dir.filePath("missing-map.json"));
        d->findChild<QPushButton*>("rigCheck")->click();
        QVERIFY2(result->text().contains("missing-map.json"), qPrintable(result->text()));
        d->accept();
        QVERIFY(d->isVisible());
        QVERIFY(w.rigConnection().registerMapFile.empty());
        // The shipped virtual-rig map, unit id 1, 50 ms: valid, applied on OK.
        const QString shipped = QStringLiteral(EHSS_SOURCE_DIR "/resources/register-maps/virtual-rig.json");
        map->setText(shipped);
        d->findChild<QSpinBox*>("rigUnitId")->setValue(1);
        d->findChild<QSpinBox*>("rigTimeout")->setValue(50);
        d->findChild<QPushButton*>("rigCheck")->click();
        QVERIFY2(result->text().contains("valid"), qPrintable(result->text()));
        const QString shots = qEnvironmentVariable("EHSS_SHOT_DIR");  // optional: images to look at
        if (!shots.isEmpty()) QVERIFY(d->grab().save(shots + "/rig-connection-dialog.png"));
        QPointer<ui::RigConnectionDialog> guard(d);
        d->accept();
        QTRY_VERIFY_WITH_TIMEOUT(guard.isNull(), 2000);  // closed and deleted
        QCOMPARE(QString::fromStdString(w.rigConnection().registerMapFile), shipped);
        QCOMPARE(w.rigConnection().unitId, 1);
        QCOMPARE(w.rigConnection().replyTimeout_s, 0.05);
        QCOMPARE(w.backendUrl(), QString::fromStdString(rigProc.url()));
        QVERIFY(w.findChild<QLabel*>("statusBackend")->text().contains(QString::fromStdString(rigProc.url())));
        QVERIFY(w.findChild<QLabel*>("statusBackend")->toolTip().contains("virtual-rig.json"));

        // The first hardware start of the session asks, naming the rig; Start on the rig starts.
        QVERIFY(!w.startRun());
        QTRY_VERIFY(w.findChild<QMessageBox*>("hardwareStartDialog") != nullptr);
        auto* ask = w.findChild<QMessageBox*>("hardwareStartDialog");
        QVERIFY2(ask->text().contains(QString::fromStdString(rigProc.url())) && ask->text().contains("x_d(0) = 50.0 mm"),
                 qPrintable(ask->text()));
        QVERIFY(!w.bridge()->isActive());
        ask->findChild<QPushButton*>("hardwareStartButton")->click();
        QTRY_VERIFY(w.bridge()->isActive());
        QVERIFY(w.startRun());  // already running: no second question
        QVERIFY(w.findChild<QMessageBox*>("hardwareStartDialog") == nullptr ||
                !w.findChild<QMessageBox*>("hardwareStartDialog")->isVisible());
        QElapsedTimer t;
        t.start();
        while (w.bridge()->samplesDrained() < 1500 && t.elapsed() < 15000) QTest::qWait(50);
        QVERIFY2(w.bridge()->samplesDrained() >= 1500, qPrintable(QString::number(w.bridge()->samplesDrained())));
        QVERIFY2(!w.bridge()->interlockTripped(), qPrintable(w.bridge()->interlockCause()));
        rig::LinkStats link;
        QVERIFY(w.bridge()->linkStats(link));
        QVERIFY(link.transactions >= 1500);
        QTest::qWait(300);  // a status refresh
        const QString loop = w.findChild<QLabel*>("statusLoop")->text();
        QVERIFY2(loop.contains("modbus") && loop.contains("transactions") && loop.contains("round trip"),
                 qPrintable(loop));
        if (!shots.isEmpty()) QVERIFY(w.grab().save(shots + "/rig-live-run.png"));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
        // The recorded samples track the harmonic (the rig's own plant, 16-bit sensors).
        const session::SampleStore& store = w.store();
        QCOMPARE(store.laneCount(), 1);
        QCOMPARE(store.laneSupply(0), int(model::SupplyKind::LoadSensing));
        double maxErr = 0.0;
        const auto& samples = store.lane(0);
        const std::size_t n = samples.size();
        for (const auto& s : samples) maxErr = std::max(maxErr, std::fabs(s.xd_m - s.x_m));
        qInfo("GUI over Modbus: %zu samples, max |e| %.3f mm, %llu transactions, round trip p99 %.3f ms", n,
              maxErr * 1e3, static_cast<unsigned long long>(link.transactions), link.roundTripP99_s * 1e3);
        QVERIFY(n >= 1500);
        QVERIFY2(maxErr < 5e-3, qPrintable(QString::number(maxErr)));

        // Every rig run is recorded at full rate on disk: a complete recording of every tick
        // the store saw, named in the event log, and the run counts as saved.
        QVERIFY(!w.runs().empty());
        const session::RunRecord* run = &w.runs().at(w.runs().size() - 1);
        QVERIFY(!run->recordingPath.empty());
        QVERIFY2(QString::fromStdString(run->recordingPath).startsWith(dir.filePath("recordings")),
                 run->recordingPath.c_str());
        std::size_t rows = 0;
        double lastT = -1e9;
        const auto rec = io::readRecording(run->recordingPath, [&](const std::vector<std::string>&, const double* row) {
            ++rows;
            lastT = row[0];
        });
        QVERIFY(rec.complete);
        QCOMPARE(rec.info.supplies.size(), std::size_t{1});
        QCOMPARE(rec.info.supplies[0], model::SupplyKind::LoadSensing);
        QCOMPARE(rows, n);  // the short run fits the store's full-resolution window
        QCOMPARE(lastT, samples.back().t_s);
        QVERIFY(!w.hasUnsavedRecording());
        QVERIFY2(w.eventLogLines().join("\n").contains("recorded " + QString::number(rows) + " rows"),
                 qPrintable(w.eventLogLines().join("\n")));
    }

    // A rig resting at 300 mm: the run approaches x_d(0) = 50 mm first (banner, state, shaded
    // on the charts, in the event log); the rig dies during the approach: the trip banner names
    // the communication loss with its time, the state says TRIPPED, the charts shade it and the
    // event log has it. EHSS_SHOT_DIR saves both moments.
    // Issue 20 item 11, the live Session path in the GUI: the rig run's recording fails (its
    // file capped by a file size limit on this process, SIGXFSZ ignored as ehss-lab does:
    // write() fails with EFBIG, errno 27). stop (the setup's default): the run trips at once,
    // the banner and the event log naming the file and errno, the safe output latched.
    // continue: a warning banner and event, and the run goes on, not tripped.
    void recordingFailureTripsOrWarns_data() {
        QTest::addColumn<int>("policy");
        QTest::newRow("stop") << int(session::RecordingFailure::Stop);
        QTest::newRow("continue") << int(session::RecordingFailure::Continue);
    }
    void recordingFailureTripsOrWarns() {
        QFETCH(int, policy);
        auto rigProc = startRigOnTime({"--supply", "load_sensing"});
        RigWindow rw(rigProc);
        ui::MainWindow& w = rw.w;
        QVERIFY(giveSlack(w));  // a cause and a flow are checked, not timing (RigTestSupport.h)
        auto* box = w.findChild<QComboBox*>("recordFailureBox");
        QVERIFY(box && box->isVisibleTo(&w));  // a rig's setup shows it
        QCOMPARE(box->currentData().toInt(), int(session::RecordingFailure::Stop));  // the default
        box->setCurrentIndex(box->findData(policy));
        // 450 kB: the MAT header and about 2 s of rows (0.19 MB/s); the settings file is tiny.
        io::ignoreFileSizeSignal();
        rlimit old{};
        QVERIFY(::getrlimit(RLIMIT_FSIZE, &old) == 0);
        const rlimit cap{450 * 1024, old.rlim_max};
        QVERIFY(::setrlimit(RLIMIT_FSIZE, &cap) == 0);
        struct Restore {
            rlimit lim;
            ~Restore() { ::setrlimit(RLIMIT_FSIZE, &lim); }
        } restore{old};
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->isActive(), 10000);
        const std::string path = w.bridge()->session()->request().recordPath;
        auto* banner = w.banner();
        if (policy == int(session::RecordingFailure::Stop)) {
            QTRY_VERIFY_WITH_TIMEOUT(banner->tripShown(), 15000);
            QVERIFY2(banner->text().contains("SAFETY TRIP") && banner->text().contains("recording failed: ") &&
                         banner->text().contains(QString::fromStdString(path)) &&
                         banner->text().contains("File too large (errno 27)"),
                     qPrintable(banner->text()));
            QVERIFY(w.bridge()->interlockTripped());
            const QString log = w.eventLogLines().join("\n");
            QVERIFY2(log.contains("safety trip: recording failed: " + QString::fromStdString(path)), qPrintable(log));
            w.stopRun();
            QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
            // The run failed, and says why.
            QVERIFY(w.bridge()->result() && !w.bridge()->result()->ok);
            QVERIFY2(w.lastError().contains("errno 27"), qPrintable(w.lastError()));
        } else {
            QTRY_VERIFY_WITH_TIMEOUT(banner->warningShown(), 15000);
            QVERIFY2(banner->text().contains("WARNING: recording failed: ") &&
                         banner->text().contains(QString::fromStdString(path)) &&
                         banner->text().contains("errno 27") && banner->text().contains("the run goes on unrecorded"),
                     qPrintable(banner->text()));
            QVERIFY(!banner->tripShown());
            const std::uint64_t at = w.bridge()->samplesDrained();
            QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->samplesDrained() > at + 1000, 5000);  // the run goes on
            QVERIFY2(!w.bridge()->interlockTripped(), qPrintable(w.bridge()->interlockCause()));
            QVERIFY(w.bridge()->isActive());
            const QString log = w.eventLogLines().join("\n");
            QVERIFY2(log.contains("recording failed: " + QString::fromStdString(path)), qPrintable(log));
            w.stopRun();
            QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
            QVERIFY(banner->warningShown());  // until the next run
        }
        // What was recorded before the failure reads back: the chunked MAT file, incomplete.
        std::size_t rows = 0;
        const auto rec = io::readRecording(path, [&](const std::vector<std::string>&, const double*) { ++rows; });
        QVERIFY(!rec.complete);
        QVERIFY2(rows >= 500, qPrintable(QString::number(rows)));
    }

    void approachThenTripBannerOnALostRig() {
        auto rigProc = startRig({"--supply", "load_sensing", "--initial-position-mm", "300"});
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.resize(1280, 800);
        w.show();
        QVERIFY(w.setBackendUrl(QString::fromStdString(rigProc.url())));
        w.confirmHardwareStart();
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        auto* banner = w.banner();
        QTRY_VERIFY_WITH_TIMEOUT(banner->text().contains("Approach: moving to x_d(0) = 50.0 mm"), 5000);
        QVERIFY(!banner->tripShown());
        QTRY_VERIFY_WITH_TIMEOUT(w.findChild<QLabel*>("statusState")->toolTip().contains("approach") ||
                                     w.findChild<QLabel*>("statusState")->text().contains("approach"),
                                 3000);
        QTest::qWait(1500);  // 1.5 s of the 9.7 s approach
        w.redrawNow();
        const auto approachBands = w.charts()->bands();
        QVERIFY(std::any_of(approachBands.begin(), approachBands.end(),
                            [](const ui::PlotBand& b) { return b.label == "approach"; }));
        const QString shots = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!shots.isEmpty()) QVERIFY(w.grab().save(shots + "/rig-approach.png"));
        QVERIFY(w.eventLogLines().join("\n").contains("approach: moving to x_d(0)"));
        const double movedTo = w.store().lane(0).back().x_m;
        QVERIFY2(movedTo < 0.297, qPrintable(QString::number(movedTo)));  // on its way down (quintic: ~8 mm by 1.5 s)
        rigProc.kill();
        QTRY_VERIFY_WITH_TIMEOUT(banner->tripShown(), 5000);
        QVERIFY2(banner->text().contains("SAFETY TRIP at t = -") && banner->text().contains(": communication loss: 3") &&
                     banner->text().contains("Re-arm"),
                 qPrintable(banner->text()));
        QVERIFY(banner->findChild<QPushButton*>("runBannerRearm")->isVisible());
        QTRY_VERIFY(w.findChild<QLabel*>("statusState")->toolTip().contains("TRIPPED"));
        const QString log = w.eventLogLines().join("\n");
        QVERIFY2(log.contains("communication loss: 3 consecutive failed transactions"), qPrintable(log));
        QTest::qWait(300);
        w.redrawNow();
        // Shaded from the trip on, though the lost rig sent no sample after it.
        const auto tripBands = w.charts()->bands();
        QVERIFY(std::any_of(tripBands.begin(), tripBands.end(),
                            [](const ui::PlotBand& b) { return b.label == "tripped" && b.x1 >= b.x0; }));
        if (!shots.isEmpty()) QVERIFY(w.grab().save(shots + "/rig-trip-banner.png"));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
        QVERIFY(banner->tripShown());  // stays until re-armed or a new run starts
    }

    // Esc while the rig connects (it answers its first request only after 2 s): the e-stop is
    // the pending run's, not the last one's; activation then ends in Tripped, the rig never
    // sees an enabled or non-zero command, Stop ends the run incomplete, Re-arm clears the
    // banner and "TRIPPED", and a new run may start.
    void emergencyStopWhileConnectingLatches() {
        auto rigProc = startRig({"--first-reply-delay-ms", "2000", "--initial-position-mm", "300"});
        RigWindow rw(rigProc);
        ui::MainWindow& w = rw.w;
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QVERIFY(w.bridge()->isStarting());
        QCOMPARE(w.bridge()->runState(), session::RunState::Connecting);
        QTest::qWait(300);
        w.findChild<QAction*>("actionEmergencyStop")->trigger();
        QVERIFY2(w.eventLogLines().join("\n").contains("emergency stop while connecting"),
                 qPrintable(w.eventLogLines().join("\n")));
        QVERIFY(w.bridge()->isStarting());  // still connecting: nothing was activated yet
        QTRY_COMPARE_WITH_TIMEOUT(w.bridge()->runState(), session::RunState::Tripped, 10000);
        QTRY_VERIFY(w.banner()->tripShown());
        QVERIFY2(w.banner()->text().contains("emergency stop"), qPrintable(w.banner()->text()));
        QTest::qWait(500);  // the loop holds the safe output
        QCOMPARE(w.bridge()->runState(), session::RunState::Tripped);
        for (const auto& smp : w.store().lane(0)) {
            QCOMPARE(smp.u_V, 0.0);
            QCOMPARE(smp.urv_V, 0.0);
        }
        QVERIFY2(!rigProc.output().contains("first enabled or non-zero command"), qPrintable(rigProc.output()));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
        QCOMPARE(w.bridge()->runState(), session::RunState::FinishedIncomplete);
        QVERIFY(w.banner()->tripShown());  // latched until acknowledged
        QVERIFY(w.findChild<QLabel*>("statusState")->toolTip().contains("TRIPPED"));
        QVERIFY(!w.findChild<QAction*>("actionStart")->isEnabled());  // re-arm first
        w.findChild<QAction*>("actionRearm")->trigger();
        QVERIFY(!w.banner()->tripShown());
        QTRY_VERIFY(!w.findChild<QLabel*>("statusState")->toolTip().contains("TRIPPED"));
        QVERIFY(w.findChild<QAction*>("actionStart")->isEnabled());
        QVERIFY2(!rigProc.output().contains("first enabled or non-zero command"), qPrintable(rigProc.output()));
        QVERIFY(w.shownRun() && w.shownRun()->result && !w.shownRun()->result->complete);
    }

    // A trip ends the run as a run: the experiment clock and the charts stop at the trip, a
    // later loss of the rig is still reported, Resume is refused with the reason.
    void tripStopsTheClockAndLaterFaultsAreReported() {
        auto rigProc = startRig({"--supply", "load_sensing"});
        RigWindow rw(rigProc);
        ui::MainWindow& w = rw.w;
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QTRY_COMPARE_WITH_TIMEOUT(w.bridge()->runState(), session::RunState::Running, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->status().experimentTime_s > 1.0, 10000);
        w.pauseRun();
        QTRY_COMPARE(w.bridge()->runState(), session::RunState::Holding);
        w.findChild<QAction*>("actionEmergencyStop")->trigger();
        QCOMPARE(w.bridge()->runState(), session::RunState::Tripped);
        QTRY_VERIFY(w.bridge()->status().phase == experiment::RunPhase::Tripped);
        w.startRun();  // Resume: refused, the run has ended
        QCOMPARE(w.bridge()->runState(), session::RunState::Tripped);
        const QString refused = w.eventLogLines().join("\n");
        QVERIFY2(refused.contains("refused") && !refused.contains("resume: resumed"), qPrintable(refused));
        w.bridge()->drain();
        const double tTrip = w.bridge()->status().experimentTime_s;
        const std::size_t samples = w.store().lane(0).size();
        QTest::qWait(600);
        w.bridge()->drain();
        QCOMPARE(w.bridge()->status().experimentTime_s, tTrip);  // the clock stands still
        QCOMPARE(w.store().lane(0).size(), samples);            // and the charts get nothing
        rigProc.kill();
        QTRY_VERIFY_WITH_TIMEOUT(w.eventLogLines().join("\n").contains("communication loss"), 5000);
        QVERIFY(w.eventLogLines().join("\n").contains("(while tripped)"));
        w.findChild<QAction*>("actionRearm")->trigger();  // acknowledges: the run ends incomplete
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
        QCOMPARE(w.bridge()->runState(), session::RunState::FinishedIncomplete);
        QVERIFY(!w.banner()->tripShown());
        QVERIFY(w.shownRun()->result && !w.shownRun()->result->complete);
        QVERIFY2(w.energy()->coverage().contains("INCOMPLETE"), qPrintable(w.energy()->coverage()));
    }

    // Internal leakage x8 from 2 s: the shadow twin names it (p1 and p2 closer than the twin)
    // before the following error trips; the trip banner names the twin's diagnosis as the
    // likely cause, beside the trip's own cause.
    void twinAlarmBeforeATripIsItsLikelyCause() {
        auto rigProc = startRig({"--supply", "load_sensing", "--plant-fault", "leakage:8@2"});
        RigWindow rw(rigProc);
        ui::MainWindow& w = rw.w;
        QVERIFY(w.findChild<QCheckBox*>("twinBox")->isChecked());  // on for a rig
        QVERIFY2(w.startRun(), qPrintable(w.lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(w.banner()->tripShown(), 20000);
        const QString log = w.eventLogLines().join("\n");
        const QString banner = w.banner()->text();
        QVERIFY2(log.contains(" · twin: "), qPrintable(log));  // the twin's alarm came first
        QVERIFY2(banner.contains("following error"), qPrintable(banner));
        QVERIFY2(banner.contains("Likely cause: ") && banner.contains("shadow twin") && banner.contains("leakage"),
                 qPrintable(banner + "\n" + log));
        w.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 5000);
    }

    void badConnectionRefused() {
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        session::RigConnection c;
        c.unitId = 256;
        QVERIFY(!w.setRigConnection(c));
        QVERIFY2(w.lastError().contains("unit id = 256") && w.lastError().contains("[0, 255]"),
                 qPrintable(w.lastError()));
        c.unitId = -1;
        c.replyTimeout_s = 0.0;
        QVERIFY(!w.setRigConnection(c));
        QVERIFY2(w.lastError().contains("reply timeout = 0 ms") && w.lastError().contains("[1, 1000] ms"),
                 qPrintable(w.lastError()));
        QVERIFY(w.rigConnection() == session::RigConnection{});  // nothing applied
    }
};

QTEST_MAIN(TestUiRig)
#include "tst_ui_rig.moc"
