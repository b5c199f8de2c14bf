#pragma once
// Exports of a run (.csv or .mat, with its own parameters and events) and of a chart (PNG or
// SVG at 1, 2 or 4 times the on-screen resolution, titled with the run shown), the File menu's
// entries for them, and the file names they offer: experiment, alpha, run and start time
// ("harmonic-alpha0.86-run2-2026-12-22-0812.csv"), safe on every file system. Parts read:
// library, charts, setupCtl, log, messages.
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

#include "WindowParts.h"

class QAction;
class QDateTime;
class QMenu;

namespace ehss::session {
struct RunRecord;
}
namespace ehss::experiment {
struct Experiment;
}

namespace ehss::ui {

class RunExporter : public QObject {
    Q_OBJECT
public:
    RunExporter(const WindowParts& parts, QObject* parent);

    // "Export run…" (returned: the window's Ctrl+E) and the "Export chart" menu, into file.
    QAction* addMenuEntries(QMenu* file);

    // Refused with a message if there is no such run with samples.
    bool exportRun(int runId, const QString& path);
    bool exportShown(const QString& path);
    bool exportChart(int chart, const QString& path, double scale);
    static std::vector<double> chartExportScales() { return {1.0, 2.0, 4.0}; }
    // The shown run's export, from a file dialog named "fileDialog-export" with the default
    // name; done() after it was written.
    void askExportShown(const QString& title, std::function<void()> done = {});

    // The default file name of an export of run: experiment, alpha, the run ("run2", or
    // "sweep" for a sweep point) and its start time (the time now for a run without one);
    // nullptr: the setup's experiment and alpha before any run, no run named. what: appended (a
    // chart's name); ext: without the dot. Only letters, digits, '.', '-' and '_'.
    static QString defaultFileName(const session::RunRecord* run, const experiment::Experiment& setup,
                                   double setupAlpha, const QString& what, const QString& ext);
    // When run started (its first event), or an invalid time.
    static QDateTime startTime(const session::RunRecord& run);
    // The runs with samples never exported, one line each: run, experiment, alpha, start time.
    QStringList unexportedRuns() const;

private:
    QString defaultName(const QString& what, const QString& ext) const;

    const WindowParts& parts_;
};

}  // namespace ehss::ui
