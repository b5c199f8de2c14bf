// CalibrateDialog, the inputs: the recordings (files, the shown run), the parameter table and
// its bounds, the options, and the start of the fit on its worker thread.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QProgressBar>
#include <QScopeGuard>
#include <QSpinBox>
#include <QTableWidget>
#include <QTabWidget>
#include <QTimer>

#include "CalibrateDialog.h"
#include "CalibrateFormat.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "plot/Plot.h"
#include "io/Recording.h"
#include "session/RunExport.h"

namespace ehss::ui {

namespace {
// A bound cell keeps its exact SI value beside the text it shows: unedited, the text (rounded to
// four digits) is not parsed back, so a bound on the parameter's range stays on it.
constexpr int kBoundSiRole = Qt::UserRole;
constexpr int kBoundTextRole = Qt::UserRole + 1;

void setBoundCell(QTableWidgetItem* item, const ParameterLook& look, double si) {
    item->setText(look.text(si));
    item->setData(kBoundSiRole, si);
    item->setData(kBoundTextRole, item->text());
}
}  // namespace

void CalibrateDialog::addParameterRow(const std::string& key, bool checked) {
    const ParameterLook look = parameterLook(key);
    const calibrate::FitParameter p = calibrate::parseFitParameter(key, window_->parameters());
    filling_ = true;
    const int row = params_->rowCount();
    params_->insertRow(row);
    auto* fit = new QTableWidgetItem;
    fit->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    fit->setCheckState(checked ? Qt::Checked : Qt::Unchecked);
    fit->setToolTip(look.details());
    params_->setItem(row, kColFit, fit);
    auto fixed = [&](int col, const QString& text) {
        auto* item = new QTableWidgetItem(text);
        item->setFlags(Qt::ItemIsEnabled);
        item->setToolTip(look.details());
        params_->setItem(row, col, item);
    };
    fixed(kColKey, look.label);
    params_->item(row, kColKey)->setData(Qt::UserRole, QString::fromStdString(key));
    fixed(kColUnit, look.unit);
    fixed(kColNominal, look.text(window_->parameters().get(key)));
    for (int col : {kColLo, kColHi}) {
        auto* item = new QTableWidgetItem;
        setBoundCell(item, look, col == kColLo ? p.lo : p.hi);
        item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsEditable | Qt::ItemIsSelectable);
        params_->setItem(row, col, item);
    }
    filling_ = false;
}

int CalibrateDialog::parameterRow(const std::string& key) const {
    const QString k = QString::fromStdString(key);
    for (int r = 0; r < params_->rowCount(); ++r) {
        if (params_->item(r, kColKey)->data(Qt::UserRole).toString() == k) return r;
    }
    return -1;
}

calibrate::FitParameter CalibrateDialog::rowParameter(int row) const {
    const std::string key = params_->item(row, kColKey)->data(Qt::UserRole).toString().toStdString();
    const ParameterLook look = parameterLook(key);
    calibrate::FitParameter p;
    p.key = key;
    for (int col : {kColLo, kColHi}) {
        const QTableWidgetItem* item = params_->item(row, col);
        const QString text = item->text();
        const std::optional<double> v =
            text == item->data(kBoundTextRole).toString() ? std::optional<double>(item->data(kBoundSiRole).toDouble())
                                                          : look.parse(text);
        if (!v) {
            throw std::invalid_argument(tr("%1: %2 bound '%3' is not a number (%4)")
                                            .arg(look.label, col == kColLo ? tr("low") : tr("high"), text, look.unit)
                                            .toStdString());
        }
        (col == kColLo ? p.lo : p.hi) = *v;
    }
    calibrate::checkFitParameter(p);
    return p;
}

void CalibrateDialog::validateRow(int row) {
    QString error;
    try {
        (void)rowParameter(row);
    } catch (const std::exception& e) {
        error = QString::fromStdString(e.what());
    }
    filling_ = true;
    for (int col : {kColLo, kColHi}) {
        QTableWidgetItem* item = params_->item(row, col);
        item->setBackground(error.isEmpty() ? QBrush() : QBrush(kRefusedBackground));
        item->setToolTip(error);
    }
    filling_ = false;
    if (!error.isEmpty()) setStatus(error, true);
}

bool CalibrateDialog::setParameterChecked(const std::string& key, bool checked) {
    int row = parameterRow(key);
    if (row < 0) {
        try {
            addParameterRow(key, checked);
        } catch (const std::exception& e) {
            setStatus(QString::fromStdString(e.what()), true);
            return false;
        }
        const int i = moreKeys_->findData(QString::fromStdString(key));
        if (i >= 0) moreKeys_->removeItem(i);
        row = params_->rowCount() - 1;
        params_->scrollToItem(params_->item(row, kColKey));
    }
    params_->item(row, kColFit)->setCheckState(checked ? Qt::Checked : Qt::Unchecked);
    updateButtons();
    return true;
}

bool CalibrateDialog::setBounds(const std::string& key, const QString& lo, const QString& hi) {
    const int row = parameterRow(key);
    if (row < 0 && !setParameterChecked(key, false)) return false;
    const int r = row < 0 ? params_->rowCount() - 1 : row;
    filling_ = true;
    params_->item(r, kColLo)->setText(lo);
    params_->item(r, kColHi)->setText(hi);
    filling_ = false;
    validateRow(r);
    return params_->item(r, kColLo)->toolTip().isEmpty();
}

std::vector<std::string> CalibrateDialog::checkedParameters() const {
    std::vector<std::string> out;
    for (int r = 0; r < params_->rowCount(); ++r) {
        if (params_->item(r, kColFit)->checkState() == Qt::Checked) {
            out.push_back(params_->item(r, kColKey)->data(Qt::UserRole).toString().toStdString());
        }
    }
    return out;
}

void CalibrateDialog::setMethod(calibrate::FitMethod method) {
    method_->setCurrentIndex(method_->findData(static_cast<int>(method)));
}
void CalibrateDialog::setWindow_s(double seconds) { window_s_->setValue(seconds); }
void CalibrateDialog::setMaxEvaluations(int n) { maxEval_->setValue(n); }

void CalibrateDialog::addRecordingRow(const QString& name, const QString& path, const QString& toolTip) {
    io::RecordingInfo info;
    io::RecordingSummary summary;
    {
        // Read on the GUI thread: about 2 µs a row and lane (a 15 s, 1 kHz recording in 20 ms; an
        // hour of a rig's one lane in some seconds), under a busy cursor.
        QGuiApplication::setOverrideCursor(Qt::WaitCursor);
        const auto restore = qScopeGuard([] { QGuiApplication::restoreOverrideCursor(); });
        summary = io::summarizeRecording(path.toStdString(), &info);  // throws for a bad file
    }
    const int row = recordings_->rowCount();
    recordings_->insertRow(row);
    const QString events = eventsText(summary);
    const QStringList cells{name, durationText(summary), suppliesText(info), events};
    for (int c = 0; c < kRecCount; ++c) {
        auto* item = new QTableWidgetItem(cells[c]);
        item->setToolTip(c == kRecEvents ? eventsToolTip(summary) : toolTip);
        if (c == kRecFile) item->setData(Qt::UserRole, path);
        if (c == kRecEvents && hasEvents(summary)) item->setForeground(QColor(0xa0, 0x40, 0x00));
        recordings_->setItem(row, c, item);
    }
    setStatus(hasEvents(summary) ? tr("added %1: %2 (tripped rows are left out of the fit)").arg(name, events)
                                 : tr("added %1").arg(name));
    updateButtons();
}

bool CalibrateDialog::addRecording(const QString& path) {
    const QFileInfo fi(path);
    const QString suffix = fi.suffix().toLower();
    if (suffix != "csv" && suffix != "mat") {
        setStatus(tr("%1: a recording is a .csv or .mat file").arg(path), true);
        return false;
    }
    if (!fi.isFile()) {
        setStatus(tr("%1: no such file").arg(path), true);
        return false;
    }
    const QString abs = fi.absoluteFilePath();
    if (recordings().contains(abs)) {
        setStatus(tr("%1 is already in the list").arg(fi.fileName()), true);
        return false;
    }
    try {
        addRecordingRow(fi.fileName(), abs, abs);
    } catch (const std::exception& e) {
        setStatus(tr("Not added: %1").arg(QString::fromStdString(e.what())), true);
        return false;
    }
    return true;
}

bool CalibrateDialog::addShownRun() {
    const session::RunRecord* run = window_->shownRun();
    if (!run || !run->hasSamples()) {
        setStatus(tr("No run with samples is shown (run one, or show one in the Runs panel)."), true);
        return false;
    }
    if (window_->bridge()->isActive()) {
        setStatus(tr("A run is still recording: stop it first."), true);
        return false;
    }
    const QString label = QString::fromStdString(run->label);
    QString path;
    if (!run->recordingPath.empty() && QFileInfo::exists(QString::fromStdString(run->recordingPath))) {
        path = QString::fromStdString(run->recordingPath);  // a rig run: its full-rate recording
    } else {
        if (!tmp_.isValid()) {
            setStatus(tr("No temporary folder for the export: %1").arg(tmp_.errorString()), true);
            return false;
        }
        path = tmp_.filePath(QStringLiteral("run-%1.csv").arg(run->id));
        try {
            session::exportRunCsv(path.toStdString(), *run);
        } catch (const std::exception& e) {
            setStatus(tr("%1: cannot export it for the fit: %2").arg(label, QString::fromStdString(e.what())), true);
            return false;
        }
    }
    if (recordings().contains(QFileInfo(path).absoluteFilePath())) {
        setStatus(tr("%1 is already in the list").arg(label), true);
        return false;
    }
    try {
        addRecordingRow(tr("%1 (shown run)").arg(label), QFileInfo(path).absoluteFilePath(),
                        QString::fromStdString(run->describe()));
    } catch (const std::exception& e) {
        setStatus(tr("Not added: %1").arg(QString::fromStdString(e.what())), true);
        return false;
    }
    return true;
}

void CalibrateDialog::removeRecording(int row) {
    recordings_->removeRow(row);
    updateButtons();
}

QStringList CalibrateDialog::recordings() const {
    QStringList out;
    for (int i = 0; i < recordings_->rowCount(); ++i) out << recordings_->item(i, kRecFile)->data(Qt::UserRole).toString();
    return out;
}

int CalibrateDialog::estimatedEvaluations(const calibrate::FitOptions& o) const {
    const int n = static_cast<int>(o.parameters.size());
    // The engine's budget (Calibration.h, FitOptions::maxEvaluations).
    const int local = 100 * n + 100;
    const int budget = o.maxEvaluations > 0 ? o.maxEvaluations
                       : o.method == calibrate::FitMethod::Local ? local
                                                                  : 400 * n + local;
    return budget + n;  // + the confidence's forward differences, one per parameter
}

bool CalibrateDialog::start() {
    if (isRunning()) {
        setStatus(tr("A fit is running: cancel it first."), true);
        return false;
    }
    calibrate::FitOptions o;
    o.base = window_->parameters();
    o.window_s = window_s_->value();
    o.method = static_cast<calibrate::FitMethod>(method_->currentData().toInt());
    o.maxEvaluations = maxEval_->value();
    o.compared.clear();
    for (std::size_t i = 0; i < calibrate::kFitSignalCount; ++i) {
        if (signalBoxes_[i]->isChecked()) o.compared.push_back(static_cast<calibrate::FitSignal>(i));
    }
    try {
        if (recordings_->rowCount() == 0) throw std::invalid_argument(tr("Add a recording to fit first.").toStdString());
        if (o.compared.empty()) throw std::invalid_argument(tr("Tick at least one signal to compare.").toStdString());
        for (int r = 0; r < params_->rowCount(); ++r) {
            // The nominal is the window's value now (it may have been edited since the dialog opened).
            const std::string key = params_->item(r, kColKey)->data(Qt::UserRole).toString().toStdString();
            const ParameterLook look = parameterLook(key);
            filling_ = true;
            params_->item(r, kColNominal)->setText(look.text(o.base.get(key)));
            filling_ = false;
            if (params_->item(r, kColFit)->checkState() != Qt::Checked) continue;
            calibrate::FitParameter p = rowParameter(r);
            const double v = o.base.get(key);
            if (v < p.lo || v > p.hi) {
                throw std::invalid_argument(tr("%1: the model's value %2 is outside the bounds [%3, %4]: widen them")
                                                .arg(look.label, look.withUnit(v), look.text(p.lo), look.text(p.hi))
                                                .toStdString());
            }
            o.parameters.push_back(std::move(p));
        }
        if (o.parameters.empty()) throw std::invalid_argument(tr("Tick at least one parameter to fit.").toStdString());
    } catch (const std::exception& e) {
        filling_ = false;
        setStatus(QString::fromStdString(e.what()), true);
        return false;
    }

    running_ = o;
    expected_ = estimatedEvaluations(o);
    result_.reset();
    trace_ = {};
    applied_ = false;
    cost_.clear();
    drained_ = 0;
    shared_ = {};
    stop_ = false;
    results_->setRowCount(0);
    results_->setMinimumHeight(70);
    summary_->setContent({});
    warnings_->setContent({});
    warnings_->hide();
    plots_->setCurrentIndex(0);  // the cost curve while fitting
    costPlot_->setTraceData(costTrace_, {});
    for (int t : overlayTraces_) overlayPlot_->setTraceData(t, {});
    progress_->setRange(0, expected_);
    progress_->setValue(0);
    progress_->setFormat(tr("%v of ~%m evaluations"));

    std::vector<std::string> paths;
    for (const QString& p : recordings()) paths.push_back(p.toStdString());
    worker_ = std::thread([this, paths, o] {
        Shared out;
        try {
            std::vector<calibrate::FitRecording> recs;
            for (const auto& p : paths) {
                if (stop_) break;
                recs.push_back(calibrate::loadFitRecording(p, {}, o.window_s));
            }
            if (recs.size() == paths.size()) {
                out.result = calibrate::fit(recs, o, &stop_, [this](const calibrate::FitProgress& p) {
                    const std::lock_guard lock(mutex_);
                    shared_.bestCost.push_back(p.bestCost);
                    shared_.evaluation = p.evaluation;
                    shared_.phase = p.phase;
                });
                // The overlay: two more passes over one lane, skipped when nobody will see them.
                if (!abandon_ && !recs.front().lanes.empty()) {
                    out.trace.before = calibrate::simulateLane(recs.front().lanes.front(), o.base, o);
                    out.trace.after = calibrate::simulateLane(recs.front().lanes.front(), out.result->fitted, o);
                    out.trace.valid = true;
                }
            }
        } catch (const std::exception& e) {
            out.error = e.what();
        }
        const std::lock_guard lock(mutex_);
        shared_.result = std::move(out.result);
        shared_.trace = std::move(out.trace);
        shared_.error = std::move(out.error);
        shared_.done = true;
    });
    poll_->start();
    setStatus(tr("fitting %n parameter(s) to %1…", "", static_cast<int>(o.parameters.size()))
                  .arg(tr("%n recording(s)", "", static_cast<int>(paths.size()))));
    updateButtons();
    return true;
}

void CalibrateDialog::cancel() {
    if (!isRunning()) return;
    stop_ = true;
    setStatus(tr("cancelling: the fit stops at its next evaluation…"));
    updateButtons();
}

}  // namespace ehss::ui
