#pragma once
// Alpha explorer: sweeps the VSPC opening alpha over a user range in the background (the core
// worker pool on one background thread, runSimulation per point, cancellable between points),
// and plots supply energy against tracking error and against the pressure margin, per
// supply. Clicking a point asks the main window to load that run's traces (Shift+click, or
// the overlay box, loads it as the overlay for comparison); the loaded point and the overlay
// point are ringed and named in the legend. Hovering a point shows its alpha, the swept
// experiment, controller and plant profile, its energy and errors. The energy-vs-error plot
// draws each supply's Pareto front: the points no other point beats in both energy and mean
// tracking error, joined as a staircase (the best energy reachable for a given error).
//
// A finished sweep is judged from its own numbers: alpha has a tracking cost when some supply's
// mean tracking error moves over the swept alphas by at least kMinCostSpread_m and by at least
// kRelativeCost of its mean (trackingCost). Without one (the paper's harmonic on the reference
// plant: 0.0483 - 0.0488 mm) the panel says so plainly and offers the alpha-study experiment
// (requestExperiment), where alpha costs tracking; with one it marks each supply's knee (the
// point farthest from the chord of the normalised error-energy curve, as the notebook does).
// Axes are round ranges (ui/plot/NiceTicks) never narrower than a minimum span, so a spread far
// below the cost threshold stays a cluster of points and is not blown up into a trade-off.
#include <QList>
#include <QPointF>
#include <QWidget>
#include <atomic>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

#include "experiment/ExperimentRunner.h"

class QDoubleSpinBox;
class QPushButton;
class QProgressBar;
class QLabel;
class QCheckBox;

namespace ehss::ui {

class Plot;

struct SweepPoint {
    double alpha = 0.0;
    struct Lane {
        int supply = 0;
        double energy_J = 0.0, meanError_m = 0.0, maxError_m = 0.0, maxMargin_Pa = 0.0;
    };
    std::vector<Lane> lanes;
    bool ok = true;
    std::string error;
};

// Whether alpha moves one supply's mean tracking error over a sweep by an amount that matters.
struct TrackingCost {
    int supply = 0;
    int points = 0;                  // successful points of the supply
    double min_m = 0.0, max_m = 0.0, mean_m = 0.0;  // of its mean tracking error
    double threshold_m = 0.0;        // max(kMinCostSpread_m, kRelativeCost * mean)
    bool has = false;                // max - min >= threshold (needs two points)
    double spread_m() const { return max_m - min_m; }
};

class AlphaExplorer : public QWidget {
    Q_OBJECT
public:
    // A tracking cost is a change of the mean tracking error by at least 0.01 mm: one count of
    // the default map's position transmitter (400 mm over 40000 counts), the finest step a rig
    // reports, so a smaller change could not be seen on the rig at all ...
    static constexpr double kMinCostSpread_m = 10e-6;
    // ... and by at least a tenth of the error itself. The two experiments this separates are
    // far apart on either side: harmonic (reference plant) moves by 1 % over alpha 0.5 - 1,
    // alpha-study (non-ideal plant) by a factor of about 8 (tests/paper/tst_paper.cpp).
    static constexpr double kRelativeCost = 0.10;
    // The experiment offered when the swept one shows no tracking cost.
    static constexpr const char* kStudyExperiment = "alpha-study";

    // Provides the configuration to sweep (the current setup), called at Run.
    using ConfigProvider = std::function<experiment::RunnerConfig()>;
    explicit AlphaExplorer(QWidget* parent = nullptr);
    ~AlphaExplorer() override;

    void setConfigProvider(ConfigProvider p) { provider_ = std::move(p); }
    void setIntegrator(const sim::IntegratorConfig& c) { integrator_ = c; }
    void setRange(double from, double to, double step);
    // Starts the sweep; false (with a message) if the range is bad or a sweep runs.
    bool startSweep();
    void cancel();
    bool isRunning() const { return running_; }
    const std::vector<SweepPoint>& points() const { return points_; }
    QString message() const;
    Plot* errorPlot() const { return errorPlot_; }
    Plot* marginPlot() const { return marginPlot_; }
    // A config for the alpha of point i (for re-running it with a recorder).
    static experiment::RunnerConfig withAlpha(experiment::RunnerConfig c, double alpha);
    // Marks the run loaded into the charts (asOverlay: the overlay run); nullopt clears it.
    // A click marks the point it asks to load.
    void markLoaded(std::optional<double> alpha, bool asOverlay);
    std::optional<double> loadedAlpha() const { return loaded_; }
    std::optional<double> overlayAlpha() const { return overlayAlpha_; }
    // The read-out of lane `supply` of point `index` (what hovering it shows).
    QString describePoint(int index, int supply) const;
    // Indices of the points whose `supply` lane no other point beats in both supply energy and
    // mean tracking error (failed points left out), by ascending error.
    static std::vector<int> paretoFront(const std::vector<SweepPoint>& points, int supply);
    // The mean-error spread of `supply` over the successful points, judged (see kMinCostSpread_m).
    static TrackingCost trackingCost(const std::vector<SweepPoint>& points, int supply);
    // Index of the knee of `supply`: with the points in alpha order and error and energy each
    // scaled to [0, 1], the point farthest from the line through the first and the last; -1
    // with fewer than three successful points.
    static int knee(const std::vector<SweepPoint>& points, int supply);
    // An axis range for data [lo, hi]: padded by `pad` of the spread, at least
    // max(minSpan, kMinSpanFraction * max(|lo|, |hi|)) wide (about the data's middle, not below
    // zero for data that is not), out to round ticks: ~5 steps on the x axis (niceRange), 3 or 4
    // on the value axis, whose labels the plot limits by its height.
    static void readableRange(double& lo, double& hi, double pad, double minSpan, Qt::Orientation axis);
    static constexpr double kMinSpanFraction = 0.2;  // twice kRelativeCost: a spread below the
                                                     // cost threshold fills at most half the axis
    // The verdict of the last finished sweep (empty text while none is shown).
    QString costNote() const;
    bool studyOffered() const;
    // Drops the sweep's points, marks and verdict (a running sweep is stopped): the window
    // calls it when the experiment changes, so no old experiment's results stay on show.
    void clearSweep();
    // Plot trace indices (the same on both plots for the scatter and the marks; the fronts
    // and the knees on the error plot only).
    enum Trace {
        kVspcPoints = 0, kLsPoints = 1, kLoadedMark = 2, kOverlayMark = 3, kVspcFront = 4, kLsFront = 5,
        kVspcKnee = 6, kLsKnee = 7
    };

signals:
    void pointFinished(int index);
    void sweepFinished(bool cancelled);
    void loadRequested(double alpha, bool asOverlay);
    // The operator asks to sweep another experiment (the offer of alpha-study): the window
    // selects it and, if that succeeds, starts the sweep.
    void experimentRequested(const QString& id);

private:
    void onPoint(SweepPoint p, int total);
    void onDone(bool cancelled);
    void redrawPlots();
    void joinWorker();
    void showHover(Plot* plot, int trace, int index);
    void updateMarks();
    void updateVerdict();
    static QString alphaText(double alpha);

    ConfigProvider provider_;
    sim::IntegratorConfig integrator_ = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    std::thread worker_;
    std::atomic<bool> cancel_{false};
    bool running_ = false;
    // Each sweep (and each clear) a new generation: results posted by an older one are dropped.
    int generation_ = 0;
    bool complete_ = false;  // the points are a finished sweep (the verdict and knees apply)
    std::vector<SweepPoint> points_;
    experiment::RunnerConfig swept_;  // the configuration the points were swept from
    std::optional<double> loaded_, overlayAlpha_;
    std::vector<std::vector<int>> traceToPoint_;  // per trace: point index of each plotted point
    QDoubleSpinBox* from_ = nullptr;
    QDoubleSpinBox* to_ = nullptr;
    QDoubleSpinBox* step_ = nullptr;
    QPushButton* run_ = nullptr;
    QPushButton* cancelButton_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* message_ = nullptr;
    QCheckBox* overlay_ = nullptr;
    QLabel* loadedLabel_ = nullptr;
    QWidget* verdict_ = nullptr;  // the note and the offer, shown after a finished sweep
    QLabel* costNote_ = nullptr;
    QPushButton* offerStudy_ = nullptr;
    Plot* errorPlot_ = nullptr;
    Plot* marginPlot_ = nullptr;
};

}  // namespace ehss::ui
