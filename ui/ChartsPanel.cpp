#include "ChartsPanel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QDateTime>
#include <QEvent>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>

#include "Decimate.h"
#include "ElidedLabel.h"
#include "session/SampleStore.h"
#include "model/PlantParams.h"
#include "plot/NiceTicks.h"
#include "CoreText.h"
#include "plot/Plot.h"

namespace ehss::ui {

namespace {
const QColor kBlue(0x1f, 0x77, 0xb4);
const QColor kDark(0x34, 0x3a, 0x40);
const QColor kRed(0xd6, 0x27, 0x28);
const QColor kPurple(0x94, 0x67, 0xbd);
const QColor kTeal(0x17, 0xbe, 0xcf);
const QColor kGrey(0xa0, 0xa8, 0xae);
// The overlay run: near-black, half transparent, dash-dot (no channel draws dash-dot, and the
// margin's purple dots stay distinct from it).
const QColor kOverlay(0x20, 0x20, 0x20, 150);
constexpr Qt::PenStyle kOverlayStyle = Qt::DashDotLine;
// Run phases shaded behind the traces (translucent over the white plot area).
const QColor kApproachBand(0x5d, 0xa5, 0xda, 55);
const QColor kTrippedBand(0xe0, 0x4b, 0x3c, 60);
// Round value ticks every chart labels (its minimum height follows from it), and the width a
// chart needs for its legend and time labels: two columns from twice that.
constexpr int kValueLabels = 4;
constexpr int kMinChartWidthPx = 400;
// The order of the charts in the layout (the residuals beside or under the pressures).
constexpr std::array<int, ChartsPanel::kChartCount> kLayoutOrder = {
    ChartsPanel::kPosition, ChartsPanel::kError, ChartsPanel::kPressure,
    ChartsPanel::kResidual, ChartsPanel::kCommand, ChartsPanel::kFlow};
}  // namespace

QString ChartsPanel::chartTitle(int chart) {
    switch (chart) {
        case kPosition: return tr("Position");
        case kError: return tr("Tracking error e = x - x_d");
        case kPressure: return tr("Pressures");
        case kCommand: return tr("Commands");
        case kFlow: return tr("Pump flow (all supplies)");
        case kResidual: return tr("Twin residuals relative to their alarm thresholds");
    }
    return {};
}

QString ChartsPanel::chartName(int chart) {
    switch (chart) {
        case kPosition: return QStringLiteral("position");
        case kError: return QStringLiteral("tracking-error");
        case kPressure: return QStringLiteral("pressures");
        case kCommand: return QStringLiteral("commands");
        case kFlow: return QStringLiteral("pump-flow");
        case kResidual: return QStringLiteral("twin-residuals");
    }
    return QStringLiteral("chart");
}

QString ChartsPanel::unitOf(int chart) {
    switch (chart) {
        case kPosition:
        case kError: return QStringLiteral("mm");
        case kPressure: return QStringLiteral("bar");
        case kResidual: return tr("x threshold");
        case kCommand: return QStringLiteral("V");
        case kFlow: return QStringLiteral("L/min");
    }
    return {};
}

QString ChartsPanel::valueTitle(int chart) {
    switch (chart) {
        case kPosition: return tr("position [mm]");
        case kError: return tr("e = x - x_d [mm]");
        case kPressure: return tr("pressure [bar]");
        case kCommand: return tr("command [V]");
        case kFlow: return tr("pump flow [L/min]");
        case kResidual: return tr("(measured - twin) / threshold");
    }
    return {};
}

ChartsPanel::ChartsPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("chartsPanel");
    auto* top = new QHBoxLayout;
    top->setContentsMargins(6, 4, 6, 0);
    auto* laneLabel = new ElidedLabel;
    laneLabel->setFullText(tr("Lane:"));
    laneLabel->setMinimumWidth(12);  // gives way before the boxes do
    top->addWidget(laneLabel);
    laneBox_ = new QComboBox;
    laneBox_->setObjectName("laneSelector");
    for (int s = 0; s < model::kSupplyCount; ++s) laneBox_->addItem(supplyTitle(s), s);
    laneBox_->setCurrentIndex(supply_);
    laneBox_->setToolTip(tr("Supply whose signals the position, error, pressure and command charts show"));
    // The row's boxes may get a little narrower than their longest entry (German "Gleitendes
    // Fenster"), so that the row never makes the window wider than 1024 px.
    laneBox_->setMinimumWidth(std::min(laneBox_->minimumSizeHint().width(), 100));
    top->addWidget(laneBox_);
    top->addSpacing(4);
    modeBox_ = new QComboBox;
    modeBox_->setObjectName("viewMode");
    modeBox_->setToolTip(tr("What the time axis shows: the last seconds (rolling window), the whole run, or "
                            "the range zoomed to"));
    modeBox_->addItem(tr("Rolling window"));
    modeBox_->addItem(tr("Whole run"));
    modeBox_->addItem(tr("Zoomed (manual)"));
    modeBox_->setMinimumWidth(std::min(modeBox_->minimumSizeHint().width(), 110));
    top->addWidget(modeBox_);
    windowBox_ = new QDoubleSpinBox;
    windowBox_->setObjectName("windowSeconds");
    windowBox_->setRange(0.5, 3600.0);
    windowBox_->setDecimals(1);
    windowBox_->setSuffix(" s");
    windowBox_->setValue(window_);
    windowBox_->setToolTip(tr("Length of the rolling window"));
    top->addWidget(windowBox_);
    followButton_ = new QPushButton(tr("Follow"));
    followButton_->setObjectName("followButton");
    followButton_->setToolTip(tr("Follow the live edge again (or double-click a chart). Wheel: zoom time, "
                                 "Shift+wheel: zoom values, drag: pan"));
    top->addWidget(followButton_);
    // The charts shown: one entry per chart, kept by the window's settings.
    chartMenu_ = new QMenu(tr("&Charts"), this);
    chartMenu_->setObjectName("chartMenu");
    chartMenu_->setToolTipsVisible(true);
    chosen_.fill(true);
    for (int c : kLayoutOrder) {
        QAction* a = chartMenu_->addAction(chartTitle(c));
        a->setObjectName("showChart-" + chartName(c));
        a->setCheckable(true);
        a->setChecked(true);
        if (c == kResidual) a->setToolTip(tr("Shown for a run with a shadow twin"));
        connect(a, &QAction::toggled, this, [this, c](bool on) { chooseChart(c, on); });
        chooseActions_[static_cast<std::size_t>(c)] = a;
    }
    chartButton_ = new QToolButton;
    chartButton_->setObjectName("chartButton");
    chartButton_->setText(tr("Charts"));
    chartButton_->setToolTip(tr("Choose the charts shown; the others make room (kept for the next start)"));
    chartButton_->setMenu(chartMenu_);
    chartButton_->setPopupMode(QToolButton::InstantPopup);
    top->addWidget(chartButton_);
    overlayLabel_ = new QLabel;
    overlayLabel_->setObjectName("overlayLabel");
    // The overlay's name takes the room left (the legends name it in full): it never makes the
    // window wider than 1024 px.
    overlayLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    top->addWidget(overlayLabel_);
    top->addStretch(1);
    auto* hint = new ElidedLabel;
    hint->setFullText(tr("time in s"));
    hint->setMinimumWidth(12);  // a hint: the first thing to give way
    hint->setStyleSheet("color: #7f8c8d;");
    hint->setToolTip(tr("time in s") + QStringLiteral("\n") +
                     tr("Wheel: zoom time · Shift+wheel: zoom values · drag: pan · hover: read-out · "
                        "double-click: follow the live edge"));
    top->addWidget(hint);

    grid_ = new QGridLayout;
    grid_->setContentsMargins(2, 2, 2, 2);
    grid_->setSpacing(2);
    for (int c = 0; c < kChartCount; ++c) {
        Plot* p = makePlot(this);
        p->setTitle(chartTitle(c));
        p->setMinimumValueLabels(kValueLabels);
        // No time-axis title: it costs a text row that small charts need for tick labels; the
        // value axis only names the unit (the chart's title names the quantity). An exported
        // image has both in full (exportChart).
        p->setAxisTitles(QString(), unitOf(c));
        p->widget()->setObjectName("chart-" + chartName(c));
        plots_.push_back(p);
        connect(p, &Plot::userXRangeChanged, this, [this, c](double lo, double hi) { onUserRange(c, lo, hi); });
        connect(p, &Plot::followRequested, this, [this] { setViewMode(followMode_); });
        connect(p, &Plot::cursorMoved, this, [this, c](double x, double) {
            cursorChart_ = c;
            cursorT_ = x;
            updateCursor();
        });
        connect(p, &Plot::cursorLeft, this, [this] { cursorChart_ = -1; });
    }

    // The channels: signals of the core catalogue (experiment/SignalCatalogue.h) with legend,
    // colour and pen; the catalogue gives the unit and the value.
    using experiment::SignalId;
    addTrace(kPosition, chartChannel(SignalId::Reference, tr("x_d"), kDark, Qt::DashLine));
    addTrace(kPosition, chartChannel(SignalId::Position, tr("x"), kBlue));
    addTrace(kPosition, chartChannel(SignalId::Position, tr("x"), kOverlay, kOverlayStyle), -1, true);
    addTrace(kPosition, chartChannel(SignalId::TwinPosition, tr("x twin"), kBlue.lighter(140), Qt::DashLine), -1, false, true);
    addTrace(kError, chartChannel(SignalId::TrackingError, tr("e"), kRed));
    addTrace(kError, chartChannel(SignalId::TrackingError, tr("e"), kOverlay, kOverlayStyle), -1, true);
    addTrace(kPressure, chartChannel(SignalId::P1, tr("p1"), kBlue));
    addTrace(kPressure, chartChannel(SignalId::P2, tr("p2"), kTeal));
    addTrace(kPressure, chartChannel(SignalId::Ps, tr("ps"), kRed));
    addTrace(kPressure, chartChannel(SignalId::Psd, tr("p_sd"), kDark, Qt::DashLine));
    addTrace(kPressure, chartChannel(SignalId::Margin, tr("margin"), kPurple, Qt::DotLine));
    addTrace(kPressure, chartChannel(SignalId::Ps, tr("ps"), kOverlay, kOverlayStyle), -1, true);
    // The twin's pressures dashed in the colours of the measured ones; the chart's title says
    // so (a half-width legend has no room for three more entries; the read-out names them).
    addTrace(kPressure, chartChannel(SignalId::TwinP1, tr("p1 twin"), kBlue, Qt::DashLine), -1, false, true, false);
    addTrace(kPressure, chartChannel(SignalId::TwinP2, tr("p2 twin"), kTeal, Qt::DashLine), -1, false, true, false);
    addTrace(kPressure, chartChannel(SignalId::TwinPs, tr("ps twin"), kRed, Qt::DashLine), -1, false, true, false);
    // Residuals, each divided by its alarm threshold (setResidualThresholds): +-1 is where the
    // moving RMS raises an alarm, so a residual near its threshold stands out whatever its unit.
    // r_x (grey, the noisiest) first, under the pressures.
    addTrace(kResidual, chartChannel(SignalId::ResidualPosition, tr("r_x"), kGrey), -1, false, true);
    addTrace(kResidual, chartChannel(SignalId::ResidualP1, tr("r_p1"), kBlue), -1, false, true);
    addTrace(kResidual, chartChannel(SignalId::ResidualP2, tr("r_p2"), kTeal), -1, false, true);
    addTrace(kResidual, chartChannel(SignalId::ResidualPs, tr("r_ps"), kRed), -1, false, true);
    for (double level : {1.0, -1.0}) {
        Channel c;
        c.name = tr("threshold");
        c.color = kDark;
        c.style = Qt::DashLine;
        c.get = level > 0 ? SampleGetter([](const experiment::Sample&) { return 1.0; })
                          : SampleGetter([](const experiment::Sample&) { return -1.0; });
        addTrace(kResidual, c, -1, false, true, level > 0);
        traces_.back().thresholdLine = true;
    }
    setResidualThresholds(rig::MonitorConfig{}.threshold);
    addTrace(kCommand, chartChannel(SignalId::Valve, tr("u_d"), kBlue));
    addTrace(kCommand, chartChannel(SignalId::Prv, tr("u_rv"), kRed));
    addTrace(kCommand, chartChannel(SignalId::Valve, tr("u_d"), kOverlay, kOverlayStyle), -1, true);
    // Fixed and VSPC pumps deliver the same Q_fix: the VSPC line is dashed over the fixed one.
    for (int s = 0; s < model::kSupplyCount; ++s) {
        addTrace(kFlow, chartChannel(SignalId::PumpFlow, supplyTitle(s), supplyColor(s), s == 1 ? Qt::DashLine : Qt::SolidLine), s);
    }

    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(0);
    v->addLayout(top);
    // The charts scroll rather than overlap or shrink below a readable height when the window
    // leaves them less than their minimum height.
    chartArea_ = new QWidget;
    chartArea_->setObjectName("chartArea");
    chartArea_->setLayout(grid_);
    for (Plot* p : plots_) grid_->addWidget(p->widget(), 0, 0);  // placed by placeCharts()
    chartScroll_ = new QScrollArea;
    chartScroll_->setObjectName("chartScroll");
    chartScroll_->setWidget(chartArea_);
    chartScroll_->setWidgetResizable(true);
    chartScroll_->setFrameShape(QFrame::NoFrame);
    chartScroll_->installEventFilter(this);  // the column count follows its width
    v->addWidget(chartScroll_, 1);
    placeCharts();
    yieldHeight(0);

    connect(laneBox_, &QComboBox::currentIndexChanged, this, [this](int i) {
        supply_ = laneBox_->itemData(i).toInt();
        redraw();
    });
    connect(modeBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setViewMode(static_cast<ViewMode>(i)); });
    connect(windowBox_, &QDoubleSpinBox::valueChanged, this, [this](double w) { setWindow(w); });
    connect(followButton_, &QPushButton::clicked, this, [this] { setViewMode(followMode_); });
    setOverlay(nullptr, {});
}

void ChartsPanel::addTrace(int chart, const Channel& c, int supply, bool overlay, bool twin, bool inLegend) {
    TraceStyle st{c.name, c.color, c.style, overlay ? 1.5 : (supply == 0 ? 3.0 : 1.6), false};
    st.inLegend = inLegend;
    Plot* p = plots_[static_cast<std::size_t>(chart)];
    const int idx = p->addTrace(st);
    traces_.push_back({chart, idx, c, supply, overlay, twin, 1.0});
    if (twin) p->setTraceVisible(idx, twin_);
}

bool ChartsPanel::isChartShown(int chart) const {
    if (chart < 0 || chart >= kChartCount) return false;
    return chosen_[static_cast<std::size_t>(chart)] && (chart != kResidual || twin_);
}

QStringList ChartsPanel::defaultShownCharts() {
    QStringList out;
    for (int c : kLayoutOrder) out.append(chartName(c));
    return out;
}

QStringList ChartsPanel::shownCharts() const {
    QStringList out;
    for (int c : kLayoutOrder) {
        if (chosen_[static_cast<std::size_t>(c)]) out.append(chartName(c));
    }
    return out;
}

void ChartsPanel::setShownCharts(const QStringList& names) {
    std::array<bool, kChartCount> chosen{};
    bool any = false;
    for (int c = 0; c < kChartCount; ++c) {
        chosen[static_cast<std::size_t>(c)] = names.contains(chartName(c));
        any = any || (chosen[static_cast<std::size_t>(c)] && c != kResidual);
    }
    if (!any) chosen.fill(true);
    if (chosen == chosen_) return;
    chosen_ = chosen;
    for (int c = 0; c < kChartCount; ++c) {
        QAction* a = chooseActions_[static_cast<std::size_t>(c)];
        const QSignalBlocker block(a);
        a->setChecked(chosen_[static_cast<std::size_t>(c)]);
    }
    chooseChart(-1, false);
}

// The operator ticked or unticked a chart (-1: the choice was set as a whole). The last chart
// shown (besides the residuals) cannot be unticked: its entry is disabled.
void ChartsPanel::chooseChart(int chart, bool shown) {
    if (chart >= 0) chosen_[static_cast<std::size_t>(chart)] = shown;
    int left = 0;
    for (int c = 0; c < kChartCount; ++c) left += (c != kResidual && chosen_[static_cast<std::size_t>(c)]) ? 1 : 0;
    for (int c = 0; c < kChartCount; ++c) {
        chooseActions_[static_cast<std::size_t>(c)]->setEnabled(c == kResidual || left > 1 ||
                                                                !chosen_[static_cast<std::size_t>(c)]);
    }
    placeCharts();
    redraw();
    emit shownChartsChanged();
}

int ChartsPanel::columnsFor(int width) const {
    int shown = 0;
    for (int c = 0; c < kChartCount; ++c) shown += isChartShown(c) ? 1 : 0;
    return shown > 1 && width >= 2 * kMinChartWidthPx + grid_->horizontalSpacing() ? 2 : 1;
}

bool ChartsPanel::eventFilter(QObject* watched, QEvent* e) {
    if (watched == chartScroll_ && e->type() == QEvent::Resize && columnsFor(chartScroll_->width()) != columns_) {
        placeCharts();
    }
    return QWidget::eventFilter(watched, e);
}

void ChartsPanel::placeCharts() {
    // The shown charts in layout order, row by row; the last one of an odd count spans the
    // row. With a twin and two columns the residuals share the pressures' row.
    columns_ = columnsFor(chartScroll_ ? chartScroll_->width() : width());
    for (Plot* p : plots_) grid_->removeWidget(p->widget());
    int slot = 0;
    std::vector<int> shown;
    for (int c : kLayoutOrder) {
        QWidget* w = plots_[static_cast<std::size_t>(c)]->widget();
        w->setVisible(isChartShown(c));
        if (isChartShown(c)) shown.push_back(c);
    }
    for (std::size_t i = 0; i < shown.size(); ++i) {
        QWidget* w = plots_[static_cast<std::size_t>(shown[i])]->widget();
        const bool alone = columns_ == 2 && slot % 2 == 0 && i + 1 == shown.size();
        grid_->addWidget(w, slot / columns_, slot % columns_, 1, alone ? 2 : 1);
        slot += alone ? 2 : 1;
    }
    const int rows = (slot + columns_ - 1) / columns_;
    for (int r = 0; r < std::max(grid_->rowCount(), rows); ++r) grid_->setRowStretch(r, r < rows ? 1 : 0);
    grid_->setColumnStretch(0, 1);
    grid_->setColumnStretch(1, columns_ == 2 ? 1 : 0);
    yieldHeight(yielded_);
}

int ChartsPanel::rowHeight() const {
    int row = 0;
    for (int c = 0; c < kChartCount; ++c) {
        if (isChartShown(c)) row = std::max(row, plots_[static_cast<std::size_t>(c)]->widget()->minimumHeight());
    }
    return row;
}

QSize ChartsPanel::sizeHint() const {
    const QSize hint = QWidget::sizeHint();
    const int charts = 2 * rowHeight() + grid_->verticalSpacing() + 4;
    return {hint.width(), hint.height() - chartScroll_->sizeHint().height() + charts};
}

void ChartsPanel::yieldHeight(int px) {
    // The scroll area asks for one row of charts (the others scroll): the window's size does
    // not grow with the number of charts shown, and a banner takes px from that row.
    yielded_ = std::max(0, px);
    chartScroll_->setMinimumHeight(std::max(0, rowHeight() + 4 - yielded_));
}

void ChartsPanel::setTwin(bool twin) {
    if (twin == twin_) return;
    twin_ = twin;
    for (const Trace& t : traces_) {
        if (t.twin) plots_[static_cast<std::size_t>(t.chart)]->setTraceVisible(t.index, drawn(t));
    }
    plots_[kPressure]->setTitle(twin ? tr("Pressures (twin dashed)") : chartTitle(kPressure));
    placeCharts();
    redraw();
}

QList<Channel> ChartsPanel::channels(int chart, bool overlay) const {
    QList<Channel> out;
    for (const Trace& t : traces_) {
        if (t.chart == chart && t.overlay == overlay && !t.thresholdLine) out.push_back(t.channel);
    }
    return out;
}

// Legend and read-out name: the channel, and for an overlay trace the overlay's label.
QString ChartsPanel::traceLabel(const Trace& t) const {
    if (!t.overlay) return t.channel.name;
    return QStringLiteral("%1 (%2)").arg(t.channel.name, overlayName_.isEmpty() ? tr("overlay") : overlayName_);
}

void ChartsPanel::setStore(const session::SampleStore* store) {
    store_ = store;
    redraw();
}

void ChartsPanel::setOverlay(const session::SampleStore* overlay, const QString& label) {
    overlay_ = overlay;
    overlayName_ = overlay ? label : QString();
    for (const auto& t : traces_) {
        if (!t.overlay) continue;
        Plot* p = plots_[static_cast<std::size_t>(t.chart)];
        p->setTraceName(t.index, traceLabel(t));
        p->setTraceVisible(t.index, overlay != nullptr && drawn(t));
    }
    overlayLabel_->setText(overlay ? tr("overlay: %1").arg(label) : QString());
    overlayLabel_->setToolTip(overlayLabel_->text());
    redraw();
}

void ChartsPanel::setWindow(double seconds) {
    window_ = seconds;
    if (windowBox_->value() != seconds) windowBox_->setValue(seconds);
    redraw();
}

void ChartsPanel::setViewMode(ViewMode mode) {
    if (mode != ViewMode::Manual) {
        followMode_ = mode;
        for (auto& plot : plots_) plot->setYAutoscale(true);  // Follow also undoes value zoom
    }
    mode_ = mode;
    if (modeBox_->currentIndex() != static_cast<int>(mode)) modeBox_->setCurrentIndex(static_cast<int>(mode));
    windowBox_->setEnabled(mode == ViewMode::Rolling);
    followButton_->setEnabled(mode == ViewMode::Manual);
    if (mode == ViewMode::Manual) {
        manualLo_ = plots_[0]->xMin();
        manualHi_ = plots_[0]->xMax();
    }
    redraw();
    emit viewChanged();
}

void ChartsPanel::setShownSupply(int supply) {
    const int i = laneBox_->findData(supply);
    if (i >= 0) laneBox_->setCurrentIndex(i);
}

void ChartsPanel::onUserRange(int chart, double lo, double hi) {
    if (syncing_) return;
    manualLo_ = lo;
    manualHi_ = hi;
    if (mode_ != ViewMode::Manual) {
        mode_ = ViewMode::Manual;
        modeBox_->blockSignals(true);
        modeBox_->setCurrentIndex(static_cast<int>(ViewMode::Manual));
        modeBox_->blockSignals(false);
        windowBox_->setEnabled(false);
        followButton_->setEnabled(true);
        emit viewChanged();
    }
    (void)chart;
    redraw();
}

bool ChartsPanel::timeSpan(double& first, double& last) const {
    bool any = false;
    for (const session::SampleStore* s : {store_, overlay_}) {
        if (!s) continue;
        for (int l = 0; l < s->laneCount(); ++l) {
            const auto& v = s->lane(l);
            if (v.empty()) continue;
            first = any ? std::min(first, v.front().t_s) : v.front().t_s;
            last = any ? std::max(last, v.back().t_s) : v.back().t_s;
            any = true;
        }
    }
    return any;
}

void ChartsPanel::xRange(double& lo, double& hi) const {
    // The approach runs at t < 0: the views begin at the first sample then, else at 0.
    double first = 0.0, last = 0.0;
    if (!timeSpan(first, last)) first = last = 0.0;
    const double start = std::min(first, 0.0);
    const double end = std::max(last, 0.0);
    switch (mode_) {
        case ViewMode::Rolling:
            hi = std::max(last, start + window_);
            lo = hi - window_;
            break;
        case ViewMode::WholeRun:
            lo = start;
            hi = std::max({duration_, end, lo + 0.1});
            break;
        case ViewMode::Manual:
            lo = manualLo_;
            hi = manualHi_;
            break;
    }
}

int ChartsPanel::pointCount(int chart, int trace) const {
    return plots_[static_cast<std::size_t>(chart)]->pointCount(trace);
}

namespace {

// Drop the points a line through the others passes within a quarter pixel of. The value
// tolerance uses the smaller of the trace's own span and the axis span (autoscaled axes
// contain the data; a zoomed-in value axis is smaller), so the error is never above 0.25 px.
void simplifyForDisplay(const Plot& p, double lo, double hi, QList<QPointF>& pts) {
    if (pts.size() < 3) return;
    double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
    for (const QPointF& q : pts) {
        if (!std::isfinite(q.y())) continue;
        ylo = std::min(ylo, q.y());
        yhi = std::max(yhi, q.y());
    }
    const double axisSpan = p.yMax() - p.yMin();
    double span = yhi - ylo;
    if (axisSpan > 0.0 && (!(span > 0.0) || axisSpan < span)) span = axisSpan;
    if (!(span > 0.0) || !(hi > lo)) return;
    constexpr double kPixels = 0.25;
    simplifyPolyline(pts, kPixels * (hi - lo) / p.plotWidthPx(), kPixels * span / p.plotHeightPx());
}

}  // namespace

void ChartsPanel::scanLanes() {
    scans_.erase(std::remove_if(scans_.begin(), scans_.end(),
                                [this](const Scan& s) { return s.store != store_ && s.store != overlay_; }),
                 scans_.end());
    for (const session::SampleStore* src : {store_, overlay_}) {
        if (!src) continue;
        for (int lane = 0; lane < src->laneCount(); ++lane) {
            auto it = std::find_if(scans_.begin(), scans_.end(),
                                   [&](const Scan& s) { return s.store == src && s.lane == lane; });
            if (it == scans_.end()) {
                scans_.push_back({src, lane, LaneScan()});
                it = scans_.end() - 1;
            }
            const auto& samples = src->lane(lane);
            it->scan.update({src, src->generation(), lane}, samples.data(), samples.size(), src->historyCount(lane));
        }
    }
}

const LaneScan* ChartsPanel::scanOf(const session::SampleStore* store, int lane) const {
    for (const Scan& s : scans_) {
        if (s.store == store && s.lane == lane) return &s.scan;
    }
    return nullptr;
}

QList<PlotBand> ChartsPanel::bands() const {
    QList<PlotBand> out;
    const LaneScan* scan = store_ ? scanOf(store_, store_->laneOfSupply(supply_)) : nullptr;
    if (!scan) return out;
    for (const LaneScan::Interval& iv : scan->intervals()) {
        if (iv.flag == experiment::kSampleApproach) out.append({iv.t0_s, iv.t1_s, kApproachBand, tr("approach")});
        else if (iv.flag == experiment::kSampleTripped && trips_.empty())
            out.append({iv.t0_s, iv.t1_s, kTrippedBand, tr("tripped")});
    }
    // A trip not re-armed yet reaches the right edge of the view (a communication loss may
    // have left no sample after it).
    double lo = 0.0, hi = 0.0;
    xRange(lo, hi);
    for (const auto& [t0, t1] : trips_) out.append({t0, std::isinf(t1) ? std::max(hi, t0) : t1, kTrippedBand, tr("tripped")});
    return out;
}

void ChartsPanel::setTripIntervals(const std::vector<std::pair<double, double>>& trips) {
    if (trips == trips_) return;
    trips_ = trips;
    redraw();
}

void ChartsPanel::redraw() {
    scanLanes();
    double lo = 0.0, hi = 1.0;
    xRange(lo, hi);
    const QList<PlotBand> phaseBands = bands();
    for (Plot* p : plots_) p->beginUpdate();
    for (Plot* p : plots_) {
        p->setXRange(lo, hi);
        p->setBands(phaseBands);
    }
    // Traces reading the same lane at the same column count are decimated in one pass, each
    // group by its own incremental decimator (kept across redraws while the group exists).
    const std::size_t nt = traces_.size();
    if (tracePoints_.size() != nt) tracePoints_.assign(nt, {});
    for (auto& pts : tracePoints_) pts.clear();
    for (auto& c : decimators_) c.used = false;
    std::vector<char> done(nt, 0);
    std::vector<SampleGetter> gets;
    std::vector<QList<QPointF>*> outs;
    for (std::size_t i = 0; i < nt; ++i) {
        const Trace& t = traces_[i];
        const session::SampleStore* src = t.overlay ? overlay_ : store_;
        const int lane = src && drawn(t) && chartDrawn(t.chart) ? src->laneOfSupply(t.supply >= 0 ? t.supply : supply_) : -1;
        if (done[i] || lane < 0) continue;
        const int columns = plots_[static_cast<std::size_t>(t.chart)]->plotWidthPx();
        gets.clear();
        outs.clear();
        for (std::size_t k = i; k < nt; ++k) {
            const Trace& u = traces_[k];
            const session::SampleStore* usrc = u.overlay ? overlay_ : store_;
            if (done[k] || !drawn(u) || !chartDrawn(u.chart) || usrc != src ||
                usrc->laneOfSupply(u.supply >= 0 ? u.supply : supply_) != lane ||
                plots_[static_cast<std::size_t>(u.chart)]->plotWidthPx() != columns) {
                continue;
            }
            done[k] = 1;
            gets.push_back(u.channel.get);
            outs.push_back(&tracePoints_[k]);
        }
        auto it = std::find_if(decimators_.begin(), decimators_.end(), [&](const GroupDecimator& g) {
            return !g.used && g.store == src && g.lane == lane && g.columns == columns && g.gets == gets;
        });
        if (it == decimators_.end()) {
            decimators_.push_back({src, lane, columns, gets, {}, false});
            it = decimators_.end() - 1;
        }
        it->used = true;
        const auto& samples = src->lane(lane);
        const LaneScan* scan = scanOf(src, lane);
        double gap = scan ? scan->gap_s() : kNoGap;
        // In the decimated history consecutive kept samples are up to a bucket apart: a gap
        // there is one longer than 3 buckets (the view reaching into it).
        const std::size_t bucket = src->historyBucketSamples(lane);
        if (bucket > 0 && lo < src->fullResolutionFrom_s(lane) && scan && scan->period_s() > 0.0) {
            gap = std::max(gap, 3.0 * static_cast<double>(bucket) * scan->period_s());
        }
        it->decimator.run({src, src->generation(), lane}, samples.data(), samples.size(), gets.data(), gets.size(), lo,
                          hi, columns, outs.data(), gap);
    }
    decimators_.erase(std::remove_if(decimators_.begin(), decimators_.end(), [](const GroupDecimator& g) { return !g.used; }),
                      decimators_.end());
    for (std::size_t i = 0; i < nt; ++i) {
        Plot* p = plots_[static_cast<std::size_t>(traces_[i].chart)];
        simplifyForDisplay(*p, lo, hi, tracePoints_[i]);
        if (const double k = traces_[i].scale; k != 1.0) {
            QList<QPointF> scaled = tracePoints_[i];
            for (QPointF& q : scaled) q.setY(q.y() * k);
            p->setTraceData(traces_[i].index, scaled);
        } else {
            p->setTraceData(traces_[i].index, tracePoints_[i]);
        }
    }
    syncing_ = true;  // the range change is ours, not the user's
    for (Plot* p : plots_) p->endUpdate();
    syncing_ = false;
    updateCursor();
}

QString ChartsPanel::cursorText(int chart, double t) const {
    if (!store_) return {};
    QString text = QStringLiteral("t = %1 s").arg(niceLabel(t, 3));  // "0.000", never "-0.000"
    if (const experiment::Sample* s = store_->nearest(store_->laneOfSupply(supply_), t); s && std::abs(s->t_s - t) <= 0.5) {
        if (s->flags & experiment::kSampleTripped) text += QStringLiteral("  ") + tr("tripped");
        else if (s->flags & experiment::kSampleApproach) text += QStringLiteral("  ") + tr("approach");
        else if (s->flags & experiment::kSampleHold) text += QStringLiteral("  ") + tr("hold");
    }
    bool any = false;
    for (const auto& tr : traces_) {
        if (tr.chart != chart || !drawn(tr)) continue;
        const session::SampleStore* src = tr.overlay ? overlay_ : store_;
        if (!src) continue;
        const int lane = src->laneOfSupply(tr.supply >= 0 ? tr.supply : supply_);
        const experiment::Sample* s = src->nearest(lane, t);
        if (!s || std::abs(s->t_s - t) > 0.5) continue;
        // A difference of equal values can come out as 1e-13 mm: far below any sensor, shown as 0.
        const double v = tr.channel.get(*s);
        const QString value = QStringLiteral("%1 %2").arg(num(std::abs(v) < 1e-9 ? 0.0 : v, 'g', 5), tr.channel.unit).trimmed();
        if (tr.scale != 1.0) {
            text += QStringLiteral("\n") + ChartsPanel::tr("%1 = %2 x threshold (%3)").arg(traceLabel(tr), num(v * tr.scale, 'f', 2), value);
        } else if (tr.thresholdLine) {
            continue;
        } else {
            text += QStringLiteral("\n%1 = %2").arg(traceLabel(tr), value);
        }
        any = true;
    }
    return any ? text : QString();
}

void ChartsPanel::updateCursor() {
    if (cursorChart_ < 0) return;
    plots_[static_cast<std::size_t>(cursorChart_)]->setCursorText(cursorText(cursorChart_, cursorT_));
}

QString ChartsPanel::exportTitle(int chart, const ChartCaption& caption) const {
    QStringList parts;
    if (!caption.experiment.isEmpty()) parts.append(caption.experiment);
    if (!caption.run.isEmpty()) parts.append(caption.run);
    if (chart != kFlow) parts.append(tr("supply: %1").arg(supplyTitle(supply_)));
    if (std::isfinite(caption.alpha)) parts.append(tr("alpha = %1").arg(caption.alpha, 0, 'g', 4));
    parts.append(caption.date.isEmpty() ? QDateTime::currentDateTime().toString("yyyy-MM-dd HH:mm") : caption.date);
    const QString name = chart == kPressure && twin_ ? tr("Pressures (twin dashed)") : chartTitle(chart);
    return QStringLiteral("%1 — %2").arg(name, parts.join(QStringLiteral(" · ")));
}

QStringList ChartsPanel::exportedTexts(int chart) const {
    if (chart < 0 || chart >= kChartCount) return {};
    return plots_[static_cast<std::size_t>(chart)]->imageTexts();
}

bool ChartsPanel::exportChart(int chart, const QString& path, double scale, const ChartCaption& caption) {
    if (chart < 0 || chart >= kChartCount) return false;
    Plot* p = plots_[static_cast<std::size_t>(chart)];
    const int width = std::max(kExportWidthPx, p->widget()->width());
    p->beginImage({QSize(width, width / 2), exportTitle(chart, caption), tr("t [s]"), valueTitle(chart)});
    exporting_ = chart;
    redraw();  // decimated for the image's width (and drawn if not shown on screen)
    const bool ok = p->saveImage(path, scale);
    exporting_ = -1;
    p->endImage();
    redraw();
    return ok;
}

void ChartsPanel::setResidualThresholds(const std::array<double, rig::kTwinSignals>& threshold) {
    // x, v, p1, p2, ps in SI; the residual traces are in their display units (mm, bar).
    thresholds_ = threshold;
    for (Trace& t : traces_) {
        if (t.chart != kResidual || t.thresholdLine) continue;
        const bool position = t.channel.signal == experiment::SignalId::ResidualPosition;
        const double thr = position ? threshold[0] * 1e3
                                    : threshold[t.channel.signal == experiment::SignalId::ResidualP1   ? 2
                                                : t.channel.signal == experiment::SignalId::ResidualP2 ? 3
                                                                                           : 4] * 1e-5;
        t.scale = thr > 0.0 && std::isfinite(thr) ? 1.0 / thr : 1.0;
    }
    redraw();
}

}  // namespace ehss::ui
