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

class AlphaExplorer : public QWidget {
    Q_OBJECT
public:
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
    // Plot trace indices (the same on both plots for the scatter and the marks).
    enum Trace { kVspcPoints = 0, kLsPoints = 1, kLoadedMark = 2, kOverlayMark = 3, kVspcFront = 4, kLsFront = 5 };

signals:
    void pointFinished(int index);
    void sweepFinished(bool cancelled);
    void loadRequested(double alpha, bool asOverlay);

private:
    void onPoint(SweepPoint p, int total);
    void onDone(bool cancelled);
    void redrawPlots();
    void joinWorker();
    void showHover(Plot* plot, int trace, int index);
    void updateMarks();

    ConfigProvider provider_;
    sim::IntegratorConfig integrator_ = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    std::thread worker_;
    std::atomic<bool> cancel_{false};
    bool running_ = false;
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
    Plot* errorPlot_ = nullptr;
    Plot* marginPlot_ = nullptr;
};

}  // namespace ehss::ui
