#include "TwinCommissioning.h"

#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMainWindow>
#include <QPushButton>
#include <QSettings>
#include <QTableWidget>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <cmath>

#include "BackendSettings.h"
#include "CoreText.h"
#include "Channels.h"
#include "EventLog.h"
#include "RunLibrary.h"
#include "SetupPanel.h"
#include "calibrate/TwinBaseline.h"
#include "experiment/SignalCatalogue.h"
#include "rig/ResidualMonitor.h"
#include "session/BackendFactory.h"
#include "session/RunHistory.h"

namespace ehss::ui {

namespace {

// QSettings: url -> the baseline's JSON text.
constexpr const char* kBaselines = "twin/baselines";

// The residual's display unit (mm, mm/s, bar), from the catalogue signal it is.
DisplayUnit residualUnit(std::size_t i) {
    static constexpr experiment::SignalId kResidual[] = {
        experiment::SignalId::ResidualPosition, experiment::SignalId::ResidualVelocity, experiment::SignalId::ResidualP1,
        experiment::SignalId::ResidualP2, experiment::SignalId::ResidualPs};
    return displayUnit(experiment::signal(kResidual[i]).unit);
}

QString unitText(const DisplayUnit& u) { return QString::fromUtf8(u.unit.data(), static_cast<qsizetype>(u.unit.size())); }

}  // namespace

TwinCommissioning::TwinCommissioning(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {}

nlohmann::json TwinCommissioning::baselineFor(const QString& url) const {
    const QString text = parts_.settings->value(kBaselines).toMap().value(url).toString();
    if (text.isEmpty()) return nullptr;
    try {
        nlohmann::json j = nlohmann::json::parse(text.toStdString());
        rig::twinBaselineFromJson(j, "settings");
        return j;
    } catch (const std::exception&) {
        return nullptr;  // a damaged entry is no commissioning
    }
}

void TwinCommissioning::keep(const QString& url, const nlohmann::json& baseline) {
    QVariantMap all = parts_.settings->value(kBaselines).toMap();
    if (baseline.is_null()) {
        all.remove(url);
    } else {
        rig::twinBaselineFromJson(baseline, "twin baseline");  // throws naming the field
        all.insert(url, QString::fromStdString(baseline.dump()));
    }
    parts_.settings->setValue(kBaselines, all);
    refresh();
}

void TwinCommissioning::applyTo(const QString& url, experiment::TwinOptions& twin) const {
    const nlohmann::json b = baselineFor(url);
    if (b.is_null()) {
        twin.monitor = rig::MonitorConfig{};
        twin.baseline.clear();
        return;
    }
    twin.monitor = rig::twinBaselineFromJson(b, "settings");
    twin.baseline = (tr("commissioned in ehss-lab: ") + describe(url)).toStdString();
}

QString TwinCommissioning::describe(const QString& url) const {
    const nlohmann::json b = baselineFor(url);
    if (b.is_null()) return tr("uncommissioned: built-in thresholds, which fit only a rig that is the model");
    const int runs = b.contains("sources") ? static_cast<int>(b["sources"].size()) : 0;
    const QString when = QString::fromStdString(b.value("commissioned_at", std::string()));
    return tr("commissioned on %n clean run(s), factor %1%2", "", runs)
        .arg(num(b.value("factor", 3.0), 'g', 3))
        .arg(when.isEmpty() ? QString() : tr(", %1").arg(when));
}

void TwinCommissioning::refresh() {
    const QString url = parts_.backend->url();
    const bool hardware = !session::BackendUrl::namesSimulation(url.toStdString());
    const bool commissioned = !baselineFor(url).is_null();
    parts_.setup->setTwinNote(hardware ? describe(url) : QString(), hardware && !commissioned);
}

nlohmann::json TwinCommissioning::compute(const std::vector<std::string>& recordings, double factor) {
    std::vector<calibrate::TwinBaselineRecording> recs;
    for (const auto& p : recordings) recs.push_back(calibrate::loadTwinBaselineRecording(p));
    calibrate::TwinBaselineOptions o;
    o.factor = factor;
    nlohmann::json j = calibrate::twinBaselineResultJson(calibrate::twinBaseline(recs, o));
    j["commissioned_at"] = QDateTime::currentDateTime().toString(QStringLiteral("yyyy-MM-dd HH:mm")).toStdString();
    return j;
}

QDialog* TwinCommissioning::openDialog() {
    const QString url = parts_.backend->url();
    auto* dlg = new QDialog(parts_.window);
    dlg->setObjectName("twinCommissionDialog");
    dlg->setAttribute(Qt::WA_DeleteOnClose);
    dlg->setWindowTitle(tr("Commission the shadow twin"));
    dlg->setWindowModality(Qt::WindowModal);
    auto* layout = new QVBoxLayout(dlg);
    auto* intro = new QLabel(
        tr("<b>%1</b><br>The twin's alarm thresholds from clean runs on this rig: each signal's threshold is the "
           "factor times the largest moving RMS its residual reached over the ticked runs (the computation of "
           "<tt>ehss-cli twin-baseline</tt>). Kept for this rig and saved with its setup; every run on it uses them. "
           "Now: %2.")
            .arg(url.toHtmlEscaped(), describe(url).toHtmlEscaped()));
    intro->setWordWrap(true);
    intro->setObjectName("twinCommissionIntro");
    layout->addWidget(intro);

    auto* runs = new QTreeWidget;
    runs->setObjectName("twinCommissionRuns");
    runs->setHeaderLabels({tr("Run"), tr("Experiment"), tr("Length"), tr("State")});
    runs->setRootIsDecorated(false);
    const session::RunHistory& history = parts_.library->runs();
    const session::RunRecord* live = parts_.library->recordingRun();
    for (std::size_t i = 0; i < history.size(); ++i) {
        const session::RunRecord& r = history.at(i);
        if (r.backend != url.toStdString() || r.recordingPath.empty() || &r == live) continue;
        const bool tripped = r.result && r.result->tripped;
        const bool complete = r.result && r.result->complete;
        const bool onDisk = QFileInfo::exists(QString::fromStdString(r.recordingPath));
        auto* item = new QTreeWidgetItem(
            {coreText(r.label), coreText(r.experiment.title.empty() ? r.experiment.id : r.experiment.title),
             r.result ? tr("%1 s").arg(num(r.result->duration_s, 'f', 1)) : QString(),
             !onDisk     ? tr("recording missing")
             : tripped   ? tr("tripped")
             : !complete ? tr("incomplete")
                         : tr("clean")});
        item->setData(0, Qt::UserRole, QString::fromStdString(r.recordingPath));
        item->setToolTip(0, QString::fromStdString(r.recordingPath));
        item->setFlags(onDisk ? item->flags() | Qt::ItemIsUserCheckable : item->flags() & ~Qt::ItemIsEnabled);
        item->setCheckState(0, onDisk && complete && !tripped ? Qt::Checked : Qt::Unchecked);
        runs->addTopLevelItem(item);
    }
    runs->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    layout->addWidget(new QLabel(tr("Recorded runs on this rig (tick the clean ones):")));
    layout->addWidget(runs, 1);

    auto* factor = new QDoubleSpinBox;
    factor->setObjectName("twinCommissionFactor");
    factor->setRange(calibrate::kBaselineFactorMin, calibrate::kBaselineFactorMax);
    factor->setDecimals(1);
    factor->setValue(3.0);
    factor->setToolTip(tr("Threshold = factor x the clean runs' largest moving RMS (at least the floor); allowed "
                          "[%1, %2]: below 1 a threshold is under the clean runs' own level")
                           .arg(num(calibrate::kBaselineFactorMin, 'g', 3), num(calibrate::kBaselineFactorMax, 'g', 3)));
    auto* form = new QFormLayout;
    form->addRow(tr("Factor"), factor);
    layout->addLayout(form);

    auto* table = new QTableWidget(static_cast<int>(rig::kTwinSignals), 4);
    table->setObjectName("twinCommissionResult");
    table->setHorizontalHeaderLabels({tr("Largest moving RMS"), tr("Threshold"), tr("Built-in"), tr("Unit")});
    for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
        const DisplayUnit u = residualUnit(i);
        table->setVerticalHeaderItem(static_cast<int>(i),
                                     new QTableWidgetItem(tr("r_%1").arg(rig::twinSignalName(static_cast<rig::TwinSignal>(i)))));
        table->setItem(static_cast<int>(i), 2, new QTableWidgetItem(num(rig::MonitorConfig{}.threshold[i] * u.scale, 'g', 3)));
        table->setItem(static_cast<int>(i), 3, new QTableWidgetItem(unitText(u)));
    }
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(table);

    auto* status = new QLabel;
    status->setObjectName("twinCommissionStatus");
    status->setWordWrap(true);
    layout->addWidget(status);

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    auto* computeBtn = buttons->addButton(tr("Compute"), QDialogButtonBox::ActionRole);
    computeBtn->setObjectName("twinCommissionCompute");
    auto* keepBtn = buttons->addButton(tr("Keep for this rig"), QDialogButtonBox::AcceptRole);
    keepBtn->setObjectName("twinCommissionKeep");
    keepBtn->setEnabled(false);
    auto* forget = buttons->addButton(tr("Forget (built-in thresholds)"), QDialogButtonBox::ResetRole);
    forget->setObjectName("twinCommissionForget");
    forget->setEnabled(!baselineFor(url).is_null());
    layout->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::rejected, dlg, &QDialog::reject);

    auto result = std::make_shared<nlohmann::json>();
    connect(computeBtn, &QPushButton::clicked, dlg, [=] {
        std::vector<std::string> paths;
        for (int k = 0; k < runs->topLevelItemCount(); ++k) {
            const QTreeWidgetItem* item = runs->topLevelItem(k);
            if (item->checkState(0) == Qt::Checked) paths.push_back(item->data(0, Qt::UserRole).toString().toStdString());
        }
        keepBtn->setEnabled(false);
        if (paths.empty()) {
            status->setText(tr("Tick at least one clean run recorded on this rig (record one first: every rig run is "
                               "recorded)."));
            return;
        }
        try {
            *result = compute(paths, factor->value());
        } catch (const std::exception& e) {
            status->setText(tr("Not computed: %1").arg(coreText(std::string(e.what()))));
            return;
        }
        for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
            const std::string name = rig::twinSignalName(static_cast<rig::TwinSignal>(i));
            const double scale = residualUnit(i).scale;
            table->setItem(static_cast<int>(i), 0,
                           new QTableWidgetItem(num((*result)["largest_moving_rms"][name].get<double>() * scale, 'g', 3)));
            table->setItem(static_cast<int>(i), 1,
                           new QTableWidgetItem(num((*result)["thresholds"][name].get<double>() * scale, 'g', 3)));
        }
        status->setText(tr("Computed from %n run(s), %1 rows judged. Keep it to use it for this rig.", "",
                           static_cast<int>(paths.size()))
                            .arg((*result)["rows_used"].get<std::size_t>()));
        keepBtn->setEnabled(true);
    });
    connect(keepBtn, &QPushButton::clicked, dlg, [=, this] {
        keep(url, *result);
        parts_.log->logEvent(QStringLiteral("twin"), tr("twin %1 (%2)").arg(describe(url), url));
        dlg->accept();
    });
    connect(forget, &QPushButton::clicked, dlg, [=, this] {
        keep(url, nullptr);
        parts_.log->logEvent(QStringLiteral("twin"), tr("twin baseline of %1 forgotten: %2").arg(url, describe(url)));
        dlg->accept();
    });
    dlg->resize(640, 520);
    dlg->show();
    return dlg;
}

}  // namespace ehss::ui
