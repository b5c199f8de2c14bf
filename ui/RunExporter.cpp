#include "RunExporter.h"

#include "CoreText.h"

#include <QAction>
#include <QDateTime>
#include <QMenu>
#include <QRegularExpression>
#include <cmath>

#include "ChartsPanel.h"
#include "EventLog.h"
#include "RunLibrary.h"
#include "SetupController.h"
#include "WindowMessages.h"
#include "session/RunExport.h"

namespace ehss::ui {

namespace {
// The title line of an exported chart: the run shown (or the setup, before any run).
ChartCaption chartCaption(const session::RunRecord* run, const experiment::Experiment& setup,
                          const model::ParameterSet& params) {
    ChartCaption c;
    c.experiment = QString::fromStdString(run ? run->experiment.id : setup.id);
    c.run = run ? coreText(run->label) : RunExporter::tr("no run yet");
    c.alpha = (run ? run->params : params).get("vspc.alpha");
    if (run) {
        if (const QDateTime t = RunExporter::startTime(*run); t.isValid()) c.date = t.toString("yyyy-MM-dd HH:mm");
    }
    return c;
}

// A file name part: what a file system might refuse or a shell split on becomes '-'.
QString fileNamePart(const QString& s) {
    static const QRegularExpression unsafe(QStringLiteral("[^A-Za-z0-9._]+"));
    QString out = s;
    out.replace(unsafe, QStringLiteral("-"));
    while (out.startsWith('-') || out.startsWith('.')) out.remove(0, 1);
    while (out.endsWith('-') || out.endsWith('.')) out.chop(1);
    return out;
}
}  // namespace

RunExporter::RunExporter(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {}

QDateTime RunExporter::startTime(const session::RunRecord& run) {
    if (run.events.empty()) return {};
    // Its first event is its start.
    return QDateTime::fromString(QString::fromStdString(run.events.front().wallTime), Qt::ISODateWithMs);
}

QString RunExporter::defaultFileName(const session::RunRecord* run, const experiment::Experiment& setup,
                                     double setupAlpha, const QString& what, const QString& ext) {
    QStringList parts;
    parts << fileNamePart(QString::fromStdString(run ? run->experiment.id : setup.id));
    const double alpha = run ? run->params.get("vspc.alpha") : setupAlpha;
    if (std::isfinite(alpha)) parts << QStringLiteral("alpha") + QString::number(alpha, 'g', 3);
    if (run) {
        // A run's own label is "run N" (RunHistory); a sweep point's names its alpha.
        const bool numbered = QString::fromStdString(run->label) == QStringLiteral("run %1").arg(run->id);
        parts << (numbered ? QStringLiteral("run%1").arg(run->id) : QStringLiteral("sweep"));
    }
    QDateTime t = run ? startTime(*run) : QDateTime();
    if (!t.isValid()) t = QDateTime::currentDateTime();
    parts << t.toString(QStringLiteral("yyyy-MM-dd-HHmm"));
    if (!what.isEmpty()) parts << fileNamePart(what.toLower());
    parts.removeAll(QString());
    return parts.join('-') + '.' + ext;
}

QString RunExporter::defaultName(const QString& what, const QString& ext) const {
    const SetupController& setup = *parts_.setupCtl;
    return defaultFileName(parts_.library->shownRun(), setup.experiment(), setup.parameters().get("vspc.alpha"), what,
                           ext);
}

QAction* RunExporter::addMenuEntries(QMenu* file) {
    QAction* exportAct = file->addAction(tr("&Export run (CSV)…"), this, [this] {
        const session::RunRecord* r = parts_.library->shownRun();
        if (!r || !r->hasSamples()) {
            exportShown({});  // refused with its message
            return;
        }
        askExportShown(tr("Export %1").arg(QString::fromStdString(r->label)));
    });
    exportAct->setObjectName("actionExportRun");
    exportAct->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    auto* charts = file->addMenu(tr("Export chart (PNG/SVG)"));
    charts->setObjectName("exportChartMenu");
    QMenu* residualMenu = nullptr;
    for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
        QMenu* target = charts->addMenu(ChartsPanel::chartName(c));  // one entry per resolution
        if (c == ChartsPanel::kResidual) residualMenu = target;
        for (double scale : chartExportScales()) {
            target->addAction(tr("%1x resolution").arg(scale), this, [this, c, scale] {
                parts_.messages->askForFile("chart", tr("Export chart"), defaultName(ChartsPanel::chartName(c), "png"),
                                            tr("PNG (*.png);;SVG (*.svg)"), true,
                                            [this, c, scale](const QString& f) { exportChart(c, f, scale); });
            });
        }
    }
    // The twin's residual chart is shown (and exported) only for a run with a twin.
    connect(charts, &QMenu::aboutToShow, this,
            [this, residualMenu] { residualMenu->menuAction()->setVisible(parts_.charts->twin()); });
    return exportAct;
}

void RunExporter::askExportShown(const QString& title, std::function<void()> done) {
    parts_.messages->askForFile(QStringLiteral("export"), title, defaultName({}, QStringLiteral("csv")),
                                tr("CSV (*.csv);;MAT (*.mat)"),
                                true, [this, done](const QString& f) {
                                    if (exportShown(f) && done) done();
                                });
}

bool RunExporter::exportShown(const QString& path) { return exportRun(parts_.library->shownId(), path); }

bool RunExporter::exportRun(int runId, const QString& path) {
    session::RunRecord* run = parts_.library->find(runId);
    if (!run || !run->hasSamples()) {
        parts_.messages->showError(tr("Nothing to export"), tr("There is no run with samples to export (start a run, "
                                                               "or show one in the Runs panel)."));
        return false;
    }
    const bool mat = path.endsWith(".mat", Qt::CaseInsensitive);
    try {
        const auto rows = mat ? session::exportRunMat(path.toStdString(), *run) : session::exportRunCsv(path.toStdString(), *run);
        const QString what = mat ? tr("exported %1 ticks of %2 to %3 (MAT)") : tr("exported %1 rows of %2 to %3 (CSV)");
        const QString text = what.arg(rows).arg(coreText(run->label), path);
        parts_.messages->showStatus(text, 8000);
        run->exported = true;
        // The run's own event (not the live run's, if another one is live).
        run->events.push_back({QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString(), std::nan(""),
                               "export", text.toStdString()});
        parts_.log->add({EventLog::wallTimeNow(), std::nan(""), false, QStringLiteral("export"), text, run->id});
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Export failed"), QString::fromStdString(e.what()));
        return false;
    }
    return true;
}

bool RunExporter::exportChart(int chart, const QString& path, double scale) {
    const SetupController& setup = *parts_.setupCtl;
    if (!parts_.charts->exportChart(chart, path, scale,
                                    chartCaption(parts_.library->shownRun(), setup.experiment(), setup.parameters()))) {
        parts_.messages->showError(tr("Export failed"), tr("%1: cannot write the chart image at %2x").arg(path).arg(scale));
        return false;
    }
    parts_.messages->showStatus(tr("chart exported to %1 (%2x)").arg(path).arg(scale), 5000);
    return true;
}

QStringList RunExporter::unexportedRuns() const {
    QStringList out;
    const session::RunHistory& runs = parts_.library->runs();
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const session::RunRecord& r = runs.at(i);
        if (!r.hasSamples() || r.exported) continue;
        const QString what = tr("%1: %2, alpha %3")
                                 .arg(coreText(r.label), QString::fromStdString(r.experiment.id))
                                 .arg(num(r.params.get("vspc.alpha"), 'g', 3));
        const QDateTime t = startTime(r);
        out << (t.isValid() ? tr("%1, started %2").arg(what, t.toString("yyyy-MM-dd HH:mm")) : what);
    }
    return out;
}

}  // namespace ehss::ui
