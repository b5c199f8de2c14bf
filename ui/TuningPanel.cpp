#include "TuningPanel.h"

#include "CoreText.h"
#include "ParameterText.h"
#include "ParameterUndo.h"

#include <QAction>
#include <QEvent>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QTabWidget>
#include <QTableWidget>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace ehss::ui {

namespace {
constexpr int kSliderSteps = 1000;
const model::ParameterSpec& spec(const std::string& key) { return model::ParameterRegistry::instance().spec(key); }

QString tooltipFor(const model::ParameterSpec& s) {
    QString t = QString::fromStdString(s.description) + "\n" + QObject::tr("unit: %1").arg(QString::fromStdString(s.unit)) +
                "\n" + QObject::tr("range: %1").arg(QString::fromStdString(s.rangeText()));
    if (s.displayUnit != s.unit) t += "\n" + QObject::tr("shown in %1").arg(QString::fromStdString(s.displayUnit));
    return t;
}

QString structuralText(const std::string& key) {
    return QObject::tr("%1 is structural: it is read when a run starts and cannot change during the run; stop the "
                       "run to change it")
        .arg(QString::fromStdString(key));
}

// The values that differ from their defaults and may change now (structural ones not during a run).
std::vector<std::pair<std::string, double>> toDefaults(const model::ParameterSet& params,
                                                       const model::ParameterSet& defaults, bool running) {
    std::vector<std::pair<std::string, double>> out;
    const auto& specs = model::ParameterRegistry::instance().specs();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        if ((running && !specs[i].liveTunable) || params.at(i) == defaults.at(i)) continue;
        out.emplace_back(specs[i].key, defaults.at(i));
    }
    return out;
}
}  // namespace

std::vector<std::string> TuningPanel::tuningKeys(control::ControllerKind kind) {
    std::vector<std::string> keys = {"vspc.alpha", "vspc.sigma1", "vspc.sigma2", "supply.p_margin"};
    switch (kind) {
        case control::ControllerKind::Absmc:
            keys.insert(keys.end(), {"absmc.k1", "absmc.k2", "absmc.k3", "absmc.delta1", "absmc.delta2"});
            break;
        case control::ControllerKind::Smc:
            keys.insert(keys.end(), {"smc.lambda", "smc.eta", "smc.phi"});
            break;
        case control::ControllerKind::Pid:
            keys.insert(keys.end(), {"pid.kp", "pid.ki", "pid.kd"});
            break;
    }
    return keys;
}

TuningPanel::TuningPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("tuningPanel");
    message_ = new QLabel;
    message_->setObjectName("tuningMessage");
    message_->setWordWrap(true);
    message_->setStyleSheet("QLabel { color: #b03a2e; background: #fdedec; border: 1px solid #f5b7b1; padding: 4px; }");
    message_->hide();
    buildRows();
    buildTable();
    setController(controller_);
}

QString TuningPanel::displayText(const std::string& key, double si) const {
    const auto& s = spec(key);
    return num(si * s.displayScale, 'g', 6);
}

int TuningPanel::sliderPos(const Row& r, double v) const {
    double f = 0.0;
    if (r.log) f = (std::log(std::max(v, r.lo)) - std::log(r.lo)) / (std::log(r.hi) - std::log(r.lo));
    else f = (v - r.lo) / (r.hi - r.lo);
    return static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * kSliderSteps));
}

double TuningPanel::sliderValue(const Row& r, int pos) const {
    const double f = static_cast<double>(pos) / kSliderSteps;
    double v = r.log ? std::exp(std::log(r.lo) + f * (std::log(r.hi) - std::log(r.lo))) : r.lo + f * (r.hi - r.lo);
    // Three significant digits: slider values read well and land on round numbers.
    if (v != 0.0) {
        const double mag = std::pow(10.0, std::floor(std::log10(std::abs(v))) - 2);
        v = std::round(v / mag) * mag;
    }
    return v;
}

void TuningPanel::buildRows() {
    std::vector<std::string> all = tuningKeys(control::ControllerKind::Absmc);
    for (auto k : {control::ControllerKind::Smc, control::ControllerKind::Pid}) {
        for (const auto& key : tuningKeys(k)) {
            if (std::find(all.begin(), all.end(), key) == all.end()) all.push_back(key);
        }
    }
    auto* page = new QWidget;
    page->setObjectName("tuningRows");
    auto* grid = new QGridLayout(page);
    grid->setContentsMargins(6, 6, 6, 6);
    grid->setHorizontalSpacing(8);
    grid->setVerticalSpacing(4);
    for (const auto& key : all) {
        const auto& s = spec(key);
        Row r;
        r.key = key;
        const double def = s.defaultValue;
        if (def > 0 && s.max / def > 20.0) {
            r.log = true;
            r.lo = std::max(s.min > 0 ? s.min : def / 10.0, def / 10.0);
            r.hi = std::min(s.max, def * 10.0);
        } else {
            r.lo = s.min;
            r.hi = s.max;
        }
        const QString name = QString::fromStdString(key.substr(key.find('.') + 1));
        r.label = new QLabel(QStringLiteral("<b>%1</b> <span style='color:#7f8c8d'>[%2]</span>")
                                 .arg(name, QString::fromStdString(s.displayUnit == "1" ? "-" : s.displayUnit)));
        r.label->setToolTip(tooltipFor(s));
        r.slider = new QSlider(Qt::Horizontal);
        r.slider->setObjectName(QString::fromStdString("slider-" + key));
        r.slider->setRange(0, kSliderSteps);
        r.slider->setMinimumWidth(kMinSliderWidth);
        r.slider->setToolTip(tooltipFor(s) + (r.log ? tr("\nslider: logarithmic") : QString()));
        r.edit = new QLineEdit;
        r.edit->setObjectName(QString::fromStdString("edit-" + key));
        r.edit->setToolTip(tooltipFor(s));
        // Six significant digits in the worst case ("-0.000123457") fit without clipping.
        r.edit->setFixedWidth(r.edit->fontMetrics().horizontalAdvance(QStringLiteral("-0.00888888")) + 14);
        r.edit->setAlignment(Qt::AlignRight);
        r.restore = new QAction(tr("Restore default"), this);
        r.restore->setObjectName(QString::fromStdString("restoreDefault-" + key));
        connect(r.restore, &QAction::triggered, this, [this, key] { restoreDefault(key); });
        for (QWidget* w : {static_cast<QWidget*>(r.label), static_cast<QWidget*>(r.slider)}) {
            w->addAction(r.restore);
            w->setContextMenuPolicy(Qt::ActionsContextMenu);
        }
        r.edit->setContextMenuPolicy(Qt::CustomContextMenu);
        connect(r.edit, &QLineEdit::customContextMenuRequested, this, [this, idx = rows_.size()](const QPoint& at) {
            QMenu* m = rows_[idx].edit->createStandardContextMenu();
            m->setAttribute(Qt::WA_DeleteOnClose);
            m->addSeparator();
            m->addAction(rows_[idx].restore);
            m->popup(rows_[idx].edit->mapToGlobal(at));
        });
        // A row is its three widgets; container hides them together.
        r.container = r.label;
        const std::size_t idx = rows_.size();
        connect(r.slider, &QSlider::valueChanged, this, [this, idx](int pos) {
            if (updating_ || rows_[idx].slider->isSliderDown()) return;
            apply(rows_[idx].key, sliderValue(rows_[idx], pos));
        });
        connect(r.slider, &QSlider::sliderReleased, this, [this, idx] {
            apply(rows_[idx].key, sliderValue(rows_[idx], rows_[idx].slider->value()));
        });
        connect(r.edit, &QLineEdit::editingFinished, this, [this, idx] {
            if (updating_) return;
            enter(rows_[idx].key, rows_[idx].edit->text());
        });
        rows_.push_back(r);
    }
    grid_ = grid;
    layRows(false);
    scroll_ = new QScrollArea;
    scroll_->setObjectName("tuningScroll");
    scroll_->setWidget(page);
    scroll_->setWidgetResizable(true);
    scroll_->setFrameShape(QFrame::NoFrame);
    scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // One line per row when there is room, two (name above slider and value) when narrow;
    // never narrower than the two-line rows need (slider >= kMinSliderWidth).
    int labelW = 0;
    for (const auto& r : rows_) labelW = std::max(labelW, r.label->sizeHint().width());
    const int edgeW = grid->contentsMargins().left() + grid->contentsMargins().right() +
                      scroll_->verticalScrollBar()->sizeHint().width() + 2;
    const int editW = rows_.front().edit->width();
    twoLineWidth_ = std::max(labelW, kMinSliderWidth + 8 + editW) + edgeW;
    oneLineWidth_ = labelW + 8 + kMinSliderWidth + 8 + editW + edgeW;
    scroll_->setMinimumWidth(twoLineWidth_);
    scroll_->installEventFilter(this);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(0, 0, 0, 0);
    auto* hint = new QLabel(tr("Changes take effect at the next control tick and are logged with the run."));
    hint->setWordWrap(true);
    hint->setStyleSheet("color: #7f8c8d; padding: 4px 6px;");
    auto* restoreAll = new QPushButton(tr("Restore all defaults"));
    restoreAll->setObjectName("restoreAllDefaults");
    restoreAll->setToolTip(tr("Every parameter back to the experiment's default (logged as edits; structural "
                              "parameters stay during a run)"));
    undo_ = new ParameterUndo(this, {[this](const ParameterUndo::Values& v) { return applyValues(v); },
                                     [this](const std::string& key) { return params_.get(key); },
                                     [](const std::string& key, double v) { return parameterText(key, v); },
                                     [this](const QString& text) { refuse(text); }});
    for (auto& r : rows_) undo_->watch(r.edit);
    connect(restoreAll, &QPushButton::clicked, this, [this] { askRestoreAllDefaults(); });
    auto* bottom = new QHBoxLayout;
    bottom->setContentsMargins(6, 0, 6, 4);
    bottom->addStretch(1);
    bottom->addWidget(restoreAll);
    v->addWidget(hint);
    v->addWidget(scroll_, 1);
    v->addLayout(bottom);
    v->addWidget(message_);  // below the rows: showing it moves no row
}

void TuningPanel::buildTable() {
    allPage_ = new QWidget;
    allPage_->setObjectName("allParametersPage");
    table_ = new QTableWidget(allPage_);
    table_->setObjectName("parameterTable");
    table_->setMinimumWidth(200);
    table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustIgnored);
    allPage_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    const auto& specs = model::ParameterRegistry::instance().specs();
    table_->setColumnCount(4);
    table_->setHorizontalHeaderLabels({tr("Parameter"), tr("Value"), tr("Unit"), tr("Range (SI)")});
    table_->setRowCount(static_cast<int>(specs.size()));
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setStretchLastSection(true);
    updating_ = true;
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const auto& s = specs[i];
        const int r = static_cast<int>(i);
        auto* k = new QTableWidgetItem(QString::fromStdString(s.key));
        k->setFlags(k->flags() & ~Qt::ItemIsEditable);
        k->setToolTip(tooltipFor(s));
        auto* v = new QTableWidgetItem;
        v->setToolTip(tooltipFor(s));
        auto* u = new QTableWidgetItem(QString::fromStdString(s.displayUnit));
        u->setFlags(u->flags() & ~Qt::ItemIsEditable);
        auto* rg = new QTableWidgetItem(QString::fromStdString(s.rangeText()));
        rg->setFlags(rg->flags() & ~Qt::ItemIsEditable);
        table_->setItem(r, 0, k);
        table_->setItem(r, 1, v);
        table_->setItem(r, 2, u);
        table_->setItem(r, 3, rg);
        tableRow_[s.key] = r;
    }
    updating_ = false;
    table_->resizeColumnsToContents();
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (updating_ || item->column() != 1) return;
        const std::string key = table_->item(item->row(), 0)->text().toStdString();
        enter(key, item->text());
    });
    table_->setContextMenuPolicy(Qt::CustomContextMenu);
    tableMenu_ = new QMenu(table_);
    tableMenu_->setObjectName("parameterTableMenu");
    connect(table_, &QTableWidget::customContextMenuRequested, this, &TuningPanel::showTableMenu);
    auto* v = new QVBoxLayout(allPage_);
    v->setContentsMargins(0, 0, 0, 0);
    auto* msg = new QLabel(tr("Every parameter (values in the display unit). Edit a value to change it."));
    msg->setStyleSheet("color: #7f8c8d; padding: 4px 6px;");
    v->addWidget(msg);
    v->addWidget(table_, 1);
}

void TuningPanel::setParameters(const model::ParameterSet& params) {
    params_ = params;
    for (const auto& s : model::ParameterRegistry::instance().specs()) refresh(s.key);
    table_->resizeColumnToContents(1);
    message_->hide();
}

void TuningPanel::setDefaults(const model::ParameterSet& defaults) {
    defaults_ = defaults;
    updateRestoreTexts();
}

void TuningPanel::updateRestoreTexts() {
    for (auto& r : rows_) {
        const auto& s = spec(r.key);
        r.restore->setText(tr("Restore default (%1 %2)")
                               .arg(displayText(r.key, defaults_.get(r.key)),
                                    QString::fromStdString(s.displayUnit == "1" ? "" : s.displayUnit))
                               .trimmed());
    }
}

void TuningPanel::showTableMenu(const QPoint& pos) {
    const int row = table_->rowAt(pos.y());
    if (row < 0) return;
    const std::string key = table_->item(row, 0)->text().toStdString();
    tableMenu_->clear();
    QAction* a = tableMenu_->addAction(tr("Restore default of %1 (%2 %3)")
                                           .arg(QString::fromStdString(key), displayText(key, defaults_.get(key)),
                                                QString::fromStdString(spec(key).displayUnit)),
                                       this, [this, key] { restoreDefault(key); });
    a->setObjectName("restoreDefaultRow");
    a->setEnabled(!(running_ && !spec(key).liveTunable));
    tableMenu_->addAction(tr("Restore all defaults…"), this, [this] { askRestoreAllDefaults(); });
    tableMenu_->popup(table_->viewport()->mapToGlobal(pos));
}

void TuningPanel::setRunning(bool running) {
    if (running == running_) return;
    running_ = running;
    updating_ = true;
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        if (s.liveTunable) continue;
        const auto it = tableRow_.find(s.key);
        if (it == tableRow_.end()) continue;
        for (int c = 0; c < table_->columnCount(); ++c) {
            QTableWidgetItem* item = table_->item(it->second, c);
            if (c == 1) item->setFlags(running ? item->flags() & ~Qt::ItemIsEditable : item->flags() | Qt::ItemIsEditable);
            item->setForeground(running ? palette().brush(QPalette::Disabled, QPalette::Text) : palette().text());
            item->setToolTip(running ? structuralText(s.key) + "\n\n" + tooltipFor(s) : tooltipFor(s));
        }
    }
    for (auto& r : rows_) {
        const bool locked = running && !spec(r.key).liveTunable;
        r.slider->setEnabled(!locked);
        r.edit->setEnabled(!locked);
    }
    updating_ = false;
}

bool TuningPanel::refuseIfStructural(const std::string& key) {
    if (!running_ || spec(key).liveTunable) return false;
    refuse(structuralText(key));
    refresh(key);
    return true;
}

bool TuningPanel::restoreDefault(const std::string& key) {
    if (model::ParameterRegistry::instance().find(key)) return apply(key, defaults_.get(key));
    refuse(tr("unknown parameter '%1'").arg(QString::fromStdString(key)));
    return false;
}

int TuningPanel::restoreAllDefaults() {
    const auto values = toDefaults(params_, defaults_, running_);
    return applyValues(values) ? static_cast<int>(values.size()) : -1;
}

QMessageBox* TuningPanel::askRestoreAllDefaults() {
    const auto values = toDefaults(params_, defaults_, running_);
    if (values.empty()) {
        refuse(tr("Every parameter that may change now is at its default already."));
        return nullptr;
    }
    return askToApply(this, tr("Restore all defaults"), tr("Restore"), values, params_, [this] { restoreAllDefaults(); });
}

bool TuningPanel::applyValues(const std::vector<std::pair<std::string, double>>& values) {
    model::ParameterSet next = params_;
    try {
        for (const auto& [key, value] : values) {
            if (refuseIfStructural(key)) return false;
            next.set(key, value);
        }
        next.validate();
    } catch (const std::exception& e) {
        refuse(tr("not applied: %1").arg(QString::fromUtf8(e.what())));
        return false;
    }
    const model::ParameterSet before = params_;
    params_ = next;
    message_->hide();
    std::vector<ParameterChange> changes;
    for (const auto& [key, value] : values) {
        refresh(key);
        if (before.get(key) != value) changes.push_back({key, before.get(key), value});
    }
    for (const auto& c : changes) emit parameterEdited(QString::fromStdString(c.key), c.before, c.after);
    undo_->record(changes);
    return true;
}

void TuningPanel::setController(control::ControllerKind kind) {
    controller_ = kind;
    const auto keys = tuningKeys(kind);
    for (auto& r : rows_) {
        const bool show = std::find(keys.begin(), keys.end(), r.key) != keys.end();
        for (QWidget* w : {static_cast<QWidget*>(r.label), static_cast<QWidget*>(r.slider), static_cast<QWidget*>(r.edit)}) {
            w->setVisible(show);
        }
    }
}

void TuningPanel::layRows(bool twoLines) {
    if (grid_->count() > 0 && twoLines == twoLines_) return;
    twoLines_ = twoLines;
    for (auto& r : rows_) {
        for (QWidget* w : {static_cast<QWidget*>(r.label), static_cast<QWidget*>(r.slider), static_cast<QWidget*>(r.edit)}) {
            grid_->removeWidget(w);
        }
    }
    for (int c = 0; c < 3; ++c) grid_->setColumnStretch(c, 0);
    int row = 0;
    for (auto& r : rows_) {
        if (twoLines) {
            grid_->addWidget(r.label, row++, 0, 1, 2);
            grid_->addWidget(r.slider, row, 0);
            grid_->addWidget(r.edit, row++, 1);
        } else {
            grid_->addWidget(r.label, row, 0);
            grid_->addWidget(r.slider, row, 1);
            grid_->addWidget(r.edit, row++, 2);
        }
    }
    for (int i = 0; i < grid_->rowCount(); ++i) grid_->setRowStretch(i, 0);
    grid_->setRowStretch(row, 1);
    grid_->setColumnStretch(twoLines ? 0 : 1, 1);
}

bool TuningPanel::eventFilter(QObject* watched, QEvent* e) {
    if (watched == scroll_ && e->type() == QEvent::Resize) layRows(scroll_->width() < oneLineWidth_);
    return QWidget::eventFilter(watched, e);
}

void TuningPanel::refresh(const std::string& key) {
    updating_ = true;
    const double v = params_.get(key);
    for (auto& r : rows_) {
        if (r.key != key) continue;
        r.slider->setValue(sliderPos(r, v));
        r.edit->setText(displayText(key, v));
    }
    if (auto it = tableRow_.find(key); it != tableRow_.end() && table_) {
        table_->item(it->second, 1)->setText(displayText(key, v));
    }
    updating_ = false;
}

void TuningPanel::refuse(const QString& text) {
    message_->setText(text);
    message_->show();
}
QString TuningPanel::message() const { return message_->isVisible() ? message_->text() : QString(); }

bool TuningPanel::enter(const std::string& key, const QString& displayText) {
    if (!model::ParameterRegistry::instance().find(key)) {
        refuse(tr("unknown parameter '%1'").arg(QString::fromStdString(key)));
        return false;
    }
    if (refuseIfStructural(key)) return false;
    const auto& s = spec(key);
    bool ok = false;
    QString t = displayText.trimmed();
    double shown = QLocale().toDouble(t, &ok);
    if (!ok) shown = QLocale::c().toDouble(t, &ok);
    if (!ok || !std::isfinite(shown)) {
        refuse(tr("%1: '%2' is not a number; allowed %3 (shown in %4)")
                   .arg(QString::fromStdString(key), t, QString::fromStdString(s.rangeText()),
                        QString::fromStdString(s.displayUnit)));
        refresh(key);
        return false;
    }
    return apply(key, shown / s.displayScale);
}

bool TuningPanel::apply(const std::string& key, double value) {
    if (refuseIfStructural(key)) return false;
    const double old = params_.get(key);
    if (value == old) {
        message_->hide();
        refresh(key);
        return true;
    }
    model::ParameterSet next = params_;
    try {
        next.set(key, value);
        next.validate();
    } catch (const std::exception& e) {
        const auto& s = spec(key);
        refuse(QString::fromUtf8(e.what()) + tr(" (shown in %1: %2 x SI)")
                                                   .arg(QString::fromStdString(s.displayUnit))
                                                   .arg(s.displayScale));
        refresh(key);  // the previous value stays
        return false;
    }
    params_ = next;
    message_->hide();
    refresh(key);
    emit parameterEdited(QString::fromStdString(key), old, value);
    undo_->record({{key, old, value}});
    return true;
}

}  // namespace ehss::ui
