#include "UnlikeModel.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ehss::vrig {

bool TransmitterDeviations::any() const {
    for (int i = 0; i < kTransmitterCount; ++i) {
        if (noise[static_cast<std::size_t>(i)] > 0.0 || step[static_cast<std::size_t>(i)] > 0.0) return true;
    }
    return false;
}

void Transmitters::configure(const TransmitterDeviations& d, std::uint32_t seed) noexcept {
    d_ = d;
    // One stream per sensor, apart from each other and from the rig's LSB dither (std::mt19937).
    for (int i = 0; i < kTransmitterCount; ++i) {
        streams_[static_cast<std::size_t>(i)].seed(0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(seed) + 1) +
                                                   static_cast<std::uint64_t>(i) * 0xBF58476D1CE4E5B9ull);
    }
}

double Transmitters::read(int signal, double y) noexcept {
    const auto i = static_cast<std::size_t>(signal);
    if (d_.noise[i] > 0.0) y += d_.noise[i] * streams_[i].gaussian();
    if (d_.step[i] > 0.0) y = d_.step[i] * std::round(y / d_.step[i]);
    return y;
}

void CommandDelay::push(double t_s, const model::ActuatorCommands& cmd) {
    if (!queue_.empty()) {
        const model::ActuatorCommands& last = queue_.back().cmd;
        if (last.valve_V == cmd.valve_V && last.prv_V == cmd.prv_V && last.enable == cmd.enable) return;
    }
    queue_.push_back({t_s + delay_s_, cmd});
}

model::ActuatorCommands CommandDelay::pop() {
    const model::ActuatorCommands c = queue_.front().cmd;
    queue_.pop_front();
    return c;
}

model::FrictionLaw makeFrictionLaw(const std::string& kind, double coulomb_N, double static_N,
                                   double stribeckVelocity_m_s, double viscous_N_s_m) {
    model::FrictionLaw f;
    if (kind == "model") return f;
    if (kind != "coulomb-viscous" && kind != "stribeck") {
        throw std::invalid_argument("--friction = '" + kind + "': unknown law; allowed: model, coulomb-viscous, stribeck");
    }
    f.replacesModel = true;
    f.coulomb_N = coulomb_N;
    f.viscous_N_s_m = viscous_N_s_m;
    f.static_N = coulomb_N;
    if (kind == "stribeck") {
        if (!(static_N >= coulomb_N)) {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "--friction-static-n = %g N is below --friction-coulomb-n = %g N; allowed [%g, 100000] N "
                          "(the static friction of a Stribeck law is at least its Coulomb friction)",
                          static_N, coulomb_N, coulomb_N);
            throw std::invalid_argument(buf);
        }
        f.static_N = static_N;
        f.stribeckVelocity_m_s = stribeckVelocity_m_s;
    }
    return f;
}

std::string describeFrictionLaw(const model::FrictionLaw& f) {
    if (!f.replacesModel) return "model (F_c tanh(v / v_s))";
    char buf[200];
    if (f.static_N == f.coulomb_N) {
        std::snprintf(buf, sizeof buf, "coulomb-viscous: F_C %g N, B_f %g N s/m", f.coulomb_N, f.viscous_N_s_m);
    } else {
        std::snprintf(buf, sizeof buf, "stribeck: F_C %g N, F_S %g N, v_St %g mm/s, B_f %g N s/m", f.coulomb_N,
                      f.static_N, f.stribeckVelocity_m_s * 1e3, f.viscous_N_s_m);
    }
    return buf;
}

}  // namespace ehss::vrig
