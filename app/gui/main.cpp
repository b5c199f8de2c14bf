// ehss-lab: the operator and student console. Exit codes: 0 success, 2 bad usage or input,
// 1 failure (e.g. the screenshot could not be written).
#include <QApplication>
#include <QPixmap>
#include <QSettings>
#include <QTimer>
#include <cstdio>
#include <memory>
#include <string>

#include "LabOptions.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "Translations.h"
#include "ehss/Version.h"
#include "io/Recorder.h"

int main(int argc, char** argv) {
    // --help and --version answer without a display (no QApplication, no platform plugin).
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--") break;
        if (a == "--help" || a == "-h") {
            std::fputs(ehss::lab::kLabHelp, stdout);
            return 0;
        }
        if (a == "--version") {
            std::printf("ehss-lab %s\n", EHSS_VERSION);
            return 0;
        }
    }
    QApplication app(argc, argv);
    ehss::io::ignoreFileSizeSignal();  // a file size limit fails a rig recording, it does not kill the run
    QApplication::setOrganizationName("EHSS");
    QApplication::setApplicationName("ehss-lab");
    QApplication::setApplicationVersion(EHSS_VERSION);
    ehss::lab::LabOptions opt;
    try {
        opt = ehss::lab::parseLabOptions(argc, argv);
    } catch (const ehss::lab::LabUsageError& e) {
        std::fprintf(stderr, "ehss-lab: %s\n", e.what());
        return 2;
    }
    if (opt.help) {
        std::fputs(ehss::lab::kLabHelp, stdout);
        return 0;
    }
    if (opt.version) {
        std::printf("ehss-lab %s\n", EHSS_VERSION);
        return 0;
    }
    // Translations before the first window: --lang wins over the system locale. A warning is
    // an unknown language (English then) or Qt's own translation missing (its buttons English).
    ehss::ui::Translations translations;
    QString warning;
    if (opt.lang) translations.install(QString::fromStdString(*opt.lang), &warning);
    else translations.installForSystemLocale(&warning);
    if (!warning.isEmpty()) std::fprintf(stderr, "ehss-lab: warning: %s\n", qPrintable(warning));
    std::unique_ptr<QSettings> settings =
        opt.settingsFile ? std::make_unique<QSettings>(QString::fromStdString(*opt.settingsFile), QSettings::IniFormat)
                         : std::make_unique<QSettings>();
    ehss::ui::MainWindow w(settings.get());
    // Command-line choices are checked before the window shows; a bad one exits 2.
    auto fail = [&](const QString& what) {
        std::fprintf(stderr, "ehss-lab: %s\n", qPrintable(what));
        return 2;
    };
    if (opt.setup && !w.loadSetupFile(QString::fromStdString(*opt.setup))) return fail(w.lastError());
    if (opt.experiment && !w.selectExperiment(QString::fromStdString(*opt.experiment))) return fail(w.lastError());
    if (opt.controller && !w.selectController(QString::fromStdString(*opt.controller))) return fail(w.lastError());
    if (opt.backend && !w.setBackendUrl(QString::fromStdString(*opt.backend))) return fail(w.lastError());
    if (opt.rig && !w.setRigConnection(*opt.rig)) return fail(w.lastError());
    const bool shot = opt.screenshot.has_value();
    if (opt.speed) w.setSpeed(*opt.speed);
    else if (shot) w.setSpeed(0.0);  // screenshots: as fast as possible, paused exactly at --after
    if (opt.sizeGiven || shot) w.resize(opt.width, opt.height);
    w.show();
    if (shot) w.setBreakpoint(opt.after_s);
    if (opt.autostart || shot) {
        if (!w.startRun() && shot) return fail(w.lastError());
    }
    if (shot) {
        w.setDiscardOnClose(true);
        const QString path = QString::fromStdString(*opt.screenshot);
        auto* poll = new QTimer(&w);
        poll->setInterval(20);
        QObject::connect(poll, &QTimer::timeout, &w, [&w, poll, path] {
            auto* b = w.bridge();
            const auto st = b->status();
            if (st.state != ehss::experiment::LiveState::Paused && b->isActive()) return;
            poll->stop();
            QTimer::singleShot(150, &w, [&w, path] {
                w.bridge()->drain();
                w.redrawNow();
                QApplication::processEvents();
                const bool ok = w.grab().save(path);
                std::fprintf(ok ? stdout : stderr, "ehss-lab: %s %s\n", ok ? "screenshot" : "cannot write screenshot",
                             qPrintable(path));
                w.bridge()->stop();
                QApplication::exit(ok ? 0 : 1);
            });
        });
        poll->start();
    }
    return QApplication::exec();
}
