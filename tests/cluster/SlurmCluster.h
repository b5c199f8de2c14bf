#pragma once
// A single-node Slurm cluster started by a test on this machine, without systemd: munged,
// slurmctld and slurmd in the foreground as child processes, on a munge key, a slurm.conf and
// state, spool, pid and log files generated in one temporary directory. The daemons listen on
// 127.0.0.1 only (SlurmctldHost=HOST(127.0.0.1), NodeAddr=127.0.0.1, CommunicationParameters
// NoCtldInAddrAny,NoInAddrAny), on two free TCP ports found by binding them. The destructor
// cancels the jobs submitted through it and stops the daemons, on success and failure alike.
// Every wait is bounded. SlurmUser=root: the daemons must run as root.
#include <QByteArray>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QMap>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRandomGenerator>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QString>
#include <QStringList>
#include <QSysInfo>
#include <QTemporaryDir>
#include <QThread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

namespace ehss::clustertest {

struct Command {
    int exitCode = -1;  // -1: did not start, crashed or timed out (err says which)
    QString out, err;
};

// Runs program with args in env; killed after timeoutMs.
inline Command runCommand(const QString& program, const QStringList& args,
                          const QProcessEnvironment& env, int timeoutMs) {
    QProcess p;
    p.setProcessEnvironment(env);
    p.start(program, args);
    Command c;
    if (!p.waitForStarted(10000)) {
        c.err = "cannot start " + program + ": " + p.errorString();
        return c;
    }
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished(5000);
        c.err = QString("%1 did not finish within %2 ms\n").arg(program).arg(timeoutMs);
    } else if (p.exitStatus() == QProcess::NormalExit) {
        c.exitCode = p.exitCode();
    }
    c.out = QString::fromUtf8(p.readAllStandardOutput());
    c.err += QString::fromUtf8(p.readAllStandardError());
    return c;
}

// The last maxChars characters of a text file, or why it cannot be read.
inline QString fileTail(const QString& path, qsizetype maxChars = 6000) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return "(cannot read " + path + ")";
    const QString text = QString::fromUtf8(f.readAll());
    return text.size() > maxChars ? "..." + text.right(maxChars) : text;
}

class SlurmCluster {
public:
    SlurmCluster() = default;
    SlurmCluster(const SlurmCluster&) = delete;
    SlurmCluster& operator=(const SlurmCluster&) = delete;
    ~SlurmCluster() { stop(); }

    // Starts munged, slurmctld and slurmd and waits (bounded) until the node is idle.
    // Returns "" or what failed (with the daemons' logs).
    QString start(int timeoutMs) {
        if (::geteuid() != 0) {
            return QString(
                       "the test cluster runs its daemons as SlurmUser=root: run this test as root "
                       "(uid %1)")
                .arg(::geteuid());
        }
        if (!dir_.isValid()) return "cannot create a temporary directory: " + dir_.errorString();
        // munged refuses a socket whose directories are not searchable by everyone.
        QFile::setPermissions(dir_.path(), QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner |
                                               QFile::ReadGroup | QFile::ExeGroup |
                                               QFile::ReadOther | QFile::ExeOther);
        for (const char* d : {"log", "run", "state", "spool"}) QDir(dir_.path()).mkpath(d);
        for (const auto& [tool, package] :
             std::vector<std::pair<QString, QString>>{{"munged", "munge"},
                                                      {"slurmctld", "slurmctld"},
                                                      {"slurmd", "slurmd"},
                                                      {"sbatch", "slurm-client"},
                                                      {"sinfo", "slurm-client"},
                                                      {"scontrol", "slurm-client"},
                                                      {"squeue", "slurm-client"},
                                                      {"scancel", "slurm-client"}}) {
            const QString exe = findTool(tool);
            if (exe.isEmpty()) {
                return "missing program '" + tool + "' (Debian package " + package +
                       "; install with: bash packaging/install-deps.sh)";
            }
            tools_[tool] = exe;
        }
        if (QString e = writeMungeKey(); !e.isEmpty()) return e;
        env_ = QProcessEnvironment::systemEnvironment();
        for (const QString& k : env_.keys()) {
            if (k.startsWith("SLURM_")) env_.remove(k);  // e.g. this test running inside a job
        }
        env_.insert("SLURM_CONF", path("slurm.conf"));
        env_.insert("PATH", env_.value("PATH", "/usr/bin:/bin") + ":/usr/sbin:/sbin");

        startDaemon(munged_, "munged",
                    {"-F", "--key-file=" + path("munge.key"), "--socket=" + mungeSocket(),
                     "--pid-file=" + path("run/munged.pid"), "--log-file=" + path("log/munged.log"),
                     "--seed-file=" + path("run/munged.seed")});
        QElapsedTimer t;
        t.start();
        while (!QFile::exists(mungeSocket()) && !exited(munged_) && t.elapsed() < timeoutMs) {
            QThread::msleep(50);
        }
        if (!QFile::exists(mungeSocket()))
            return "munged did not create its socket " + mungeSocket() + logs();

        const auto ports = freePortPair();
        if (ports.first == 0) return "no two free consecutive TCP ports in 20000-40000";
        if (QString e = writeSlurmConf(ports.first, ports.second); !e.isEmpty()) return e;
        startDaemon(slurmctld_, "slurmctld", {"-D"});
        startDaemon(slurmd_, "slurmd", {"-D"});
        QString state;
        while (t.elapsed() < timeoutMs) {
            for (QProcess* p : {&munged_, &slurmctld_, &slurmd_}) {
                if (exited(*p)) {
                    return p->program() + " exited (code " + QString::number(p->exitCode()) + ")" +
                           logs();
                }
            }
            state = runCommand(tools_["sinfo"], {"-h", "-n", host_, "-o", "%T"}, env_, 10000)
                        .out.trimmed();
            if (state == "idle") return "";
            QThread::msleep(250);
        }
        return QString("node %1 not idle within %2 ms (sinfo: '%3')")
                   .arg(host_)
                   .arg(timeoutMs)
                   .arg(state) +
               logs();
    }

    // Cancels the jobs, then stops slurmd, slurmctld and munged (SIGTERM, then SIGKILL).
    void stop() {
        if (slurmctld_.state() == QProcess::Running && !jobs_.isEmpty()) {
            runCommand(tools_["scancel"], jobs_, env_, 10000);
            QThread::msleep(500);
        }
        jobs_.clear();
        for (QProcess* p : {&slurmd_, &slurmctld_, &munged_}) {
            if (p->state() == QProcess::NotRunning) continue;
            p->terminate();
            if (!p->waitForFinished(10000)) {
                p->kill();
                p->waitForFinished(5000);
            }
        }
    }

    // Remembers a job id so the destructor cancels it.
    void track(const QString& jobId) { jobs_ << jobId; }

    // The states of a job's tasks ("COMPLETED", "FAILED", ...: one per array task), from
    // scontrol (no accounting storage here); empty when scontrol does not know the job.
    QStringList jobStates(const QString& jobId) const {
        const Command c =
            runCommand(tools_.value("scontrol"), {"-o", "show", "job", jobId}, env_, 10000);
        QStringList states;
        static const QRegularExpression re(QStringLiteral("\\bJobState=(\\S+)"));
        for (auto it = re.globalMatch(c.out); it.hasNext();) states << it.next().captured(1);
        return states;
    }

    // Every daemon's log, for a failure message.
    QString logs() const {
        QString text;
        const QDir logDir(path("log"));
        for (const QString& f : logDir.entryList(QDir::Files, QDir::Name)) {
            text += "\n----- " + logDir.filePath(f) + "\n" + fileTail(logDir.filePath(f));
        }
        return text;
    }

    const QProcessEnvironment& environment() const { return env_; }
    QString path(const QString& relative) const { return dir_.filePath(relative); }
    QString host() const { return host_; }

private:
    QString mungeSocket() const { return path("run/munge.socket"); }

    // Without an event loop QProcess learns of an exit only inside a wait.
    static bool exited(QProcess& p) {
        return p.state() == QProcess::NotRunning || p.waitForFinished(0);
    }

    static QString findTool(const QString& name) {
        QString exe = QStandardPaths::findExecutable(name);
        if (exe.isEmpty())
            exe = QStandardPaths::findExecutable(name, {"/usr/sbin", "/sbin", "/usr/bin", "/bin"});
        return exe;
    }

    // 1 kB of random bytes, readable by the owner only (what mungekey writes).
    QString writeMungeKey() const {
        QFile key(path("munge.key"));
        if (!key.open(QIODevice::WriteOnly)) return "cannot write " + key.fileName();
        QByteArray bytes(1024, '\0');
        QRandomGenerator::system()->fillRange(reinterpret_cast<quint32*>(bytes.data()),
                                              bytes.size() / 4);
        key.write(bytes);
        key.close();
        key.setPermissions(QFile::ReadOwner | QFile::WriteOwner);
        return "";
    }

    // Two consecutive ports that this process could bind on 127.0.0.1 (then released).
    static std::pair<int, int> freePortPair() {
        auto bindable = [](int port) {
            const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
            if (fd < 0) return false;
            sockaddr_in a{};
            a.sin_family = AF_INET;
            a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            a.sin_port = htons(static_cast<std::uint16_t>(port));
            const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
            ::close(fd);
            return ok;
        };
        const int first = 20000 + static_cast<int>(QRandomGenerator::global()->bounded(10000)) * 2;
        for (int i = 0; i < 10000; ++i) {
            const int p = 20000 + (first - 20000 + 2 * i) % 20000;
            if (bindable(p) && bindable(p + 1)) return {p, p + 1};
        }
        return {0, 0};
    }

    QString writeSlurmConf(int ctldPort, int slurmdPort) {
        host_ = QSysInfo::machineHostName().section('.', 0, 0);
        const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
        QFile f(path("slurm.conf"));
        if (!f.open(QIODevice::WriteOnly)) return "cannot write " + f.fileName();
        const QString conf =
            QString(
                "# Generated by tests/cluster/SlurmCluster.h: a single-node test cluster.\n"
                "ClusterName=ehsstest\n"
                "SlurmctldHost=%1(127.0.0.1)\n"
                "SlurmctldPort=%2\n"
                "SlurmdPort=%3\n"
                "CommunicationParameters=NoCtldInAddrAny,NoInAddrAny\n"
                "SlurmUser=root\n"
                "SlurmdUser=root\n"
                "AuthType=auth/munge\n"
                "AuthInfo=socket=%4\n"
                "CredType=cred/munge\n"
                "MpiDefault=none\n"
                "ProctrackType=proctrack/linuxproc\n"
                "TaskPlugin=task/none\n"
                "SelectType=select/cons_tres\n"
                "SelectTypeParameters=CR_Core\n"
                "ReturnToService=2\n"
                "MailProg=/bin/true\n"
                "AccountingStorageType=accounting_storage/none\n"
                "JobAcctGatherType=jobacct_gather/none\n"
                "JobCompType=jobcomp/none\n"
                "StateSaveLocation=%5\n"
                "SlurmdSpoolDir=%6\n"
                "SlurmctldPidFile=%7\n"
                "SlurmdPidFile=%8\n"
                "SlurmctldLogFile=%9\n"
                "SlurmdLogFile=%10\n"
                "NodeName=%1 NodeAddr=127.0.0.1 CPUs=%11 RealMemory=256 State=UNKNOWN\n"
                "PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n")
                .arg(host_)
                .arg(ctldPort)
                .arg(slurmdPort)
                .arg(mungeSocket(), path("state"), path("spool"), path("run/slurmctld.pid"),
                     path("run/slurmd.pid"), path("log/slurmctld.log"), path("log/slurmd.log"))
                .arg(cpus);
        f.write(conf.toUtf8());
        return "";
    }

    // The daemon's stdout and stderr go to log/NAME.out. It is killed with this process even
    // when the test itself is killed (a CTest timeout), so no daemon outlives the test.
    void startDaemon(QProcess& p, const QString& tool, const QStringList& args) {
        p.setProcessEnvironment(env_);
        p.setChildProcessModifier([] { ::prctl(PR_SET_PDEATHSIG, SIGKILL); });
        p.setProcessChannelMode(QProcess::MergedChannels);
        p.setStandardOutputFile(path("log/" + tool + ".out"));
        p.start(tools_[tool], args);
        p.waitForStarted(10000);
    }

    QTemporaryDir dir_;
    QProcessEnvironment env_;
    QString host_;
    QMap<QString, QString> tools_;
    QStringList jobs_;
    QProcess munged_, slurmctld_, slurmd_;
};

}  // namespace ehss::clustertest
