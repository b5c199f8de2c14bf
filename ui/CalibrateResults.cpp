// CalibrateDialog, second half: the worker's hand-over drained on the GUI thread (progress,
// cost curve), the result table, the before/after overlay and Apply to model.
#include <QBrush>
#include <QCheckBox>
#include <QComboBox>
#include <QFileInfo>
#include <QFont>
#include <QLabel>
#include <QProgressBar>
#include <QSaveFile>
#include <QPushButton>
#include <QTableWidget>
#include <QTabWidget>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <limits>

#include "CalibrateDialog.h"
#include "CalibrateFormat.h"
#include "Channels.h"
#include "MainWindow.h"
#include "model/PlantParams.h"
#include "plot/Plot.h"

namespace ehss::ui {

namespace {
// Rows of results shown without scrolling; more scroll (the charts keep their height).
constexpr int kMaxResultRowsShown = 10;

// At most maxPoints points of (x[i], y[i] * scale): the min and the max of each of maxPoints / 2
// equal index slices, in time order (the rows are equally spaced in time, so index slices are
// time slices). A line through them has the envelope of the raw trace; spikes stay.
QList<QPointF> decimateSeries(const std::vector<double>& x, const std::vector<double>& y, double scale, int maxPoints) {
    QList<QPointF> out;
    const std::size_t n = std::min(x.size(), y.size());
    if (n == 0) return out;
    if (n <= static_cast<std::size_t>(maxPoints)) {
        out.reserve(static_cast<qsizetype>(n));
        for (std::size_t i = 0; i < n; ++i) out.append({x[i], y[i] * scale});
        return out;
    }
    const std::size_t columns = static_cast<std::size_t>(maxPoints / 2);
    out.reserve(static_cast<qsizetype>(2 * columns));
    for (std::size_t c = 0; c < columns; ++c) {
        const std::size_t a = c * n / columns, b = (c + 1) * n / columns;
        std::size_t lo = a, hi = a;
        for (std::size_t i = a; i < b; ++i) {
            if (y[i] < y[lo]) lo = i;
            if (y[i] > y[hi]) hi = i;
        }
        const std::size_t first = std::min(lo, hi), second = std::max(lo, hi);
        out.append({x[first], y[first] * scale});
        if (second != first) out.append({x[second], y[second] * scale});
    }
    return out;
}

// NLopt's algorithm names are sentences ("BOBYQA bound-constrained optimization via ..."): the
// first word of each phase is the name people know.
QString shortAlgorithm(const std::string& full) {
    QStringList names;
    for (const QString& phase : QString::fromStdString(full).split(QStringLiteral(" + "))) {
        names << phase.section(QLatin1Char(' '), 0, 0);
    }
    return names.join(QStringLiteral(" + "));
}

// The compared signals' RMS before and after.
QString signalList(const std::array<double, calibrate::kFitSignalCount>& rms,
                   const std::array<double, calibrate::kFitSignalCount>& after,
                   const std::vector<calibrate::FitSignal>& compared) {
    QStringList parts;
    for (const calibrate::FitSignal s : compared) {
        const auto i = static_cast<std::size_t>(s);
        if (!std::isfinite(rms[i])) continue;
        const auto name = calibrate::fitSignalName(s);
        parts << QStringLiteral("%1 %2 → %3 %4")
                     .arg(QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size())))
                     .arg(rms[i] * signalScale(s), 0, 'g', 3)
                     .arg(after[i] * signalScale(s), 0, 'g', 3)
                     .arg(signalUnit(s));
    }
    return parts.join(QStringLiteral(", "));
}
}  // namespace

void CalibrateDialog::poll() {
    std::vector<double> fresh;
    std::size_t evaluation = 0;
    std::string phase;
    bool done = false;
    {
        const std::lock_guard lock(mutex_);
        fresh.assign(shared_.bestCost.begin() + static_cast<std::ptrdiff_t>(drained_), shared_.bestCost.end());
        drained_ = shared_.bestCost.size();
        evaluation = shared_.evaluation;
        phase = shared_.phase;
        done = shared_.done;
    }
    if (!fresh.empty()) {
        cost_.insert(cost_.end(), fresh.begin(), fresh.end());
        std::vector<double> xs(cost_.size()), ys(cost_.size());
        for (std::size_t i = 0; i < cost_.size(); ++i) {
            xs[i] = static_cast<double>(i + 1);
            // log10 of 0 (a perfect fit) would be -inf: no point then.
            ys[i] = cost_[i] > 0.0 ? std::log10(cost_[i]) : std::numeric_limits<double>::quiet_NaN();
        }
        costPlot_->setXRange(1.0, std::max(2.0, static_cast<double>(cost_.size())));
        costPlot_->setTraceData(costTrace_, decimateSeries(xs, ys, 1.0, kMaxPlotPoints));
        if (evaluation > static_cast<std::size_t>(expected_)) {
            expected_ = static_cast<int>(evaluation);
            progress_->setMaximum(expected_);
        }
        progress_->setValue(static_cast<int>(evaluation));
        if (!stop_) {
            setStatus(tr("evaluation %1 (%2), best cost %3")
                          .arg(evaluation)
                          .arg(QString::fromStdString(phase))
                          .arg(cost_.back(), 0, 'g', 5));
        }
    }
    if (done) finish();
}

void CalibrateDialog::finish() {
    poll_->stop();
    worker_.join();
    std::optional<calibrate::FitResult> result;
    std::string error;
    {
        const std::lock_guard lock(mutex_);
        result = std::move(shared_.result);
        trace_ = std::move(shared_.trace);
        error = std::move(shared_.error);
        shared_ = {};
    }
    drained_ = 0;
    if (!error.empty()) {
        setStatus(tr("The fit failed: %1").arg(QString::fromStdString(error)), true);
        updateButtons();
        emit fitFinished(false);
        return;
    }
    if (!result) {
        setStatus(tr("Cancelled before the fit started (while reading the recordings)."));
        updateButtons();
        emit fitFinished(false);
        return;
    }
    result_ = std::move(result);
    // The estimate was an upper bound: the bar ends on what the fit took.
    const int evaluations = static_cast<int>(result_->evaluations);
    if (result_->interrupted) {
        progress_->setMaximum(std::max(expected_, evaluations));
    } else {
        progress_->setMaximum(evaluations);
        progress_->setFormat(tr("%v evaluations"));
    }
    progress_->setValue(evaluations);
    showResult();
    drawOverlay();
    if (trace_.valid) plots_->setCurrentIndex(1);  // done: how the fitted model follows the measurement
    updateButtons();
    emit fitFinished(true);
}

void CalibrateDialog::showResult() {
    const calibrate::FitResult& r = *result_;
    const QString costs = tr("cost %1 → %2 after %3 evaluations in %4 s")
                              .arg(r.costBefore, 0, 'g', 4)
                              .arg(r.costAfter, 0, 'g', 4)
                              .arg(r.evaluations)
                              .arg(r.wall_s, 0, 'f', 1);
    QString head;
    if (r.interrupted) {
        head = tr("Cancelled, best so far: %1.").arg(costs);
    } else {
        head = tr("Done (%1, %2): %3.")
                   .arg(shortAlgorithm(r.algorithm),
                        r.converged ? tr("converged") : QString::fromStdString(r.reason), costs);
    }
    QStringList lines{head};
    for (const auto& lane : r.residuals) {
        lines << tr("RMS %1 (%2): %3")
                     .arg(QFileInfo(QString::fromStdString(lane.recording)).fileName(),
                          supplyTitle(static_cast<int>(lane.supply)),
                          signalList(lane.before, lane.after, running_.compared));
    }
    summary_->setContent(lines.join('\n'));
    summary_->setToolTip(QString::fromStdString(r.algorithm + ": " + r.reason));
    setStatus(r.interrupted ? tr("cancelled, best so far") : tr("fit done"));

    // The recordings' trips, holds and missing rows, with the file's name for its path.
    QStringList warnings;
    for (const auto& w : r.warnings) {
        QString text = QString::fromStdString(w);
        for (const QString& path : recordings()) text.replace(path, QFileInfo(path).fileName());
        warnings << text;
    }
    warnings_->setContent(warnings.isEmpty() ? QString() : tr("Warning: %1").arg(warnings.join(QStringLiteral("\n"))));
    warnings_->setVisible(!warnings.isEmpty());
    if (!warnings.isEmpty()) {
        setStatus(tr("%1, with %n warning(s) about the recordings", "", static_cast<int>(warnings.size()))
                      .arg(r.interrupted ? tr("cancelled, best so far") : tr("fit done")));
    }

    results_->setRowCount(static_cast<int>(r.parameters.size()));
    QStringList flaggedNotes;
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
        const calibrate::FittedParameter& p = r.parameters[i];
        // A stopped fit assesses nothing (the engine reports every parameter without an
        // interval): that is not the data's verdict, so it is not flagged as one.
        const bool flagged = !p.identifiable && !r.interrupted;
        const ParameterLook look = parameterLook(p.key);
        const int row = static_cast<int>(i);
        const QString interval = std::isfinite(p.stderr_) ? formatInterval(p.ci95Lo * look.scale, p.ci95Hi * look.scale)
                                                          : tr("not determined");
        QString identifiable = r.interrupted ? tr("not assessed") : p.identifiable ? tr("yes") : tr("NO");
        if (p.atBound) identifiable += tr(", at a bound");
        // The engine's why goes to the tooltip and, for the flagged ones, the summary: the
        // column stays narrow enough for the table to fit beside the inputs.
        const QString note = r.interrupted ? tr("the fit was cancelled: no interval") : QString::fromStdString(p.note);
        const QStringList cells{look.label, look.unit, look.text(p.start), look.text(p.value), interval, identifiable};
        const QString exact = tr("%1: %2 -> %3 %4 (%5 .. %6)")
                                  .arg(QString::fromStdString(p.key))
                                  .arg(p.start, 0, 'g', 9)
                                  .arg(p.value, 0, 'g', 9)
                                  .arg(QString::fromStdString(p.unit))
                                  .arg(p.ci95Lo, 0, 'g', 6)
                                  .arg(p.ci95Hi, 0, 'g', 6);
        for (int c = 0; c < cells.size(); ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            QString tip = c == kResParameter ? look.details() : exact;
            if (!note.isEmpty()) tip += QStringLiteral("\n") + note;
            item->setToolTip(tip);
            if (c == kResParameter) item->setData(Qt::UserRole, QString::fromStdString(p.key));
            if (c != kResParameter && c != kResUnit && c != kResIdentifiable) {
                item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            }
            if (flagged) {
                item->setBackground(QBrush(kRefusedBackground));
                if (c == kResIdentifiable) {
                    QFont f = item->font();
                    f.setBold(true);
                    item->setFont(f);
                }
            }
            results_->setItem(row, c, item);
        }
        if (flagged) flaggedNotes << QStringLiteral("%1 (%2)").arg(look.label, note);
    }
    if (!flaggedNotes.isEmpty()) {
        summary_->setContent(summary_->toPlainText() + '\n' +
                          tr("%n parameter(s) not identifiable from these recordings (highlighted): %1", "",
                             static_cast<int>(flaggedNotes.size()))
                              .arg(flaggedNotes.join(QStringLiteral("; "))));
    }
    fitRowsHeight(results_, kMaxResultRowsShown);
}

void CalibrateDialog::setOverlaySignal(calibrate::FitSignal signal) {
    const int i = channel_->findData(static_cast<int>(signal));
    if (i >= 0) channel_->setCurrentIndex(i);
}

void CalibrateDialog::drawOverlay() {
    if (!trace_.valid) {
        for (int t : overlayTraces_) overlayPlot_->setTraceData(t, {});
        return;
    }
    const auto s = static_cast<calibrate::FitSignal>(channel_->currentData().toInt());
    const auto k = static_cast<std::size_t>(s);
    const double scale = signalScale(s);
    const calibrate::LaneTrace& b = trace_.before;
    const calibrate::LaneTrace& a = trace_.after;
    overlayPlot_->setAxisTitles(tr("t [s]"), signalTitle(s));
    overlayPlot_->beginUpdate();
    if (!b.t.empty()) overlayPlot_->setXRange(b.t.front(), b.t.back());
    overlayPlot_->setTraceData(overlayTraces_[0], decimateSeries(b.t, b.measured[k], scale, kMaxPlotPoints));
    overlayPlot_->setTraceData(overlayTraces_[1], decimateSeries(b.t, b.model[k], scale, kMaxPlotPoints));
    overlayPlot_->setTraceData(overlayTraces_[2], decimateSeries(a.t, a.model[k], scale, kMaxPlotPoints));
    overlayPlot_->endUpdate();
}

std::vector<int> CalibrateDialog::overlayPointCounts() const {
    std::vector<int> out;
    for (int t : overlayTraces_) out.push_back(overlayPlot_->pointCount(t));
    return out;
}

void CalibrateDialog::setApplyNonIdentifiable(bool on) { applyAll_->setChecked(on); }

int CalibrateDialog::costPointCount() const { return costPlot_->pointCount(costTrace_); }

std::vector<calibrate::FittedParameter> CalibrateDialog::chosenParameters(QStringList* kept) const {
    std::vector<calibrate::FittedParameter> out;
    for (const auto& p : result_->parameters) {
        if (!p.identifiable && !result_->interrupted && !applyAll_->isChecked()) {
            if (kept) kept->append(parameterLook(p.key).label);
            continue;
        }
        out.push_back(p);
    }
    return out;
}

bool CalibrateDialog::applyToModel() {
    if (!result_ || isRunning()) {
        setStatus(tr("No fit result to apply yet."), true);
        return false;
    }
    QStringList kept;
    std::vector<std::pair<std::string, double>> values;
    for (const auto& p : chosenParameters(&kept)) values.emplace_back(p.key, p.value);
    if (values.empty()) {
        setStatus(tr("Nothing applied: no fitted parameter is identifiable (tick \"Apply and save the non-identifiable "
                     "values too\" to apply them anyway)."),
                  true);
        return false;
    }
    const QString source = result_->interrupted ? tr("calibration (cancelled, best so far)") : tr("calibration");
    if (!window_->applyFittedParameters(values, source)) {
        setStatus(tr("Not applied: %1").arg(window_->lastError()), true);
        return false;
    }
    applied_ = true;
    QString text = tr("applied %n fitted value(s) to the model", "", static_cast<int>(values.size()));
    if (!kept.isEmpty()) text += tr("; kept (not identifiable): %1").arg(kept.join(QStringLiteral(", ")));
    setStatus(text);
    updateButtons();
    return true;
}

bool CalibrateDialog::saveFittedValues(const QString& path) {
    if (!result_ || isRunning()) {
        setStatus(tr("No fit result to save yet."), true);
        return false;
    }
    QStringList kept;
    calibrate::FitResult chosen;
    chosen.parameters = chosenParameters(&kept);
    if (chosen.parameters.empty()) {
        setStatus(tr("Nothing saved: no fitted parameter is identifiable (tick \"Apply and save the non-identifiable "
                     "values too\" to save them anyway)."),
                  true);
        return false;
    }
    // The parameter file ehss-cli fit --out writes.
    const QByteArray text = QByteArray::fromStdString(calibrate::fittedParameterFile(chosen).dump(2) + '\n');
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) || file.write(text) != text.size() || !file.commit()) {
        setStatus(tr("Not saved: %1: %2").arg(path, file.errorString()), true);
        return false;
    }
    QString status = tr("saved %n fitted value(s) to %1 (File > Load parameters reads it)", "",
                        static_cast<int>(chosen.parameters.size()))
                         .arg(QFileInfo(path).fileName());
    if (!kept.isEmpty()) status += tr("; left out (not identifiable): %1").arg(kept.join(QStringLiteral(", ")));
    setStatus(status);
    return true;
}

}  // namespace ehss::ui
