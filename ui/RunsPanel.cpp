#include "RunsPanel.h"

#include "CoreText.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "Channels.h"
#include "ParameterText.h"
#include "experiment/RunReport.h"
#include "model/PlantProfile.h"

namespace ehss::ui {

namespace {
QString num(double v, double scale, int decimals) {
    return std::isfinite(v) ? ui::num(v * scale, 'f', decimals) : QStringLiteral("–");
}
const char* const kProfileColumn = "profile";

// The plant a run ran on: its parameters' profile, or the rig's own.
QString runProfile(const session::RunRecord& run) {
    return run.hardware() ? RunsPanel::tr("rig") : coreText(model::describeProfile(run.params));
}

QString cellText(const session::RunRecord& run, const std::string& key) {
    if (key == kProfileColumn) return runProfile(run);
    const auto& spec = model::ParameterRegistry::instance().spec(key);
    return spec.choices.empty() ? displayValue(spec, run.params.get(key)) : displayValueWithUnit(spec, run.params.get(key));
}
}  // namespace

QString overlayLabel(const session::RunRecord& overlay, const session::RunRecord* shown) {
    const QString run = RunsPanel::tr("run %1").arg(overlay.id);
    if (!shown) return parameterText("vspc.alpha", overlay.params.get("vspc.alpha")) + QStringLiteral(" · ") + run;
    QStringList parts;
    if (overlay.experiment.id != shown->experiment.id) {
        parts << RunsPanel::tr("other experiment %1").arg(QString::fromStdString(overlay.experiment.id));
    }
    if (overlay.controller != shown->controller) parts << QString::fromStdString(overlay.controller);
    if (overlay.backend != shown->backend) parts << QString::fromStdString(overlay.backend);
    QStringList values;
    std::vector<std::string> keys = differingKeys(overlay.params, shown->params);
    // alpha first: what the study varies.
    std::stable_partition(keys.begin(), keys.end(), [](const std::string& k) { return k == "vspc.alpha"; });
    bool profileNamed = false;
    for (const auto& key : keys) {
        if (model::isProfileKey(key)) {
            if (!profileNamed) values << RunsPanel::tr("profile %1").arg(runProfile(overlay));
            profileNamed = true;
        } else {
            values << parameterText(key, overlay.params.get(key));
        }
    }
    if (values.size() > 3) {
        const auto more = values.size() - 3;
        values = values.mid(0, 3);
        values << RunsPanel::tr("+%1 more").arg(more);
    }
    parts += values;
    if (parts.isEmpty()) parts << RunsPanel::tr("same parameters");
    return parts.join(QStringLiteral(", ")) + QStringLiteral(" · ") + run;
}

RunsPanel::RunsPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("runsPanel");
    table_ = new QTableWidget(0, kColumnCount);
    table_->setObjectName("runsTable");
    table_->setHorizontalHeaderLabels({tr("Run"), tr("Experiment"), tr("Controller"), tr("Backend"), tr("alpha"), tr("Supply"),
                                       tr("Energy [kJ]"), tr("Saved vs fixed"), tr("max |e| [mm]"),
                                       tr("mean |e| [mm]"), tr("rms e [mm]"), tr("max margin [bar]"),
                                       tr("peak flow [L/min]")});
    table_->verticalHeader()->hide();
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustIgnored);
    show_ = new QPushButton(tr("Show"));
    show_->setObjectName("runsShow");
    show_->setToolTip(tr("Show the selected run in the charts and the energy panel"));
    overlay_ = new QPushButton(tr("Overlay"));
    overlay_->setObjectName("runsOverlay");
    overlay_->setToolTip(tr("Draw the selected run over the one shown"));
    clearOverlay_ = new QPushButton(tr("Clear overlay"));
    clearOverlay_->setObjectName("runsClearOverlay");
    note_ = new QLabel;
    note_->setObjectName("runsNote");
    note_->setStyleSheet("color: #7f8c8d;");
    note_->setWordWrap(true);
    table_->setMinimumWidth(200);
    note_->setText(tr("The last %1 runs are kept (samples, parameters, events).").arg(session::RunHistory::kMaxRuns));
    connect(show_, &QPushButton::clicked, this, [this] {
        if (const int id = selectedRun()) emit showRequested(id);
    });
    connect(overlay_, &QPushButton::clicked, this, [this] {
        if (const int id = selectedRun()) emit overlayRequested(id);
    });
    connect(clearOverlay_, &QPushButton::clicked, this, &RunsPanel::overlayCleared);
    connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
        if (const int id = runAt(row)) emit showRequested(id);
    });
    connect(table_, &QTableWidget::itemSelectionChanged, this, &RunsPanel::updateButtons);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(show_);
    buttons->addWidget(overlay_);
    buttons->addWidget(clearOverlay_);
    buttons->addWidget(note_, 1);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(4, 4, 4, 4);
    v->addLayout(buttons);
    v->addWidget(table_, 1);
    updateButtons();
}

int RunsPanel::runAt(int row) const {
    const QTableWidgetItem* it = row >= 0 && row < table_->rowCount() ? table_->item(row, kRun) : nullptr;
    return it ? it->data(Qt::UserRole).toInt() : 0;
}

int RunsPanel::selectedRun() const { return runAt(table_->currentRow()); }

void RunsPanel::selectRun(int id) {
    for (int r = 0; r < table_->rowCount(); ++r) {
        if (runAt(r) == id) {
            table_->selectRow(r);
            return;
        }
    }
}

int RunsPanel::parameterColumn(const std::string& key) const {
    if (key == "vspc.alpha") return kAlpha;
    for (std::size_t i = 0; i < differing_.size(); ++i) {
        if (differing_[i] == key) return kColumnCount + static_cast<int>(i);
    }
    return -1;
}

void RunsPanel::updateButtons() {
    const bool any = selectedRun() != 0;
    show_->setEnabled(any);
    overlay_->setEnabled(any);
}

void RunsPanel::setRuns(const session::RunHistory& runs, int shownId, int overlayId) {
    const int selected = selectedRun();
    table_->setRowCount(0);
    // A column for every parameter that differs between the runs listed (the profile's
    // factors as one), shown right after alpha.
    differing_.clear();
    if (runs.size() > 1) {
        const session::RunRecord& first = runs.at(0);
        auto differs = [&](auto value) {
            for (std::size_t i = 1; i < runs.size(); ++i) {
                if (value(runs.at(i)) != value(first)) return true;
            }
            return false;
        };
        if (differs([](const session::RunRecord& r) { return runProfile(r); })) differing_.emplace_back(kProfileColumn);
        for (const auto& spec : model::ParameterRegistry::instance().specs()) {
            if (spec.key == "vspc.alpha" || model::isProfileKey(spec.key)) continue;
            if (differs([&](const session::RunRecord& r) { return r.params.get(spec.key); })) differing_.push_back(spec.key);
        }
    }
    const int columns = kColumnCount + static_cast<int>(differing_.size());
    QHeaderView* header = table_->horizontalHeader();
    table_->setColumnCount(kColumnCount);  // the previous differing columns go, the fixed ones keep their order
    table_->setColumnCount(columns);
    for (int c = kColumnCount; c < columns; ++c) {
        const std::string& key = differing_[static_cast<std::size_t>(c - kColumnCount)];
        QString title = key == kProfileColumn ? tr("Profile") : parameterLabel(key);
        QString tip = key == kProfileColumn ? tr("Plant profile the run's parameters describe (rig: the rig's own plant)")
                                            : QString::fromStdString(key + ": " +
                                                                     model::ParameterRegistry::instance().spec(key).description);
        if (key != kProfileColumn) {
            const QString unit = displayUnit(model::ParameterRegistry::instance().spec(key));
            if (!unit.isEmpty()) title += QStringLiteral(" [%1]").arg(unit);
        }
        auto* h = new QTableWidgetItem(title);
        h->setToolTip(tip + tr("\n(differs between the listed runs)"));
        table_->setHorizontalHeaderItem(c, h);
        header->moveSection(header->visualIndex(c), header->visualIndex(kAlpha) + 1 + (c - kColumnCount));
    }
    auto addRow = [this, columns](const session::RunRecord& run, const QString& supply, const QStringList& values,
                                  bool estimate, const QString& mark) {
        const int row = table_->rowCount();
        table_->insertRow(row);
        // A run that ended early says so where it is listed (its figures cover what ran).
        const QString ended = run.result && !run.result->complete
                                  ? tr(" (incomplete: %1 of %2 s)")
                                        .arg(num(run.result->duration_s, 'f', 2), num(run.result->plannedDuration_s, 'f', 1))
                                  : QString();
        QStringList cells = {coreText(run.label) + ended + mark, QString::fromStdString(run.experiment.id),
                             QString::fromStdString(run.controller), QString::fromStdString(run.backend),
                             cellText(run, "vspc.alpha"), supply};
        cells += values;
        for (const auto& key : differing_) {
            while (cells.size() < kColumnCount) cells << QString();
            cells << cellText(run, key);
        }
        for (int c = 0; c < columns; ++c) {
            auto* it = new QTableWidgetItem(cells.value(c));
            it->setData(Qt::UserRole, run.id);
            if (c >= kEnergy || c == kAlpha) it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            if (estimate) {
                QFont f = it->font();
                f.setItalic(true);
                it->setFont(f);
                it->setToolTip(tr("Paper-style estimate from the driven lane's ps trace (not run)"));
            }
            table_->setItem(row, c, it);
        }
    };
    // Newest first.
    for (std::size_t i = runs.size(); i-- > 0;) {
        const session::RunRecord& run = runs.at(i);
        const QString mark = run.id == shownId ? tr(" (shown)") : run.id == overlayId ? tr(" (overlay)") : QString();
        if (!run.result) {
            addRow(run, tr("(running or stopped before the end)"), {}, false, mark);
            continue;
        }
        const auto& r = *run.result;
        for (const auto& l : r.lanes) {
            const auto& m = l.metrics;
            addRow(run, supplyTitle(static_cast<int>(l.supply)),
                   {num(l.energy_J, 1e-3, 2),
                    l.supply == model::SupplyKind::Fixed ? QStringLiteral("–")
                                                         : num(experiment::savingVsFixed(r, l.supply), 100.0, 1) + " %",
                    num(m.maxAbsError_m, 1e3, 3), num(m.meanAbsError_m(), 1e3, 3), num(m.rmsError_m(), 1e3, 3),
                    num(m.maxMargin_Pa, 1e-5, 2), num(m.peakPumpFlow_m3_s, 6e4, 1)},
                   false, mark);
        }
        // A hardware run drives one supply: the others as the paper accounts them.
        if (run.hardware() && !r.lane(model::SupplyKind::Fixed)) {
            addRow(run, supplyTitle(0) + tr(" (paper-style)"), {num(r.paperFixed_J, 1e-3, 2)}, true, mark);
        }
        if (run.hardware() && !r.lane(model::SupplyKind::Vspc) && r.paperFixed_J > 0) {
            addRow(run, supplyTitle(1) + tr(" (paper-style)"),
                   {num(r.paperVspc_J, 1e-3, 2), num(experiment::saving(r.paperVspc_J, r.paperFixed_J), 100.0, 1) + " %"}, true, mark);
        }
    }
    if (selected) selectRun(selected);
    updateButtons();
}

}  // namespace ehss::ui
