#pragma once
// Runs the ehss-cli binary under test (EHSS_CLI_PATH, set by CMake) and collects its exit
// code and output; a run that hangs is killed after two minutes (exit code -1). env: the
// child's environment (default: this process's).
#include <QByteArray>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStringList>

namespace ehss::test {

struct CliResult {
    int exitCode = -1;
    QByteArray out, err;
};

inline CliResult runCli(const QStringList& args,
                        const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
    QProcess p;
    p.setProcessEnvironment(env);
    p.start(QStringLiteral(EHSS_CLI_PATH), args);
    if (!p.waitForFinished(120000)) {
        p.kill();
        p.waitForFinished();
    }
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

}  // namespace ehss::test
