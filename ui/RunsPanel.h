#pragma once
// The runs of the session (RunHistory, the last 10): one table row per run and supply with
// what `ehss-cli run --json` reports (energy, saving vs fixed, max / mean / rms error, max
// margin, peak flow), paper-style rows for the supplies a hardware run did not drive, and
// buttons to show a run or overlay it on the one shown. Runs are told apart by what they ran
// with: an alpha column, and after it a column for every parameter that differs between the
// listed runs (the plant profile's factors as one "profile" column).
#include <QWidget>
#include <string>
#include <vector>

#include "session/RunHistory.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace ehss::ui {

// An overlay's label against the run shown (nullptr: none): what differs ("alpha 0.75",
// "p_fix 80 bar", "profile nonideal", the controller), alpha first, at most three, then its
// run ("alpha 0.75 · run 2"). An overlay of another experiment is marked, first: "other
// experiment multistep". Nothing differing: "same parameters · run 2".
QString overlayLabel(const session::RunRecord& overlay, const session::RunRecord* shown);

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

    enum Column { kRun, kExperiment, kController, kBackend, kAlpha, kSupply, kEnergy, kSaving, kMaxError, kMeanError,
                  kRmsError, kMaxMargin, kPeakFlow, kColumnCount };
    // The parameters with a column of their own after alpha (shown right after it), in
    // order: "profile" and registry keys that differ between the listed runs.
    const std::vector<std::string>& differingColumns() const { return differing_; }
    // The table column of a parameter: kAlpha for vspc.alpha, a differing one's, or -1.
    int parameterColumn(const std::string& key) const;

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
    std::vector<std::string> differing_;
};

}  // namespace ehss::ui
