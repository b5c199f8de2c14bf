#pragma once
// A lane's shadow twin and its residual monitor, with the one rule for which rows they judge:
// used live (experiment::ExperimentRunner) and by the baseline that sets the thresholds
// (calibrate::twinBaseline), so that the thresholds are taken from the same statistic the
// live monitor compares with them (issue 20, item 5).
//
// The rule, per row (a reading, then the command written after it):
//  - the twin observes every reading (ShadowTwin::observe: irregular intervals give no
//    residual, a gap of more than 20 sample times without a reading re-anchors it, and the
//    monitor settles again);
//  - the monitor's interval is the measurement's (y.t_s after the previous reading's);
//  - approach, hold and tripped rows are not judged: the twin runs through them, the monitor's
//    statistics stay as they are, its evidence window goes on on loop time;
//  - a row counts (a baseline takes its moving RMS) when it has a residual, is judged and the
//    twin has settled (MonitorConfig::settle_s of valid rows after its anchor).
// Real time: construction allocates (ShadowTwin); anchor(), observe(), judge() and command() do
// not.
#include "rig/ResidualMonitor.h"
#include "rig/ShadowTwin.h"

namespace ehss::rig {

class TwinWatch {
public:
    TwinWatch(const TwinConfig& twin, const MonitorConfig& monitor);  // throws on a bad configuration

    // Anchors the twin at a reading (the lane's first); the monitor keeps its alarms.
    void anchor(const model::Measurement& y) noexcept;
    // The reading of a row: the twin's residuals (not yet judged).
    TwinSample observe(const model::Measurement& y) noexcept;
    // The monitor takes the row observed last: loop_s its loop time, experiment_s the time an
    // alarm reports, judged false for approach, hold and tripped rows. Returns the alarms
    // risen.
    int judge(double loop_s, double experiment_s, bool judged) noexcept;
    // The command written after the reading.
    void command(const model::ActuatorCommands& cmd) noexcept { twin_.command(cmd); }

    // The row judged last counts for a baseline (see above).
    bool counted() const { return counted_; }
    const TwinSample& last() const { return last_; }
    const ShadowTwin& twin() const { return twin_; }
    ResidualMonitor& monitor() { return monitor_; }
    const ResidualMonitor& monitor() const { return monitor_; }

private:
    ShadowTwin twin_;
    ResidualMonitor monitor_;
    TwinSample last_;
    double lastReading_s_ = 0.0, dt_s_ = 0.0;
    bool haveReading_ = false, counted_ = false;
};

}  // namespace ehss::rig
