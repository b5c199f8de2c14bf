#pragma once
// The live charts: position (x, x_d), tracking error, pressures (p1, p2, ps, p_sd, margin),
// commands (u_d, u_rv) and pump flow, in mm / bar / V / L/min. A run with a shadow twin adds
// the twin's traces (dashed, beside the measured x, p1, p2, ps) and the residual chart
// r = measured - twin, which then shares the pressures' row. One lane (supply) is shown at a
// time except for the pump flow, which compares all lanes. The time axes are linked: a rolling
// window (default 20 s) or the whole run, and the user's zoom/pan (which stops following the
// live edge until Follow or a double click). redraw() decimates from the store (SampleStore.h:
// full resolution in its recent window, a min/max bucket history before it).
// Run phases of the shown lane (approach before the experiment clock, t < 0; tripped by the
// safety supervisor) are shaded on every chart; a gap in a lane's samples (more than 3 sample
// periods without one) breaks its lines instead of bridging it.
// Layout: the charts the operator chose (the Charts menu; the choice is kept in the settings by
// the window) fill the area in one column, two where it is wide enough; each is never shorter
// than the height at which its value axis labels 4 round ticks, and the area scrolls when they
// do not fit (all shown, two are in view at once at the first size, 1150x776 on a 1280x800
// screen, and at 1024x700).
#include <QList>
#include <QPointF>
#include <QStringList>
#include <QWidget>
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "Channels.h"
#include "Decimate.h"
#include "plot/Plot.h"
#include "rig/ResidualMonitor.h"

class QComboBox;
class QGridLayout;
class QScrollArea;
class QDoubleSpinBox;
class QPushButton;
class QLabel;
class QMenu;
class QAction;
class QToolButton;

namespace ehss::session {
class SampleStore;
}

namespace ehss::ui {

// What an exported chart's title line names besides the chart and its supply: the run shown.
struct ChartCaption {
    QString experiment;  // experiment id, "harmonic"
    QString run;         // run label, "run 3"
    double alpha = std::numeric_limits<double>::quiet_NaN();  // the run's vspc.alpha (NaN: not named)
    QString date;        // when the run started, "2025-12-22 04:40"
};

class ChartsPanel : public QWidget {
    Q_OBJECT
public:
    enum class ViewMode { Rolling = 0, WholeRun = 1, Manual = 2 };
    enum ChartId { kPosition = 0, kError, kPressure, kCommand, kFlow, kResidual, kChartCount };

    explicit ChartsPanel(QWidget* parent = nullptr);

    void setStore(const session::SampleStore* store);
    // Trip intervals of the shown run (experiment clock; t1 = +inf while tripped), shaded in
    // place of the tripped samples' intervals: a communication loss trips without samples.
    void setTripIntervals(const std::vector<std::pair<double, double>>& trips);
    // A second run drawn over the first (grey dash-dot, its legend entries named with the
    // label; nullptr removes it).
    void setOverlay(const session::SampleStore* overlay, const QString& label);
    void setDuration(double duration_s) { duration_ = duration_s; }
    // The shown run has a shadow twin: its traces and the residual chart are shown.
    void setTwin(bool twin);
    // The alarm thresholds of the shown run's residual monitor (SI: x, v, p1, p2, ps; built-in
    // rig::MonitorConfig's until set): the residual chart draws each residual divided by its
    // threshold, +-1 dashed, and its read-out gives both ("r_p1 = 0.42 x threshold (0.84 bar)").
    void setResidualThresholds(const std::array<double, rig::kTwinSignals>& threshold);
    const std::array<double, rig::kTwinSignals>& residualThresholds() const { return thresholds_; }
    // A banner above the charts takes px of the window's height: the charts give up to that
    // much of their minimum height and scroll, rather than overlap or make the window taller.
    void yieldHeight(int px);
    bool twin() const { return twin_; }
    void setWindow(double seconds);
    double window() const { return window_; }
    ViewMode viewMode() const { return mode_; }
    void setViewMode(ViewMode mode);
    // Supply kind shown by the lane charts.
    void setShownSupply(int supply);
    int shownSupply() const { return supply_; }

    // Decimate and hand the visible data to the plots (once per GUI batch).
    void redraw();
    Plot* plot(int chart) const { return plots_[static_cast<std::size_t>(chart)]; }
    int pointCount(int chart, int trace) const;
    // The channels a chart draws, in trace order (overlay: those drawn for the overlay run),
    // the twin's among them (drawn only for a run with a twin).
    QList<Channel> channels(int chart, bool overlay = false) const;
    // PNG or SVG by the suffix, rendered off-screen at kExportWidthPx x half that (or the
    // width on screen, if wider): a title line (exportTitle), both axis titles ("t [s]" and
    // the quantity with its unit, though the charts on screen leave the time title out), the
    // data decimated for that width; a chart not shown on screen is exported all the same.
    // scale: device pixels per pixel of a PNG (1, 2, 4 for print); an SVG is vector and ignores it.
    static constexpr int kExportWidthPx = 1200;
    bool exportChart(int chart, const QString& path, double scale = 1.0, const ChartCaption& caption = {});
    // "Pressures — harmonic · run 3 · supply: Load sensing · alpha = 0.86 · 2025-12-22 04:40"
    // (the parts the caption leaves empty left out; the pump flow chart: all supplies).
    QString exportTitle(int chart, const ChartCaption& caption) const;
    // The texts the last exported image drew (Plot::imageTexts).
    QStringList exportedTexts(int chart) const;
    static QString chartName(int chart);
    static QString chartTitle(int chart);  // "Pressures", as on the chart

    // The charts shown, chosen by the operator (the Charts menu), by chartName(); the twin's
    // residual chart is shown only for a run with a twin. At least one is always chosen: a
    // list naming none of them (or only the residuals) chooses the defaults.
    QStringList shownCharts() const;
    void setShownCharts(const QStringList& names);
    static QStringList defaultShownCharts();  // all of them
    bool isChartShown(int chart) const;
    // The menu of checkable entries, one per chart (also the panel's Charts button).
    QMenu* chartMenu() const { return chartMenu_; }
    // Columns the shown charts are laid out in now (1, or 2 when the area is wide enough).
    int columns() const { return columns_; }
    // Room for two rows of charts at their minimum height (the window's first size).
    QSize sizeHint() const override;
    // The value-axis title of an exported chart, e.g. "pressure [bar]"; on screen the unit.
    static QString valueTitle(int chart);
    static QString unitOf(int chart);
    // The shaded run phases now drawn (the same on every chart).
    QList<PlotBand> bands() const;

signals:
    void viewChanged();
    // The operator chose other charts (shownCharts()).
    void shownChartsChanged();

protected:
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    struct Trace {
        int chart;
        int index;
        Channel channel;
        int supply;      // -1: the shown supply
        bool overlay;
        bool twin;       // the shadow twin's: drawn only for a run with one
        double scale;    // drawn as value x scale (a residual over its threshold)
        bool thresholdLine = false;  // the residual chart's +-1 lines: not a catalogue channel
    };
    void addTrace(int chart, const Channel& c, int supply = -1, bool overlay = false, bool twin = false,
                  bool inLegend = true);
    bool drawn(const Trace& t) const { return !t.twin || (twin_ && !t.overlay); }
    // Decimated for: shown on screen, or being exported.
    bool chartDrawn(int chart) const { return chart == exporting_ || isChartShown(chart); }
    void placeCharts();
    int columnsFor(int width) const;
    int rowHeight() const;  // the tallest minimum height of the charts shown
    void chooseChart(int chart, bool shown);
    void xRange(double& lo, double& hi) const;
    void onUserRange(int chart, double lo, double hi);
    void updateCursor();
    QString cursorText(int chart, double t) const;
    // Brings the phase and period scan of every lane of the store and the overlay up to date.
    void scanLanes();
    const LaneScan* scanOf(const session::SampleStore* store, int lane) const;
    // Earliest and latest sample time over the lanes of the store and the overlay.
    bool timeSpan(double& first, double& last) const;
    QString traceLabel(const Trace& t) const;

    const session::SampleStore* store_ = nullptr;
    std::vector<std::pair<double, double>> trips_;
    const session::SampleStore* overlay_ = nullptr;
    std::vector<Plot*> plots_;
    std::vector<Trace> traces_;
    std::vector<QList<QPointF>> tracePoints_;  // per trace, reused across redraws
    struct GroupDecimator {
        const session::SampleStore* store;
        int lane;
        int columns;
        std::vector<SampleGetter> gets;
        IncrementalDecimator decimator;
        bool used;
    };
    std::vector<GroupDecimator> decimators_;
    struct Scan {
        const session::SampleStore* store;
        int lane;
        LaneScan scan;
    };
    std::vector<Scan> scans_;
    QString overlayName_;
    ViewMode mode_ = ViewMode::Rolling;
    ViewMode followMode_ = ViewMode::Rolling;
    double window_ = 20.0;
    double duration_ = 15.0;
    double manualLo_ = 0.0, manualHi_ = 20.0;
    int supply_ = 2;
    std::array<double, rig::kTwinSignals> thresholds_{};
    bool twin_ = false;
    std::array<bool, kChartCount> chosen_{};
    std::array<QAction*, kChartCount> chooseActions_{};
    QMenu* chartMenu_ = nullptr;
    QToolButton* chartButton_ = nullptr;
    int columns_ = 1;
    int exporting_ = -1;
    int yielded_ = 0;  // px of the charts' minimum height given to a banner
    QGridLayout* grid_ = nullptr;
    QWidget* chartArea_ = nullptr;
    QScrollArea* chartScroll_ = nullptr;
    int cursorChart_ = -1;
    double cursorT_ = 0.0;
    bool syncing_ = false;
    QComboBox* laneBox_ = nullptr;
    QComboBox* modeBox_ = nullptr;
    QDoubleSpinBox* windowBox_ = nullptr;
    QPushButton* followButton_ = nullptr;
    QLabel* overlayLabel_ = nullptr;
};

}  // namespace ehss::ui
