#pragma once
// The small plot interface the panels draw through. Qt Charts is the implementation today
// (QtChartsPlot); Qt marks it deprecated from 6.10 in favour of Qt Graphs, so nothing outside
// ui/plot/ includes a Qt Charts header. Callers hand in already decimated points.
//
// Interaction (implemented by the plot, working while data streams in): wheel zooms the time
// axis about the pointer, drag pans, Shift+wheel zooms the value axis, double click asks the
// owner to follow the live edge again. The cursor read-out text is supplied by the owner
// (it knows the full-resolution data) through setCursorText().
#include <QColor>
#include <QList>
#include <QObject>
#include <QPoint>
#include <QPointF>
#include <QSize>
#include <QString>
#include <QStringList>

class QWidget;

namespace ehss::ui {

enum class MarkerShape { Circle, Square, Diamond, Triangle };

struct TraceStyle {
    QString name;
    QColor color;
    Qt::PenStyle style = Qt::SolidLine;
    qreal width = 1.6;
    bool scatter = false;  // markers instead of a line
    MarkerShape marker = MarkerShape::Circle;
    qreal markerSize = 9.0;
    bool hollow = false;  // scatter: outline only (a ring around the marker it highlights)
    bool inLegend = true;
};

// A shaded interval of the time axis [x0, x1], drawn translucent behind the traces across the
// whole plot area, with its label in the top-left corner when the band is wide enough.
struct PlotBand {
    double x0 = 0.0, x1 = 0.0;
    QColor color;
    QString label;
    bool operator==(const PlotBand&) const = default;
};

// An image of a chart laid out at its own size, off-screen: the size of a paper figure, not
// of the chart on screen, with a title line of its own and both axis titles.
struct PlotImage {
    QSize size;      // logical pixels (a PNG has scale times as many)
    QString title;   // the image's title line (the chart's own title when empty)
    QString xTitle;  // axis titles of the image
    QString yTitle;
};

class Plot : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~Plot() override = default;

    virtual QWidget* widget() = 0;
    virtual void setTitle(const QString& title) = 0;
    virtual void setAxisTitles(const QString& x, const QString& y) = 0;
    virtual int addTrace(const TraceStyle& style) = 0;
    virtual void setTraceVisible(int trace, bool visible) = 0;
    virtual void setTraceName(int trace, const QString& name) = 0;
    // The style the trace is drawn with (name as now shown in the legend).
    virtual TraceStyle traceStyle(int trace) const = 0;
    // Text written beside every point of the trace (empty: none), e.g. what a mark marks.
    virtual void setPointText(int trace, const QString& text) = 0;
    virtual QString pointText(int trace) const = 0;
    virtual void setTraceData(int trace, const QList<QPointF>& points) = 0;
    virtual int pointCount(int trace) const = 0;
    virtual int traceCount() const = 0;
    // Pieces the trace's line is drawn in now (1 + the breaks between finite points; 0 if empty).
    virtual int segmentCount(int trace) const = 0;
    virtual void setBands(const QList<PlotBand>& bands) = 0;
    virtual QList<PlotBand> bands() const = 0;
    virtual void setXRange(double lo, double hi) = 0;
    // Between beginUpdate() and endUpdate() the time range and trace data are collected and
    // applied together at endUpdate(), in the order cheapest for the implementation (a live
    // redraw changes both every frame). Queries in between see the state before the batch.
    virtual void beginUpdate() = 0;
    virtual void endUpdate() = 0;
    virtual double xMin() const = 0;
    virtual double xMax() const = 0;
    // Value axis: fixed (autoscale off) or autoscaled by the plot from the current data.
    virtual void setYRange(double lo, double hi) = 0;
    virtual void setYAutoscale(bool on) = 0;
    // Pixel width of the plot area (the decimation column count).
    virtual int plotWidthPx() const = 0;
    // Pixel height of the plot area, and the value axis now shown.
    virtual int plotHeightPx() const = 0;
    virtual double yMin() const = 0;
    virtual double yMax() const = 0;
    // Where point `index` of `trace` is drawn, in the coordinates of the widget that takes the
    // mouse (the view's viewport), and that widget; (-1,-1) when the index is out of range.
    virtual QPoint pointPosition(int trace, int index) const = 0;
    virtual QWidget* mouseTarget() = 0;
    // Where the value point (x, y) is drawn, in mouseTarget() coordinates.
    virtual QPoint mapToWidget(QPointF value) const = 0;
    // Tick labels of the time (Qt::Horizontal) or value (Qt::Vertical) axis, in axis order.
    virtual QStringList tickLabels(Qt::Orientation axis) const = 0;
    // Whether hovering draws the vertical time cursor (scatter plots turn it off).
    virtual void setHoverLine(bool on) = 0;
    virtual void setCursorText(const QString& text) = 0;
    // The read-out shown now (empty when the pointer is outside the plot area).
    virtual QString cursorText() const = 0;
    // PNG (raster, `scale` device pixels per pixel of the on-screen size: 1, 2, 4 ...) or SVG
    // (QSvgGenerator, vector: the scale does not apply), chosen by the file suffix. The image
    // shows the chart as it is now, titles included. False on failure.
    virtual bool saveImage(const QString& path, double scale) = 0;
    // Between beginImage() and endImage() the plot is laid out at the image's size, titles
    // and ticks included (plotWidthPx() is then the image's: the owner can hand in data
    // decimated for it), and saveImage() writes that; endImage() puts back the chart on
    // screen as it was (its size, titles and, if autoscaled, a value range for that size).
    virtual void beginImage(const PlotImage& image) = 0;
    virtual void endImage() = 0;
    // The texts the last saved image drew (titles, legend entries, tick labels), as drawn: a
    // text Qt Charts had no room for ends in "...".
    virtual QStringList imageTexts() const = 0;
    // The widget is never shorter than the height at which the value axis labels `labels`
    // round ticks (0: no such minimum, the default). Autoscaled, the value range is then
    // chosen so that at least that many round ticks fall in it (fitRange in NiceTicks.h).
    virtual void setMinimumValueLabels(int labels) = 0;

signals:
    // The user zoomed or panned the time axis (the owner stops following the live edge).
    void userXRangeChanged(double lo, double hi);
    void followRequested();
    void cursorMoved(double x, double y);
    void cursorLeft();
    // A scatter point was clicked (index into the trace's last data).
    void pointClicked(int trace, int index, Qt::KeyboardModifiers modifiers);
    // The pointer is over a scatter point (within 10 px), or over none (-1, -1).
    void pointHovered(int trace, int index);
};

// The plot implementation of this build (Qt Charts), owned by parent. Its widget() is put
// into a layout by the caller (and owned by it then); either may be destroyed first.
Plot* makePlot(QObject* parent);

}  // namespace ehss::ui
