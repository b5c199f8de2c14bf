#pragma once
// Runs the ehss-cli binary under test (EHSS_CLI_PATH, set by CMake) and collects its exit
// code and output; a run that hangs is killed after two minutes (exit code -1). env: the
// child's environment (default: this process's); fileSizeLimit_bytes > 0: the child's files
// capped by RLIMIT_FSIZE (no root needed: a write past it fails with EFBIG, ehss-cli ignoring
// SIGXFSZ).
#include <QByteArray>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStringList>

#include <sys/resource.h>

namespace ehss::test {

struct CliResult {
    int exitCode = -1;
    QByteArray out, err;
};

inline CliResult runCli(const QStringList& args,
                        const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment(),
                        rlim_t fileSizeLimit_bytes = 0) {
    QProcess p;
    p.setProcessEnvironment(env);
    if (fileSizeLimit_bytes > 0) {
        p.setChildProcessModifier([fileSizeLimit_bytes] {
            const rlimit lim{fileSizeLimit_bytes, fileSizeLimit_bytes};
            ::setrlimit(RLIMIT_FSIZE, &lim);
        });
    }
    p.start(QStringLiteral(EHSS_CLI_PATH), args);
    if (!p.waitForFinished(120000)) {
        p.kill();
        p.waitForFinished();
    }
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

}  // namespace ehss::test
