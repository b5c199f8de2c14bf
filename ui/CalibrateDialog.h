#pragma once
// Run > Calibrate…: fits plant and supply parameters to recordings (core/calibrate, the engine
// of ehss-cli fit) and applies the result to the window's parameter set.
//
// The fit runs on a worker std::thread, never on the GUI thread: the worker loads the
// recordings, calls calibrate::fit() and then simulates the first recording's first lane with
// the start and the fitted parameters for the overlay. It hands progress over through a
// mutex-guarded slot that a 25 Hz timer drains (PlotJuggler's way: one redraw per batch, not one
// queued event per evaluation), and its outcome the same way. Cancel sets the fit's stop flag:
// the fit returns its best point so far. Closing or destroying the dialog (or the window)
// while a fit runs stops and joins the worker.
//
// Layout: inputs on the left (recordings with their length, supplies and trips; parameters with
// bounds; options), on the right the progress, the cost curve and the before/after overlay
// (tabs), the summary, the fit's warnings and the results, every row and column of which shows
// at the default 1000x680; the whole scrolls when the dialog is smaller than 960x600, so it
// stays usable on a 1024x700 screen. Parameters show with their labels, in units that suit
// them (CalibrateFormat.h).
#include <QDialog>
#include <QTemporaryDir>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "calibrate/Calibration.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;
class QTimer;

namespace ehss::ui {

class BoundedText;
class MainWindow;
class Plot;

class CalibrateDialog : public QDialog {
    Q_OBJECT
public:
    // window: whose parameters are the model (the fit's start) and receive the result; it
    // owns the dialog.
    explicit CalibrateDialog(MainWindow* window);
    ~CalibrateDialog() override;

    // Recordings to fit (.csv or .mat), listed with their duration, supplies and trips, holds or
    // missing rows (io::summarizeRecording); false (with the reason in statusText()) for another
    // suffix, a file that is not there or not a recording, or one already in the list.
    bool addRecording(const QString& path);
    // The window's shown run, exported to a temporary file the dialog owns (a rig run's
    // full-rate recording is used as it is); false if no run with samples is shown or a live
    // run is still recording.
    bool addShownRun();
    void removeRecording(int row);
    QStringList recordings() const;  // the files, in list order

    // Ticks the parameter's row, adding it from the full parameter list if it has none;
    // false for a parameter that cannot be fitted (unknown, a switch).
    bool setParameterChecked(const std::string& key, bool checked);
    // Bounds in display units, as typed in the table; false (message) if they do not validate.
    bool setBounds(const std::string& key, const QString& lo, const QString& hi);
    std::vector<std::string> checkedParameters() const;
    void setMethod(calibrate::FitMethod method);
    void setWindow_s(double seconds);
    void setMaxEvaluations(int n);  // 0: the fit's default

    // Starts the fit; false (message in statusText()) if the inputs do not validate or a fit
    // is running.
    bool start();
    void cancel();
    bool isRunning() const { return worker_.joinable(); }
    // The last fit's result (also a cancelled one: the best point so far).
    const std::optional<calibrate::FitResult>& result() const { return result_; }
    // Sets the fitted values into the window's parameters (MainWindow::applyFittedParameters);
    // a parameter the fit found not identifiable keeps its value unless "apply the
    // non-identifiable too" is ticked (a cancelled fit assessed none: all are applied). False if
    // there is no result, nothing to apply, or the window refused them.
    bool applyToModel();
    void setApplyNonIdentifiable(bool on);
    // Save fitted values…: the values Apply would set, as the parameter file ehss-cli fit --out
    // writes (calibrate::fittedParameterFile), which File > Load parameters reads. False (message)
    // without a result, with nothing to save, or on a write error.
    bool saveFittedValues(const QString& path);
    QString statusText() const;
    // The last fit's warnings (trips, holds, missing rows in its recordings), one a line; empty
    // without any.
    QString warningText() const;
    // Overlay channel: FitSignal Position, P1, P2 or Ps.
    void setOverlaySignal(calibrate::FitSignal signal);
    // Points drawn now per overlay trace (measured, before, after).
    std::vector<int> overlayPointCounts() const;
    int costPointCount() const;

    static constexpr int kMaxPlotPoints = 2000;

signals:
    // The fit ended and its result (or error) is shown: ok false for an error.
    void fitFinished(bool ok);

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    struct Trace {
        calibrate::LaneTrace before, after;
        bool valid = false;
    };
    // What the worker hands over; guarded by mutex_.
    struct Shared {
        std::vector<double> bestCost;  // one per evaluation since the start
        std::size_t evaluation = 0;
        std::string phase;
        bool done = false;
        std::optional<calibrate::FitResult> result;
        Trace trace;
        std::string error;
    };

    QWidget* buildInputs();
    QWidget* buildOutputs();
    void addParameterRow(const std::string& key, bool checked);
    int parameterRow(const std::string& key) const;
    // The row's bounds as a checked FitParameter; throws std::invalid_argument naming the field.
    calibrate::FitParameter rowParameter(int row) const;
    void validateRow(int row);
    void poll();
    void finish();
    void showResult();
    void drawOverlay();
    void setStatus(const QString& text, bool error = false);
    void updateButtons();
    void stopWorker();
    // The result's parameters Apply and Save take (the non-identifiable only when ticked, or
    // when the fit was cancelled); kept: the keys left out.
    std::vector<calibrate::FittedParameter> chosenParameters(QStringList* kept) const;
    void addRecordingRow(const QString& name, const QString& path, const QString& toolTip);
    int estimatedEvaluations(const calibrate::FitOptions& o) const;

    MainWindow* window_;
    QTemporaryDir tmp_;  // the shown runs' exports
    QTableWidget* recordings_ = nullptr;
    QPushButton* addFile_ = nullptr;
    QPushButton* addRun_ = nullptr;
    QPushButton* remove_ = nullptr;
    QTableWidget* params_ = nullptr;
    QComboBox* moreKeys_ = nullptr;
    QComboBox* method_ = nullptr;
    QDoubleSpinBox* window_s_ = nullptr;
    QSpinBox* maxEval_ = nullptr;
    QCheckBox* signalBoxes_[calibrate::kFitSignalCount] = {};
    QPushButton* start_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* save_ = nullptr;
    QCheckBox* applyAll_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* status_ = nullptr;
    BoundedText* summary_ = nullptr;
    BoundedText* warnings_ = nullptr;
    QTabWidget* plots_ = nullptr;
    QTableWidget* results_ = nullptr;
    QComboBox* channel_ = nullptr;
    Plot* costPlot_ = nullptr;
    Plot* overlayPlot_ = nullptr;
    int costTrace_ = -1;
    int overlayTraces_[3] = {-1, -1, -1};
    QTimer* poll_ = nullptr;
    bool filling_ = false;
    bool applied_ = false;  // the result shown is in the window's parameters

    std::thread worker_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> abandon_{false};  // the dialog goes away: skip the overlay simulations
    mutable std::mutex mutex_;
    Shared shared_;
    std::size_t drained_ = 0;   // bestCost entries already drawn
    std::vector<double> cost_;  // best cost per evaluation, GUI side
    int expected_ = 0;          // the progress bar's maximum

    calibrate::FitOptions running_;  // the options of the fit running or shown
    std::optional<calibrate::FitResult> result_;
    Trace trace_;
};

}  // namespace ehss::ui
