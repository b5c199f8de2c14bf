#pragma once
// Helpers of the rig tests: an ehss-virtual-rig (or any server script) child process on a free
// loopback port, and a monitoring Modbus connection. Every wait is bounded.
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QString>
#include <QStringList>
#include <QThread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <modbus.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ehss::rigtest {

inline QString rigPath() { return QStringLiteral(EHSS_BINARY_DIR "/app/virtual-rig/ehss-virtual-rig"); }
inline QString cliPath() { return QStringLiteral(EHSS_BINARY_DIR "/app/cli/ehss-cli"); }

// Slack for a rig run whose test checks a cause, a fit or a flow rather than timing, so that a
// loaded machine (two busy processes beside the test, freezes of about 100 ms a few times a
// minute) does not end it on a timing interlock: ehss-cli's reply timeout 200 ms (not 20), the
// loop-overload limit 90 % of the ticks of a second skipped (not 25 %); the virtual rig's
// heartbeat watchdog 1 s (not 100 ms). Timing itself is the benchmarks' (tests/bench).
constexpr double kSlackReplyTimeout_s = 0.2;
constexpr double kSlackOverloadFraction = 0.9;
inline QStringList rigSlackArgs() { return {"--watchdog-ms", "1000"}; }
inline bool realtimeGranted();
// ehss-cli run's: the slack, and --no-rt unless realtimeGranted() (startRigOnTime says why).
inline QStringList cliSlackArgs() {
    QStringList a{"--reply-timeout-ms", QString::number(kSlackReplyTimeout_s * 1e3), "--set",
                  QStringLiteral("safety.overload_fraction=%1").arg(kSlackOverloadFraction)};
    if (!realtimeGranted()) a << "--no-rt";
    return a;
}
// The same slack for the GUI on a rig (Window: ui::MainWindow), set as an operator would: the
// connection's reply timeout, the overload limit among the parameters.
template <class Window>
bool giveSlack(Window& w) {
    auto connection = w.rigConnection();
    connection.replyTimeout_s = kSlackReplyTimeout_s;
    return w.setRigConnection(connection) &&
           w.applyFittedParameters({{"safety.overload_fraction", kSlackOverloadFraction}},
                                   "test: slack for a busy machine");
}

// The paper's harmonic cut to `seconds`, as an experiment file "harmonic-Ns.json" in dir.
inline QString shortHarmonicFile(const QString& dir, int seconds) {
    const QString path = dir + QStringLiteral("/harmonic-%1s.json").arg(seconds);
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly)) throw std::runtime_error("cannot write " + path.toStdString());
    f.write(QStringLiteral(R"({"id": "harmonic-%1s", "title": "harmonic, %1 s", "duration_s": %1,
        "reference": {"type": "builtin", "id": "harmonic"}})")
                .arg(seconds)
                .toUtf8());
    return path;
}

// A child process that announces its port on stdout ("listening on HOST:PORT" or "port N").
class ServerProcess {
public:
    ServerProcess(const QString& program, const QStringList& args, int timeoutMs = 10000) {
        proc_.setProgram(program);
        proc_.setArguments(args);
        proc_.setProcessChannelMode(QProcess::SeparateChannels);
        proc_.start();
        if (!proc_.waitForStarted(timeoutMs)) throw std::runtime_error("cannot start " + program.toStdString());
        const QRegularExpression re(QStringLiteral("(?:listening on [^:\\s]+:|port )(\\d+)"));
        QElapsedTimer t;
        t.start();
        while (port_ == 0 && t.elapsed() < timeoutMs) {
            proc_.waitForReadyRead(100);
            out_ += QString::fromUtf8(proc_.readAllStandardOutput());
            const auto m = re.match(out_);
            if (m.hasMatch()) port_ = m.captured(1).toInt();
            if (proc_.state() == QProcess::NotRunning) break;
        }
        if (port_ == 0) {
            throw std::runtime_error("no port announced by " + program.toStdString() + ": " + out_.toStdString() +
                                     QString::fromUtf8(proc_.readAllStandardError()).toStdString());
        }
        // Some servers announce the port before they accept: wait until a connect succeeds.
        while (!accepts() && t.elapsed() < timeoutMs) QThread::msleep(20);
    }
    bool accepts() const {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons(static_cast<std::uint16_t>(port_));
        const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
        ::close(fd);
        return ok;
    }
    ~ServerProcess() { kill(); }
    int port() const { return port_; }
    std::string url() const { return "modbus://127.0.0.1:" + std::to_string(port_); }
    QString output() {
        if (proc_.state() == QProcess::Running) proc_.waitForReadyRead(10);  // no event loop here
        out_ += QString::fromUtf8(proc_.readAllStandardOutput());
        return out_;
    }
    void kill() {
        if (proc_.state() != QProcess::NotRunning) {
            proc_.kill();
            proc_.waitForFinished(5000);
        }
    }
    QProcess& process() { return proc_; }

private:
    QProcess proc_;
    QString out_;
    int port_ = 0;
};

inline ServerProcess startRig(QStringList extra = {}) {
    QStringList args{QStringLiteral("--listen"), QStringLiteral("127.0.0.1:0")};
    args += extra;
    return ServerProcess(rigPath(), args);
}

// Whether this machine grants SCHED_FIFO to the tests' processes (root, or an RLIMIT_RTPRIO of
// at least 80, the console loop's priority) and has chrt (util-linux).
inline bool realtimeGranted() {
    rlimit r{};
    const bool allowed = ::geteuid() == 0 || (::getrlimit(RLIMIT_RTPRIO, &r) == 0 && r.rlim_cur >= 80);
    return allowed && QFile::exists(QStringLiteral("/usr/bin/chrt"));
}

// A test of a cause, a fit or a GUI flow on a rig needs the ticks it judges, not only no
// timing trip: beside two busy processes a normal-priority loop skips a third of its ticks
// (measured: 5272 of 15000 for the harmonic; the twin judged 3250), which degrades the twin's
// residuals and the recordings a fit reads. Where the machine grants it, both ends run on
// time the way a rig console does: the virtual rig under SCHED_FIFO 70 (chrt) and ehss-cli
// asking for its loop's SCHED_FIFO 80 (no --no-rt; the GUI asks for a rig run itself):
// measured 33 of 15000 skipped, the twin judging 14697. Elsewhere both run at normal
// priority (ehss-cli says so in its JSON), with the slack above.
inline ServerProcess startRigOnTime(QStringList extra = {}) {
    extra += rigSlackArgs();
    if (!realtimeGranted()) return startRig(extra);
    return ServerProcess(QStringLiteral("/usr/bin/chrt"),
                         QStringList{"-f", "70", rigPath(), "--listen", "127.0.0.1:0"} + extra);
}

// A second Modbus connection (reads status, flips fault-injection registers). Never writes
// the heartbeat, so the virtual rig treats it as a monitor.
class Monitor {
public:
    explicit Monitor(int port) {
        ctx_ = modbus_new_tcp("127.0.0.1", port);
        modbus_set_response_timeout(ctx_, 1, 0);
        if (modbus_connect(ctx_) == -1) throw std::runtime_error(std::string("monitor: ") + modbus_strerror(errno));
    }
    ~Monitor() {
        modbus_close(ctx_);
        modbus_free(ctx_);
    }
    int readHolding(int addr) {
        std::uint16_t v = 0;
        if (modbus_read_registers(ctx_, addr, 1, &v) != 1) return -1;
        return v;
    }
    std::vector<int> readHolding(int addr, int n) {
        std::vector<std::uint16_t> v(static_cast<std::size_t>(n));
        if (modbus_read_registers(ctx_, addr, n, v.data()) != n) return {};
        return std::vector<int>(v.begin(), v.end());
    }
    bool writeHolding(int addr, int value) { return modbus_write_register(ctx_, addr, value) == 1; }

private:
    modbus_t* ctx_ = nullptr;
};

// Polls pred every 10 ms for at most timeoutMs.
template <typename Pred>
bool waitFor(Pred pred, int timeoutMs) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < timeoutMs) {
        if (pred()) return true;
        QThread::msleep(10);
    }
    return pred();
}

}  // namespace ehss::rigtest
