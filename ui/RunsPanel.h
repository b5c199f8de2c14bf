#pragma once
// The runs of the session (RunHistory, the last 10): one table row per run and supply with
// what `ehss-cli run --json` reports (energy, saving vs fixed, max / mean / rms error, max
// margin, peak flow), paper-style rows for the supplies a hardware run did not drive, and
// buttons to show a run or overlay it on the one shown.
#include <QWidget>

#include "session/RunHistory.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace ehss::ui {

class RunsPanel : public QWidget {
    Q_OBJECT
public:
    explicit RunsPanel(QWidget* parent = nullptr);
    // Rebuilds the table; shownId / overlayId are marked (0: none).
    void setRuns(const session::RunHistory& runs, int shownId, int overlayId);
    QTableWidget* table() const { return table_; }
    // Run id of a table row (0: none).
    int runAt(int row) const;
    int selectedRun() const;
    void selectRun(int id);

    enum Column { kRun, kExperiment, kController, kBackend, kSupply, kEnergy, kSaving, kMaxError, kMeanError,
                  kRmsError, kMaxMargin, kPeakFlow, kColumnCount };

signals:
    void showRequested(int runId);
    void overlayRequested(int runId);
    void overlayCleared();

private:
    void updateButtons();
    QTableWidget* table_;
    QPushButton* show_;
    QPushButton* overlay_;
    QPushButton* clearOverlay_;
    QLabel* note_;
};

}  // namespace ehss::ui
