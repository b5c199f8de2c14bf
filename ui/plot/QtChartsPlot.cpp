#include "plot/QtChartsPlot.h"

#include <QCoreApplication>
#include <QFontMetricsF>
#include <QGraphicsTextItem>
#include <QGraphicsLayout>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QGuiApplication>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QSvgGenerator>
#include <QWheelEvent>
#include <QtCharts/QLegendMarker>
#include <algorithm>
#include <cmath>
#include <limits>


namespace ehss::ui {

namespace {

bool openGlUsable() {
    if (qEnvironmentVariableIntValue("EHSS_OPENGL") != 1) return false;
    if (QGuiApplication::platformName() == QLatin1String("offscreen")) return false;
    QOpenGLContext ctx;
    return ctx.create();
}

bool isBreak(QPointF p) { return !std::isfinite(p.x()) || !std::isfinite(p.y()); }

QScatterSeries::MarkerShape qtShape(MarkerShape m) {
    switch (m) {
        case MarkerShape::Circle: return QScatterSeries::MarkerShapeCircle;
        case MarkerShape::Square: return QScatterSeries::MarkerShapeRectangle;
        case MarkerShape::Diamond: return QScatterSeries::MarkerShapeRotatedRectangle;
        case MarkerShape::Triangle: return QScatterSeries::MarkerShapeTriangle;
    }
    return QScatterSeries::MarkerShapeCircle;
}

}  // namespace

class ChartView final : public QChartView {
public:
    ChartView(QChart* chart, QtChartsPlot* owner) : QChartView(chart), owner_(owner) {
        setRenderHint(QPainter::Antialiasing);
        setMouseTracking(true);
        setRubberBand(QChartView::NoRubberBand);
        setMinimumSize(180, 120);
    }

protected:
    void wheelEvent(QWheelEvent* e) override {
        const double steps = e->angleDelta().y() / 120.0;
        if (steps == 0.0) return;
        owner_->wheelZoom(std::pow(0.85, steps), mapToScene(e->position().toPoint()),
                          e->modifiers().testFlag(Qt::ShiftModifier));
        e->accept();
    }
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton) {
            dragFrom_ = mapToScene(e->position().toPoint());
            pressPos_ = dragFrom_;
            dragging_ = true;
            moved_ = false;
            e->accept();
            return;
        }
        QChartView::mousePressEvent(e);
    }
    void mouseMoveEvent(QMouseEvent* e) override {
        const QPointF p = mapToScene(e->position().toPoint());
        if (dragging_ && (e->buttons() & Qt::LeftButton)) {
            if ((p - pressPos_).manhattanLength() > 3) moved_ = true;
            if (moved_) {
                owner_->dragPan(dragFrom_, p);
                dragFrom_ = p;
            }
        }
        owner_->hover(p);
        QChartView::mouseMoveEvent(e);
    }
    void mouseReleaseEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton && dragging_) {
            dragging_ = false;
            if (!moved_) owner_->click(mapToScene(e->position().toPoint()), e->modifiers());
            e->accept();
            return;
        }
        QChartView::mouseReleaseEvent(e);
    }
    void mouseDoubleClickEvent(QMouseEvent* e) override {
        emit owner_->followRequested();
        e->accept();
    }
    void leaveEvent(QEvent* e) override {
        owner_->leave();
        QChartView::leaveEvent(e);
    }

private:
    QtChartsPlot* owner_;
    QPointF dragFrom_, pressPos_;
    bool dragging_ = false;
    bool moved_ = false;
};

QtChartsPlot::QtChartsPlot(QObject* parent) : Plot(parent) {
    chart_ = new QChart;
    chart_->setAnimationOptions(QChart::NoAnimation);
    chart_->setTheme(QChart::ChartThemeLight);
    chart_->setBackgroundRoundness(0);
    chart_->setMargins(QMargins(4, 2, 12, 2));  // right: fitRightMargin()
    chart_->layout()->setContentsMargins(0, 0, 0, 0);
    QFont title = chart_->titleFont();
    title.setPointSizeF(9.5);
    title.setBold(true);
    chart_->setTitleFont(title);
    chart_->legend()->setAlignment(Qt::AlignTop);
    QFont lf = chart_->legend()->font();
    lf.setPointSizeF(8.5);
    chart_->legend()->setFont(lf);
    chart_->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);
    chart_->legend()->detachFromChart();  // placed by layoutHeader()
    chart_->legend()->setBackgroundVisible(false);
    chart_->legend()->setContentsMargins(0, 0, 0, 0);
    chart_->legend()->layout()->setContentsMargins(0, 0, 0, 0);
    titleItem_ = new QGraphicsSimpleTextItem(chart_);
    titleItem_->setFont(title);
    titleItem_->setBrush(chart_->titleBrush());
    connect(chart_, &QGraphicsWidget::geometryChanged, this, &QtChartsPlot::layoutHeader);
    axisX_ = new QCategoryAxis;
    axisY_ = new QCategoryAxis;
    for (QCategoryAxis* a : {axisX_, axisY_}) {
        a->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
        QFont f = a->labelsFont();
        f.setPointSizeF(8);
        a->setLabelsFont(f);
        QFont tf = a->titleFont();
        tf.setPointSizeF(8.5);
        tf.setBold(false);
        a->setTitleFont(tf);
        a->setGridLineColor(QColor(0xe3, 0xe6, 0xea));
        connect(a, &QValueAxis::rangeChanged, this, [this, a] {
            updateTicks(a);
            layoutBands();
        });
    }
    chart_->addAxis(axisX_, Qt::AlignBottom);
    chart_->addAxis(axisY_, Qt::AlignLeft);
    axisX_->setRange(0, 20);
    axisY_->setRange(0, 1);
    connect(chart_, &QChart::plotAreaChanged, this, [this] {
        updateTicks(axisX_);
        updateTicks(axisY_);
        // Another height labels another number of ticks: the autoscaled range follows it.
        if (autoscale_ && minValueLabels_ > 0) autoscaleY();
        layoutBands();
        fitMinimumHeight();
    });
    view_ = new ChartView(chart_, this);
    useOpenGl_ = openGlUsable();

    cursorLine_ = new QGraphicsLineItem(chart_);
    cursorLine_->setPen(QPen(QColor(90, 90, 90, 160), 1, Qt::DashLine));
    cursorLine_->setZValue(20);
    cursorLine_->hide();
    cursorBox_ = new QGraphicsRectItem(chart_);
    cursorBox_->setBrush(QColor(255, 255, 255, 225));
    cursorBox_->setPen(QPen(QColor(150, 150, 150)));
    cursorBox_->setZValue(21);
    cursorBox_->hide();
    cursorText_ = new QGraphicsSimpleTextItem(chart_);
    QFont cf = cursorText_->font();
    cf.setPointSizeF(8);
    cursorText_->setFont(cf);
    cursorText_->setZValue(22);
    cursorText_->hide();
}

QtChartsPlot::~QtChartsPlot() { delete view_.data(); }

QWidget* QtChartsPlot::widget() { return view_; }

void QtChartsPlot::setTitle(const QString& title) {
    title_ = title;
    titleItem_->setText(title);
    layoutHeader();
}

void QtChartsPlot::layoutHeader() {
    QLegend* legend = chart_->legend();
    const QRectF r = chart_->rect();
    QMargins m = chart_->margins();
    constexpr double kTop = 3.0, kGap = 14.0;
    const double left = r.left() + m.left() + 2.0, right = r.right() - 6.0;
    const double width = right - left;
    if (width < 60.0) return;  // not laid out yet (a chart of no width would need rows without end)
    const QFontMetricsF tf(titleItem_->font());
    const double titleW = title_.isEmpty() ? 0.0 : tf.horizontalAdvance(title_);
    // The width of the legend's entries in one row: LegendMarkerItem::sizeHint (label, its
    // 3 px margins and 4 px space, a line marker 1.5 times the default 10 px, or the font
    // height where that is larger) and a few pixels to spare; the row is one entry high.
    const QFontMetricsF lf(legend->font());
    const double marker = 1.5 * std::max(10.0, lf.height());
    double entries = 0.0, widest = 0.0;
    for (std::size_t i = 0; i < series_.size(); ++i) {  // the entries shown: see setTraceVisible
        if (series_[i]->isVisible() && styles_[i].inLegend) {
            const double w = lf.horizontalAdvance(series_[i]->name()) + 2.0 * 3.0 + 4.0 + marker + 4.0;
            entries += w;
            widest = std::max(widest, w);
        }
    }
    // A detached legend starts a new row where the entry just placed would not fit once more
    // (LegendLayout::setDettachedGeometry): its geometry reaches one widest entry further
    // than the entries do (past the chart's edge; it draws no background).
    const double slack = widest;
    const QSizeF want(entries > 0.0 ? entries + 8.0 : 0.0, std::max(lf.height(), 10.0) + 2.0 * 3.0 + 2.0);
    const bool anyEntry = want.width() > 1.0;
    double header = 0.0;
    if (!anyEntry || titleW + kGap + want.width() <= width) {
        // One row: the title at the left, the legend right-aligned beside it.
        const double row = std::max(tf.height(), anyEntry ? want.height() : 0.0);
        titleItem_->setPos(left, r.top() + kTop + (row - tf.height()) / 2.0);
        if (anyEntry) legend->setGeometry(QRectF(right - want.width(), r.top() + kTop, want.width() + slack, row));
        header = row;
    } else {
        // Two rows: the legend under the title, in as many rows as its entries need.
        titleItem_->setPos(left, r.top() + kTop);
        const double rows = std::min(3.0, std::ceil(want.width() / width));
        legend->setGeometry(QRectF(left, r.top() + kTop + tf.height(), width + slack, rows * want.height()));
        header = tf.height() + rows * want.height();
    }
    legend->update();
    const int top = static_cast<int>(std::ceil(kTop + header + 2.0));
    if (m.top() != top) {
        m.setTop(top);
        chart_->setMargins(m);
    }
}

void QtChartsPlot::setAxisTitles(const QString& x, const QString& y) {
    axisX_->setTitleText(x);
    axisY_->setTitleText(y);
}

int QtChartsPlot::addTrace(const TraceStyle& style) {
    QXYSeries* s = nullptr;
    if (style.scatter) {
        auto* sc = new QScatterSeries;
        sc->setMarkerShape(qtShape(style.marker));
        sc->setMarkerSize(style.markerSize);
        if (style.hollow) {
            sc->setColor(Qt::transparent);
            sc->setBorderColor(style.color);
            QPen pen(style.color, style.width);
            pen.setCosmetic(true);
            sc->setPen(pen);
        } else {
            sc->setColor(style.color);
            sc->setBorderColor(style.color.darker(130));
        }
        s = sc;
    } else {
        auto* ls = new QLineSeries;
        // Flat caps and bevel joins: round ones make the stroker emit Bezier arcs at every
        // vertex, which dominated the GUI thread at 30 redraws/s.
        QPen pen(style.color, style.width, style.style);
        pen.setCapStyle(Qt::FlatCap);
        pen.setJoinStyle(Qt::BevelJoin);
        pen.setCosmetic(true);
        ls->setPen(pen);
        s = ls;
    }
    s->setName(style.name);
    if (useOpenGl_) s->setUseOpenGL(true);
    chart_->addSeries(s);
    if (!style.inLegend) {
        for (auto* m : chart_->legend()->markers(s)) m->setVisible(false);
    }
    s->attachAxis(axisX_);
    s->attachAxis(axisY_);
    series_.push_back(s);
    styles_.push_back(style);
    pieces_.emplace_back();
    piecesUsed_.push_back(0);
    data_.emplace_back();
    layoutHeader();
    return static_cast<int>(series_.size()) - 1;
}

QLineSeries* QtChartsPlot::addPiece(std::size_t trace) {
    auto* first = static_cast<QLineSeries*>(series_[trace]);
    auto* ls = new QLineSeries;
    ls->setPen(first->pen());
    ls->setName(first->name());
    if (useOpenGl_) ls->setUseOpenGL(true);
    chart_->addSeries(ls);
    ls->attachAxis(axisX_);
    ls->attachAxis(axisY_);
    ls->setVisible(first->isVisible());
    for (auto* m : chart_->legend()->markers(ls)) m->setVisible(false);  // one legend entry per trace
    pieces_[trace].push_back(ls);
    return ls;
}

void QtChartsPlot::setTraceVisible(int trace, bool visible) {
    const auto i = static_cast<std::size_t>(trace);
    series_[i]->setVisible(visible);
    for (auto* m : chart_->legend()->markers(series_[i])) m->setVisible(visible && styles_[i].inLegend);
    for (QLineSeries* p : pieces_[i]) {
        p->setVisible(visible);
        for (auto* m : chart_->legend()->markers(p)) m->setVisible(false);
    }
    layoutHeader();
}

void QtChartsPlot::setTraceName(int trace, const QString& name) {
    const auto i = static_cast<std::size_t>(trace);
    series_[i]->setName(name);
    styles_[i].name = name;
    for (QLineSeries* p : pieces_[i]) p->setName(name);
    layoutHeader();
}

void QtChartsPlot::applyData(std::size_t trace) {
    QXYSeries* first = series_[trace];
    const QList<QPointF>& pts = data_[trace];
    const int usedBefore = piecesUsed_[trace];
    if (qobject_cast<QScatterSeries*>(first) || std::none_of(pts.cbegin(), pts.cend(), isBreak)) {
        first->replace(pts);
        piecesUsed_[trace] = 0;
    } else {
        // Runs of finite points: the first into the trace's own series, the others into pieces.
        int run = 0;
        qsizetype start = 0;
        for (qsizetype k = 0; k <= pts.size(); ++k) {
            if (k < pts.size() && !isBreak(pts[k])) continue;
            if (k > start) {
                const QList<QPointF> part = pts.mid(start, k - start);
                if (run == 0) {
                    first->replace(part);
                } else {
                    const auto p = static_cast<std::size_t>(run - 1);
                    (p < pieces_[trace].size() ? pieces_[trace][p] : addPiece(trace))->replace(part);
                }
                ++run;
            }
            start = k + 1;
        }
        if (run == 0 && first->count() > 0) first->clear();
        piecesUsed_[trace] = std::max(run - 1, 0);
    }
    for (int p = piecesUsed_[trace]; p < usedBefore; ++p) pieces_[trace][static_cast<std::size_t>(p)]->clear();
}

void QtChartsPlot::clearSeries() {
    for (std::size_t i = 0; i < series_.size(); ++i) {
        if (series_[i]->count() > 0) series_[i]->clear();
        for (int p = 0; p < piecesUsed_[i]; ++p) pieces_[i][static_cast<std::size_t>(p)]->clear();
        piecesUsed_[i] = 0;
    }
}

void QtChartsPlot::setPointText(int trace, const QString& text) {
    QXYSeries* s = series_[static_cast<std::size_t>(trace)];
    // A format without @xPoint / @yPoint is written as it is at every point.
    s->setPointLabelsFormat(text);
    s->setPointLabelsColor(styles_[static_cast<std::size_t>(trace)].color.darker(120));
    QFont f = s->pointLabelsFont();
    f.setPointSizeF(8);
    s->setPointLabelsFont(f);
    s->setPointLabelsClipping(false);  // a mark near the plot edge keeps its whole text
    s->setPointLabelsVisible(!text.isEmpty());
}

QString QtChartsPlot::pointText(int trace) const {
    const QXYSeries* s = series_[static_cast<std::size_t>(trace)];
    return s->pointLabelsVisible() ? s->pointLabelsFormat() : QString();
}

int QtChartsPlot::segmentCount(int trace) const {
    const auto i = static_cast<std::size_t>(trace);
    return (series_[i]->count() > 0 ? 1 : 0) + piecesUsed_[i];
}

void QtChartsPlot::setTraceData(int trace, const QList<QPointF>& points) {
    const auto i = static_cast<std::size_t>(trace);
    data_[i] = points;
    if (batching_) {
        dirty_[i] = 1;
        return;
    }
    applyData(i);
    if (autoscale_) autoscaleY();
}

void QtChartsPlot::beginUpdate() {
    batching_ = true;
    pendingX_.reset();
    dirty_.assign(series_.size(), 0);
}

void QtChartsPlot::endUpdate() {
    if (!batching_) return;
    batching_ = false;
    // Qt Charts rebuilds every series' geometry (path and hit-test stroke) on each axis change
    // and on each data change. Empty the series first, so the axis changes are cheap, then
    // fill each once: one expensive update per series instead of two or three.
    const bool xChanges = pendingX_ && (pendingX_->first != axisX_->min() || pendingX_->second != axisX_->max());
    if (xChanges || autoscale_) {
        clearSeries();
        if (pendingX_) applyXRange(pendingX_->first, pendingX_->second);
        if (autoscale_) autoscaleY();
        for (std::size_t i = 0; i < series_.size(); ++i) applyData(i);
    } else {
        if (pendingX_) applyXRange(pendingX_->first, pendingX_->second);
        for (std::size_t i = 0; i < series_.size(); ++i) {
            if (dirty_[i]) applyData(i);
        }
    }
    pendingX_.reset();
}

int QtChartsPlot::pointCount(int trace) const {
    const auto i = static_cast<std::size_t>(trace);
    qsizetype n = series_[i]->count();
    for (int p = 0; p < piecesUsed_[i]; ++p) n += pieces_[i][static_cast<std::size_t>(p)]->count();
    return static_cast<int>(n);
}

QPoint QtChartsPlot::pointPosition(int trace, int index) const {
    if (trace < 0 || trace >= traceCount() || !view_) return {-1, -1};
    const auto& pts = data_[static_cast<std::size_t>(trace)];
    if (index < 0 || index >= pts.size()) return {-1, -1};
    const QPointF inChart = chart_->mapToPosition(pts[index], series_[static_cast<std::size_t>(trace)]);
    return view_->mapFromScene(chart_->mapToScene(inChart));
}

QWidget* QtChartsPlot::mouseTarget() { return view_ ? view_->viewport() : nullptr; }

QPoint QtChartsPlot::mapToWidget(QPointF value) const {
    if (!view_) return {-1, -1};
    const QRectF area = chart_->plotArea();
    const double sx = axisX_->max() - axisX_->min(), sy = axisY_->max() - axisY_->min();
    if (!(sx > 0.0) || !(sy > 0.0)) return {-1, -1};
    const QPointF inChart(area.left() + (value.x() - axisX_->min()) / sx * area.width(),
                          area.bottom() - (value.y() - axisY_->min()) / sy * area.height());
    return view_->mapFromScene(chart_->mapToScene(inChart));
}

void QtChartsPlot::setCursorText(const QString& text) {
    if (text.isEmpty() || !hovering_) {
        cursorBox_->hide();
        cursorText_->hide();
        return;
    }
    cursorText_->setText(text);
    const QRectF area = chart_->plotArea();
    const QRectF whole = chart_->rect();
    const QRectF tr = cursorText_->boundingRect();
    double left = lastHover_.x() + 10;
    if (left + tr.width() + 8 > area.right()) left = lastHover_.x() - tr.width() - 18;
    left = std::clamp(left, whole.left() + 2, std::max(whole.left() + 2, whole.right() - tr.width() - 10));
    // A time cursor's box sits at the top; a point's read-out just below the point.
    double top = hoverLine_ ? area.top() + 6 : lastHover_.y() + 12;
    if (top + tr.height() + 6 > whole.bottom()) top = lastHover_.y() - tr.height() - 18;
    top = std::max(top, whole.top() + 2);
    const QPointF at(left, top);
    cursorText_->setPos(at + QPointF(4, 3));
    cursorBox_->setRect(QRectF(at, tr.size() + QSizeF(8, 6)));
    cursorBox_->show();
    cursorText_->show();
}

QString QtChartsPlot::cursorText() const { return cursorText_->isVisible() ? cursorText_->text() : QString(); }

void QtChartsPlot::layoutNow() {
    // Titles or labels changed just before (an export sets the axis titles): lay the chart out
    // now, a few times, as the new plot area can change the ticks and so the label widths.
    layoutHeader();
    for (int pass = 0; pass < 3; ++pass) {
        QCoreApplication::sendPostedEvents(chart_, QEvent::LayoutRequest);
        chart_->layout()->activate();
    }
}

void QtChartsPlot::setMinimumValueLabels(int labels) {
    minValueLabels_ = std::max(0, labels);
    if (minValueLabels_ == 0) view_->setMinimumHeight(120);
    fitMinimumHeight();
    if (autoscale_) autoscaleY();
}

void QtChartsPlot::fitMinimumHeight() {
    if (minValueLabels_ <= 0 || imaging_ || !view_) return;
    // Qt Charts elides the value labels beyond maxValueLabels(): a plot area of (n + 1) label
    // rows holds n. The rest of the chart (title, legend, time labels, margins) is what it
    // takes now; before the first layout, an estimate from the fonts (corrected after it).
    const QFontMetricsF labels(axisY_->labelsFont());
    const double perLabel = labels.height() + 2.0 * 4.0 + 1.0;  // as maxValueLabels()
    const QRectF area = chart_->plotArea();
    const double height = chart_->size().height();
    double rest = 0.0;
    if (area.height() > 0.0 && height > area.height()) {
        // Only from a chart laid out at the view's height (the view may have been resized and
        // the chart not yet): else a taller minimum would feed on itself.
        if (std::abs(height - view_->viewport()->height()) > 0.5) return;
        rest = height - area.height();
    } else {
        rest = 2.0 * QFontMetricsF(chart_->titleFont()).height() + 2.0 * QFontMetricsF(chart_->legend()->font()).height() +
               2.0 * labels.height() + 12.0;
    }
    const int need = static_cast<int>(std::ceil(rest + (minValueLabels_ + 1) * perLabel + 2.0));
    if (view_->minimumHeight() != need) view_->setMinimumHeight(need);
}

QStringList QtChartsPlot::drawnTexts() const {
    QStringList out;
    for (const QGraphicsItem* item : chart_->scene()->items(Qt::AscendingOrder)) {
        if (!item->isVisible()) continue;
        QString text;
        if (const auto* t = dynamic_cast<const QGraphicsTextItem*>(item)) text = t->toPlainText();
        else if (const auto* st = dynamic_cast<const QGraphicsSimpleTextItem*>(item)) text = st->text();
        if (!text.isEmpty()) out.append(text);
    }
    return out;
}

void QtChartsPlot::beginImage(const PlotImage& image) {
    if (imaging_) endImage();
    screen_ = {title_, axisX_->titleText(), axisY_->titleText()};
    imaging_ = true;
    if (!image.title.isEmpty()) setTitle(image.title);
    setAxisTitles(image.xTitle, image.yTitle);
    // The chart item is laid out at the image's size inside the view's scene; nothing is
    // painted before endImage() gives it back the view's size.
    if (!image.size.isEmpty()) chart_->resize(QSizeF(image.size));
    layoutNow();
}

void QtChartsPlot::endImage() {
    if (!imaging_) return;
    imaging_ = false;
    setTitle(screen_.title);
    setAxisTitles(screen_.xTitle, screen_.yTitle);
    if (view_) chart_->resize(QSizeF(view_->viewport()->size()));  // as QChartView::resizeEvent
    layoutNow();
}

bool QtChartsPlot::saveImage(const QString& path, double scale) {
    layoutNow();
    // The chart item rendered from the scene, not the widget grabbed: at its own size (that
    // of the view, or of the image between beginImage and endImage).
    const QRectF source = chart_->mapRectToScene(chart_->rect());
    const QSize size = source.size().toSize();
    imageTexts_ = drawnTexts();
    if (path.endsWith(QLatin1String(".svg"), Qt::CaseInsensitive)) {
        QSvgGenerator gen;
        gen.setFileName(path);
        gen.setSize(size);
        gen.setViewBox(QRect(QPoint(0, 0), size));
        gen.setTitle(title_);
        QPainter painter;
        if (!painter.begin(&gen)) return false;
        painter.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
        chart_->scene()->render(&painter, QRectF(QPointF(0, 0), QSizeF(size)), source);
        return painter.end();
    }
    if (!(scale >= 1.0) || scale > 8.0) return false;
    // Painted at `scale` device pixels per pixel (text and lines sharp, not a screen grab
    // scaled up). QWidget::render onto an image with a device pixel ratio scales twice in
    // Qt 6.4, the scene's render once.
    QImage image(size * scale, QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(scale);
    image.fill(Qt::white);
    QPainter painter;
    if (!painter.begin(&image)) return false;
    painter.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
    // Line widths are cosmetic (device pixels) on screen; in the image they scale with it.
    std::vector<std::pair<QLineSeries*, QPen>> pens;
    for (std::size_t i = 0; i < series_.size(); ++i) {
        std::vector<QLineSeries*> all = pieces_[i];
        if (auto* ls = qobject_cast<QLineSeries*>(series_[i])) all.push_back(ls);
        for (QLineSeries* ls : all) {
            pens.emplace_back(ls, ls->pen());
            QPen p = ls->pen();
            p.setCosmetic(false);
            ls->setPen(p);
        }
    }
    chart_->scene()->render(&painter, QRectF(QPointF(0, 0), QSizeF(size)), source);
    painter.end();
    for (auto& [ls, pen] : pens) ls->setPen(pen);
    return image.save(path);
}

void QtChartsPlot::wheelZoom(double factor, QPointF scenePos, bool valueAxis) {
    const QPointF v = chart_->mapToValue(chart_->mapFromScene(scenePos));
    if (valueAxis) {
        autoscale_ = false;
        const double lo = v.y() - (v.y() - axisY_->min()) * factor;
        const double hi = v.y() + (axisY_->max() - v.y()) * factor;
        axisY_->setRange(lo, hi);
        return;
    }
    const double lo = v.x() - (v.x() - axisX_->min()) * factor;
    const double hi = v.x() + (axisX_->max() - v.x()) * factor;
    if (hi - lo < 1e-3) return;
    axisX_->setRange(lo, hi);
    emit userXRangeChanged(lo, hi);
}

void QtChartsPlot::dragPan(QPointF fromScene, QPointF toScene) {
    const QPointF a = chart_->mapToValue(chart_->mapFromScene(fromScene));
    const QPointF b = chart_->mapToValue(chart_->mapFromScene(toScene));
    const double dx = a.x() - b.x();
    axisX_->setRange(axisX_->min() + dx, axisX_->max() + dx);
    if (!autoscale_) {
        const double dy = a.y() - b.y();
        axisY_->setRange(axisY_->min() + dy, axisY_->max() + dy);
    }
    emit userXRangeChanged(axisX_->min(), axisX_->max());
}

void QtChartsPlot::hover(QPointF scenePos) {
    const QPointF local = chart_->mapFromScene(scenePos);
    const QRectF area = chart_->plotArea();
    if (!area.contains(local)) {
        leave();
        return;
    }
    lastHover_ = local;
    hovering_ = true;
    if (hoverLine_) {
        cursorLine_->setLine(QLineF(local.x(), area.top(), local.x(), area.bottom()));
        cursorLine_->show();
    }
    const QPointF v = chart_->mapToValue(local);
    emit cursorMoved(v.x(), v.y());
    const auto picked = pick(local);
    if (picked != hovered_) {
        hovered_ = picked;
        emit pointHovered(picked.first, picked.second);
    }
}

void QtChartsPlot::leave() {
    hovering_ = false;
    cursorLine_->hide();
    cursorBox_->hide();
    cursorText_->hide();
    if (hovered_.first >= 0) {
        hovered_ = {-1, -1};
        emit pointHovered(-1, -1);
    }
    emit cursorLeft();
}

void QtChartsPlot::click(QPointF scenePos, Qt::KeyboardModifiers mods) {
    const auto [trace, index] = pick(chart_->mapFromScene(scenePos));
    if (trace >= 0) emit pointClicked(trace, index, mods);
}

// The visible scatter point nearest to `local` (chart coordinates) within 10 px, or (-1, -1).
std::pair<int, int> QtChartsPlot::pick(QPointF local) const {
    int bestTrace = -1, bestIndex = -1;
    double best = 10.0 * 10.0;  // px^2
    for (std::size_t t = 0; t < series_.size(); ++t) {
        if (!qobject_cast<QScatterSeries*>(series_[t]) || !series_[t]->isVisible()) continue;
        const auto& pts = data_[t];
        for (qsizetype i = 0; i < pts.size(); ++i) {
            const QPointF p = chart_->mapToPosition(pts[i], series_[t]);
            const double d = (p.x() - local.x()) * (p.x() - local.x()) + (p.y() - local.y()) * (p.y() - local.y());
            if (d < best) {
                best = d;
                bestTrace = static_cast<int>(t);
                bestIndex = static_cast<int>(i);
            }
        }
    }
    return {bestTrace, bestIndex};
}

Plot* makePlot(QObject* parent) { return new QtChartsPlot(parent); }

}  // namespace ehss::ui
