#pragma once
// Plot on Qt Charts: QChartView with line/scatter series, value axes, and the interaction of
// Plot.h. OpenGL series are used only when EHSS_OPENGL=1 and a QOpenGLContext can be created
// (under the offscreen platform Qt Charts' OpenGL path crashes).
//
// Line breaks: Qt Charts (6.4, LineChartItem::updateGeometry) joins every point of a
// QLineSeries with lineTo and maps NaN through the axes unchanged, and QPainterPath drops a
// non-finite point with a warning: a NaN point does not break the line, the line is drawn
// straight across it. So a trace is a pool of QLineSeries, one per piece between breaks; the
// first carries the legend entry, the others are kept (empty) for the next frame.
//
// Header: Qt Charts puts the title and the legend in two rows; on a small chart that is a row the
// value labels need. The legend is detached and laid out beside the title instead (layoutHeader).
//
// Axes are QCategoryAxis with labels on the values: the tick values and their text come from
// niceTicks() (exact zero, decimals to the step). QValueAxis' dynamic ticks accumulate the
// interval (0 drawn as -2.776e-17 with "%.4g", "-0.0" with "%.1f") and applyNiceNumbers()
// picks 10.21 and 8.649. Categories are rebuilt only when the ticks in range change.
#include <QPointer>
#include <QtCharts/QCategoryAxis>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <optional>
#include <utility>
#include <vector>

#include "plot/Plot.h"

class QGraphicsSimpleTextItem;
class QGraphicsLineItem;
class QGraphicsRectItem;

namespace ehss::ui {

class ChartView;

class QtChartsPlot final : public Plot {
    Q_OBJECT
public:
    explicit QtChartsPlot(QObject* parent = nullptr);
    ~QtChartsPlot() override;

    QWidget* widget() override;
    void setTitle(const QString& title) override;
    void setAxisTitles(const QString& x, const QString& y) override;
    int addTrace(const TraceStyle& style) override;
    void setTraceVisible(int trace, bool visible) override;
    void setTraceName(int trace, const QString& name) override;
    TraceStyle traceStyle(int trace) const override { return styles_[static_cast<std::size_t>(trace)]; }
    void setPointText(int trace, const QString& text) override;
    QString pointText(int trace) const override;
    void setTraceData(int trace, const QList<QPointF>& points) override;
    int pointCount(int trace) const override;
    int traceCount() const override { return static_cast<int>(series_.size()); }
    int segmentCount(int trace) const override;
    void setBands(const QList<PlotBand>& bands) override;
    QList<PlotBand> bands() const override { return bands_; }
    void setXRange(double lo, double hi) override;
    void beginUpdate() override;
    void endUpdate() override;
    double xMin() const override;
    double xMax() const override;
    void setYRange(double lo, double hi) override;
    void setYAutoscale(bool on) override;
    int plotWidthPx() const override;
    int plotHeightPx() const override;
    double yMin() const override;
    double yMax() const override;
    QPoint pointPosition(int trace, int index) const override;
    QWidget* mouseTarget() override;
    QPoint mapToWidget(QPointF value) const override;
    QStringList tickLabels(Qt::Orientation axis) const override;
    void setHoverLine(bool on) override { hoverLine_ = on; }
    void setCursorText(const QString& text) override;
    QString cursorText() const override;
    bool saveImage(const QString& path, double scale) override;
    void beginImage(const PlotImage& image) override;
    void endImage() override;
    QStringList imageTexts() const override { return imageTexts_; }
    void setMinimumValueLabels(int labels) override;

    // From the view.
    void wheelZoom(double factor, QPointF scenePos, bool valueAxis);
    void dragPan(QPointF fromScene, QPointF toScene);
    void hover(QPointF scenePos);
    void leave();
    void click(QPointF scenePos, Qt::KeyboardModifiers mods);

private:
    void autoscaleY();
    // The most value labels Qt Charts draws in the plot area now without eliding them.
    int mostValueLabels() const;
    // The view's minimum height for minValueLabels_, from the chart as now laid out.
    void fitMinimumHeight();
    // Lays the chart out now (titles, ticks and the value range settle in a few passes).
    void layoutNow();
    // The title (left) and the legend (right) share the top row where they fit side by side,
    // else the legend goes under the title; the chart's top margin keeps the row(s) free.
    void layoutHeader();
    QStringList drawnTexts() const;
    void applyXRange(double lo, double hi);
    // Hands data_[trace] to its series: one per run of finite points (line traces).
    void applyData(std::size_t trace);
    QLineSeries* addPiece(std::size_t trace);
    void clearSeries();
    // Rebuilds the axis' categories when the nice ticks of its range changed.
    void updateTicks(QCategoryAxis* axis);
    void layoutBands();
    // Right margin for half the widest time label: the last one is centred on the plot edge.
    void fitRightMargin();
    std::pair<int, int> pick(QPointF local) const;
    bool batching_ = false;
    std::optional<std::pair<double, double>> pendingX_;
    std::vector<char> dirty_;
    QPointer<ChartView> view_;
    QChart* chart_ = nullptr;
    QCategoryAxis* axisX_ = nullptr;
    QCategoryAxis* axisY_ = nullptr;
    QList<double> ticksX_, ticksY_;  // the tick values the categories hold now
    std::vector<QXYSeries*> series_;          // per trace: the first (or only) series
    std::vector<std::vector<QLineSeries*>> pieces_;  // per trace: further pieces of the line
    std::vector<int> piecesUsed_;             // per trace: pieces holding points now
    std::vector<QList<QPointF>> data_;
    std::vector<TraceStyle> styles_;
    QList<PlotBand> bands_;
    std::vector<QGraphicsRectItem*> bandRects_;
    std::vector<QGraphicsSimpleTextItem*> bandLabels_;
    bool hoverLine_ = true;
    bool hovering_ = false;
    std::pair<int, int> hovered_{-1, -1};
    bool autoscale_ = true;
    int minValueLabels_ = 0;
    bool imaging_ = false;  // between beginImage() and endImage()
    struct ScreenState {
        QString title, xTitle, yTitle;
    } screen_;
    QStringList imageTexts_;
    bool useOpenGl_ = false;
    QString title_;
    QGraphicsSimpleTextItem* titleItem_ = nullptr;
    QGraphicsLineItem* cursorLine_ = nullptr;
    QGraphicsRectItem* cursorBox_ = nullptr;
    QGraphicsSimpleTextItem* cursorText_ = nullptr;
    QPointF lastHover_;
};

}  // namespace ehss::ui
