#pragma once
// Side-by-side energy comparison: one bar per supply architecture that grows live, split into
// stacked segments (useful work, metering losses, relief/overflow, leakage, friction, the rest
// stored or in transit), the saving versus the fixed pump, and the paper's reported figures
// beside them (a marker on each bar and a table row). Energies in kJ. The panel shows one
// run: its caption names it, and the paper figures are those of that run's experiment, so a
// newly chosen experiment never sits beside an older run's bars. A supply a hardware run did
// not drive is shown hatched as a paper-style estimate from the driven lane's ps trace
// (E_fixed = p_fix Q_fix T, E_vspc = Q_fix integral(ps dt)), never as if it had been run.
#include <QElapsedTimer>
#include <QString>
#include <QWidget>
#include <array>

#include "experiment/Experiment.h"
#include "experiment/Sample.h"

class QLabel;
class QTimer;

namespace ehss::ui {

struct LaneEnergy {
    bool present = false;
    double supply_J = 0, useful_J = 0, metering_J = 0, relief_J = 0, leakage_J = 0, friction_J = 0;
};

class EnergyBars : public QWidget {
    Q_OBJECT
public:
    explicit EnergyBars(QWidget* parent = nullptr);
    void setLanes(const std::array<LaneEnergy, 3>& lanes) { lanes_ = lanes; update(); }
    void setPaper(const std::array<double, 3>& paper_J) { paper_ = paper_J; update(); }
    // Paper-style estimates for supplies not in the run (NaN: none).
    void setEstimates(const std::array<double, 3>& estimate_J) { estimate_ = estimate_J; update(); }
    double barValue_J(int supply) const { return lanes_[static_cast<std::size_t>(supply)].supply_J; }
    double paper_J(int supply) const { return paper_[static_cast<std::size_t>(supply)]; }
    double estimate_J(int supply) const { return estimate_[static_cast<std::size_t>(supply)]; }
    QSize sizeHint() const override { return {560, 190}; }
    QSize minimumSizeHint() const override { return {360, 150}; }

protected:
    void paintEvent(QPaintEvent*) override;

private:
    std::array<LaneEnergy, 3> lanes_{};
    std::array<double, 3> paper_{};
    std::array<double, 3> estimate_{};
    double scaleMax_ = 1.0;
};

class EnergyPanel : public QWidget {
    Q_OBJECT
public:
    explicit EnergyPanel(QWidget* parent = nullptr);
    void setExperiment(const experiment::Experiment& e);
    // Whose figures these are: "last run: harmonic, ABSMC, sim" or "no run yet: harmonic".
    void setCaption(const QString& text);
    QString caption() const;
    void setEstimates(const std::array<double, 3>& estimate_J);
    // What interval the figures cover, under the caption: an incomplete run names its reason
    // and the interval that ran (the same for every supply); empty: none (a live run).
    void setCoverage(const QString& text, bool incomplete);
    QString coverage() const;
    // The savings of the shown figures ("–" while nothing of the experiment has run).
    QString summaryText() const { return latestSummary_; }
    // Latest sample per supply (nullptr: lane not in the run).
    void update(const std::array<const experiment::Sample*, 3>& last);
    void clear();
    // Shows the latest summary at once (the end of a run, a screenshot).
    void showLatestNow() { showSummary(true); }
    double barValue_J(int supply) const { return bars_->barValue_J(supply); }
    EnergyBars* bars() const { return bars_; }

private:
    // The summary is a rich-text table (a text layout on every change): while the energies
    // grow it is set at most every kSummaryMs, the latest text always landing by a timer.
    void showSummary(bool now);
    static constexpr int kSummaryMs = 250;
    EnergyBars* bars_;
    QLabel* caption_;
    QLabel* coverage_;
    QLabel* summary_;
    QTimer* summaryTimer_;
    QElapsedTimer summarySet_;
    QString latestSummary_;
    std::optional<experiment::PaperFigures> paper_;
    std::array<double, 3> estimate_{};
};

}  // namespace ehss::ui
