#include "RunsPanel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "Channels.h"
#include "experiment/RunReport.h"

namespace ehss::ui {

namespace {
QString num(double v, double scale, int decimals) {
    return std::isfinite(v) ? QString::number(v * scale, 'f', decimals) : QStringLiteral("–");
}
}  // namespace

RunsPanel::RunsPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("runsPanel");
    table_ = new QTableWidget(0, kColumnCount);
    table_->setObjectName("runsTable");
    table_->setHorizontalHeaderLabels({tr("Run"), tr("Experiment"), tr("Controller"), tr("Backend"), tr("Supply"),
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

void RunsPanel::updateButtons() {
    const bool any = selectedRun() != 0;
    show_->setEnabled(any);
    overlay_->setEnabled(any);
}

void RunsPanel::setRuns(const session::RunHistory& runs, int shownId, int overlayId) {
    const int selected = selectedRun();
    table_->setRowCount(0);
    auto addRow = [this](const session::RunRecord& run, const QString& supply, const QStringList& values, bool estimate,
                         const QString& mark) {
        const int row = table_->rowCount();
        table_->insertRow(row);
        QStringList cells = {QString::fromStdString(run.label) + mark, QString::fromStdString(run.experiment.id),
                             QString::fromStdString(run.controller), QString::fromStdString(run.backend), supply};
        cells += values;
        for (int c = 0; c < kColumnCount; ++c) {
            auto* it = new QTableWidgetItem(cells.value(c));
            it->setData(Qt::UserRole, run.id);
            if (c >= kEnergy) it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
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
                                                         : num(experiment::savingVsFixed(r, l.supply), 100, 1) + " %",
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
                   {num(r.paperVspc_J, 1e-3, 2), num(experiment::saving(r.paperVspc_J, r.paperFixed_J), 100, 1) + " %"}, true, mark);
        }
    }
    if (selected) selectRun(selected);
    updateButtons();
}

}  // namespace ehss::ui
