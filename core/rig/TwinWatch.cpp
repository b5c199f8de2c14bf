#include "rig/TwinWatch.h"

namespace ehss::rig {

TwinWatch::TwinWatch(const TwinConfig& twin, const MonitorConfig& monitor) : twin_(twin), monitor_(monitor) {}

void TwinWatch::anchor(const model::Measurement& y) noexcept {
    twin_.reset(y);
    last_ = {};
    lastReading_s_ = y.t_s;
    dt_s_ = 0.0;
    haveReading_ = true;
    counted_ = false;
}

TwinSample TwinWatch::observe(const model::Measurement& y) noexcept {
    dt_s_ = haveReading_ ? y.t_s - lastReading_s_ : 0.0;
    lastReading_s_ = y.t_s;
    haveReading_ = true;
    last_ = twin_.observe(y);
    return last_;
}

int TwinWatch::judge(double loop_s, double experiment_s, bool judged) noexcept {
    const int risen = monitor_.update(TwinTick{loop_s, experiment_s, dt_s_, judged}, last_);
    counted_ = last_.valid && judged && monitor_.settled();
    return risen;
}

}  // namespace ehss::rig
