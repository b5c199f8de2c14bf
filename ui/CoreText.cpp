#include "CoreText.h"

#include <QCoreApplication>
#include <QLocale>
#include <QRegularExpression>
#include <algorithm>
#include <vector>

namespace ehss::ui {

namespace {

constexpr const char* kContext = "ehss::core";

// Every message core writes that the GUI shows, as written by core (RunState.cpp,
// SafetySupervisor.cpp, RegisterMap.cpp, Experiment.cpp, PlantProfile.cpp, Backend.h, libmodbus
// and the C library's error texts). A new core message that reaches the screen gets a line here.
const char* const kTemplates[] = {
    // The run state machine (core/session/RunState.cpp): event kinds, inputs, states, the clock.
    QT_TRANSLATE_NOOP("ehss::core", "start"),
    QT_TRANSLATE_NOOP("ehss::core", "connecting"),
    QT_TRANSLATE_NOOP("ehss::core", "approach"),
    QT_TRANSLATE_NOOP("ehss::core", "running"),
    QT_TRANSLATE_NOOP("ehss::core", "pause"),
    QT_TRANSLATE_NOOP("ehss::core", "resume"),
    QT_TRANSLATE_NOOP("ehss::core", "trip"),
    QT_TRANSLATE_NOOP("ehss::core", "fault"),
    QT_TRANSLATE_NOOP("ehss::core", "estop"),
    QT_TRANSLATE_NOOP("ehss::core", "rearm"),
    QT_TRANSLATE_NOOP("ehss::core", "stop"),
    QT_TRANSLATE_NOOP("ehss::core", "finish"),
    QT_TRANSLATE_NOOP("ehss::core", "failure"),
    QT_TRANSLATE_NOOP("ehss::core", "refused"),
    QT_TRANSLATE_NOOP("ehss::core", "warning"),
    QT_TRANSLATE_NOOP("ehss::core", "activated"),
    QT_TRANSLATE_NOOP("ehss::core", "activation failed"),
    QT_TRANSLATE_NOOP("ehss::core", "approach done"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop"),
    QT_TRANSLATE_NOOP("ehss::core", "re-arm"),
    QT_TRANSLATE_NOOP("ehss::core", "step"),
    QT_TRANSLATE_NOOP("ehss::core", "ended"),
    QT_TRANSLATE_NOOP("ehss::core", "failed"),
    QT_TRANSLATE_NOOP("ehss::core", "idle"),
    QT_TRANSLATE_NOOP("ehss::core", "approaching"),
    QT_TRANSLATE_NOOP("ehss::core", "paused"),
    QT_TRANSLATE_NOOP("ehss::core", "holding"),
    QT_TRANSLATE_NOOP("ehss::core", "tripped"),
    QT_TRANSLATE_NOOP("ehss::core", "finished (complete)"),
    QT_TRANSLATE_NOOP("ehss::core", "finished (incomplete)"),
    QT_TRANSLATE_NOOP("ehss::core", "t = %1 s (approach)"),
    QT_TRANSLATE_NOOP("ehss::core", "t = %1 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 refused: %2"),
    QT_TRANSLATE_NOOP("ehss::core", "no run in progress"),
    QT_TRANSLATE_NOOP("ehss::core", "the run tripped (%1): it has ended; Stop or Re-arm ends it, then start a new run"),
    QT_TRANSLATE_NOOP("ehss::core", "a run is already %1"),
    QT_TRANSLATE_NOOP("ehss::core", "a trip is latched (%1): re-arm before starting"),
    QT_TRANSLATE_NOOP("ehss::core", "not connecting"),
    QT_TRANSLATE_NOOP("ehss::core", "not approaching"),
    QT_TRANSLATE_NOOP("ehss::core", "already paused"),
    QT_TRANSLATE_NOOP("ehss::core", "connecting to the rig: nothing to pause yet"),
    QT_TRANSLATE_NOOP("ehss::core", "not paused"),
    QT_TRANSLATE_NOOP("ehss::core", "connecting to the rig: nothing to resume"),
    QT_TRANSLATE_NOOP("ehss::core", "no trip in state %1"),
    QT_TRANSLATE_NOOP("ehss::core", "faults are reported while tripped"),
    QT_TRANSLATE_NOOP("ehss::core", "connecting to the rig: re-arm once the connection is made (it ends tripped)"),
    QT_TRANSLATE_NOOP("ehss::core", "nothing to re-arm: no trip is latched"),
    QT_TRANSLATE_NOOP("ehss::core", "the loop is not running"),
    QT_TRANSLATE_NOOP("ehss::core", "unknown input"),
    QT_TRANSLATE_NOOP("ehss::core", "run started"),
    QT_TRANSLATE_NOOP("ehss::core", "connecting to the rig"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop pressed while connecting"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop pressed while connecting: the rig is held at the safe output; no "
                                    "control command was sent"),
    QT_TRANSLATE_NOOP("ehss::core", "stopped by the operator while connecting"),
    QT_TRANSLATE_NOOP("ehss::core", "stopped by the operator while connecting: no control command was sent"),
    QT_TRANSLATE_NOOP("ehss::core", "approach to x_d(0)"),
    QT_TRANSLATE_NOOP("ehss::core", "the experiment clock starts"),
    QT_TRANSLATE_NOOP("ehss::core", "at x_d(0): the experiment clock starts"),
    QT_TRANSLATE_NOOP("ehss::core", "connect failed: %1"),
    QT_TRANSLATE_NOOP("ehss::core", "connect failed: %1; the emergency stop stays latched: re-arm before starting"),
    QT_TRANSLATE_NOOP("ehss::core", "paused: the loop holds the actuator where the reference stopped"),
    QT_TRANSLATE_NOOP("ehss::core", "resumed the approach to x_d(0)"),
    QT_TRANSLATE_NOOP("ehss::core", "resumed"),
    QT_TRANSLATE_NOOP("ehss::core", "safety trip: %1; the run has ended, the output is held safe"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (while tripped)"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop while connecting: latched; once connected the rig is held at the "
                                    "safe output and no control command is sent"),
    QT_TRANSLATE_NOOP("ehss::core", "EMERGENCY STOP: the safe output is forced; the run has ended"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop: already tripped, the output is safe"),
    QT_TRANSLATE_NOOP("ehss::core", "emergency stop latched with no run in progress: re-arm before the next start"),
    QT_TRANSLATE_NOOP("ehss::core", "trip acknowledged (%1): the run ends incomplete at %2; start a new run when ready"),
    QT_TRANSLATE_NOOP("ehss::core", "trip acknowledged (%1): ready for a new run"),
    QT_TRANSLATE_NOOP("ehss::core", "stop requested while connecting: the run ends once the connection is made"),
    QT_TRANSLATE_NOOP("ehss::core", "stopped after the trip (%1); the trip stays latched until re-armed"),
    QT_TRANSLATE_NOOP("ehss::core", "stopped by the operator; the run ends incomplete at %1"),
    QT_TRANSLATE_NOOP("ehss::core", "stopped by the operator at %1"),
    QT_TRANSLATE_NOOP("ehss::core", "the loop ended after the trip (%1)"),
    QT_TRANSLATE_NOOP("ehss::core", "ended during the approach"),
    QT_TRANSLATE_NOOP("ehss::core", "ended during the approach: the experiment never started"),
    QT_TRANSLATE_NOOP("ehss::core", "finished: the whole experiment ran (%1)"),
    QT_TRANSLATE_NOOP("ehss::core", "the run failed at %1: %2"),
    QT_TRANSLATE_NOOP("ehss::core", "tripped: %1"),
    QT_TRANSLATE_NOOP("ehss::core", "failed: %1"),
    // A failed recording (core/session/Session.cpp): the trip's cause, or the warning of a run
    // that goes on (FILE: what failed: strerror (errno N) stays as the C library words it).
    QT_TRANSLATE_NOOP("ehss::core", "recording failed: %1"),
    QT_TRANSLATE_NOOP("ehss::core", "%1; the run goes on unrecorded (recording.on_failure = continue)"),
    // Trips (core/rig/SafetySupervisor.cpp): causes and their descriptions, a lane's supply.
    QT_TRANSLATE_NOOP("ehss::core", "communication loss"),
    QT_TRANSLATE_NOOP("ehss::core", "device fault"),
    QT_TRANSLATE_NOOP("ehss::core", "backend fault"),
    QT_TRANSLATE_NOOP("ehss::core", "sensor not a number"),
    QT_TRANSLATE_NOOP("ehss::core", "sensor out of range"),
    QT_TRANSLATE_NOOP("ehss::core", "sensors frozen"),
    QT_TRANSLATE_NOOP("ehss::core", "position soft limit"),
    QT_TRANSLATE_NOOP("ehss::core", "pressure limit"),
    QT_TRANSLATE_NOOP("ehss::core", "valve command rate"),
    QT_TRANSLATE_NOOP("ehss::core", "command not a number"),
    QT_TRANSLATE_NOOP("ehss::core", "following error"),
    QT_TRANSLATE_NOOP("ehss::core", "loop overload"),
    QT_TRANSLATE_NOOP("ehss::core", "rig in use by another master"),
    QT_TRANSLATE_NOOP("ehss::core", "recording failed"),
    QT_TRANSLATE_NOOP("ehss::core", "not tripped"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (fixed pump)"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (VSPC)"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (load sensing)"),
    QT_TRANSLATE_NOOP("ehss::core", "fixed pump"),
    QT_TRANSLATE_NOOP("ehss::core", "load sensing"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 consecutive failed transactions (last: %3) at t = %4 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 consecutive failed transactions (first: %3; last: %4) at t = %5 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 at t = %2 s: %3"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (%2) at t = %3 s: %4"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 reads %3 at t = %4 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 = %3 %4 at t = %5 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: every sensor unchanged for %2 cycles at t = %3 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 V/s (limit %3 V/s) at t = %4 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 command %3 at t = %4 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: |x - x_d| = %2 mm above %3 mm for longer than %4 ms at t = %5 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 % of the ticks skipped (limit %3 %); the rig's reply time %4 ms (median "
                                    "of the last %5 exchanges, longest %6 ms) against the %7 ms control period at t = "
                                    "%8 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 % of the ticks skipped (limit %3 %); the rig's reply time %4 ms (median "
                                    "of the last %5 exchanges, longest %6 ms) against the %7 ms control period, so the "
                                    "loop itself is late (machine load or stalls) at t = %8 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 (%2) at t = %3 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1 at t = %2 s"),
    QT_TRANSLATE_NOOP("ehss::core", "%1: %2 at t = %3 s. What to do: %4"),
    QT_TRANSLATE_NOOP("ehss::core", "the device's status word (0x%1) reports a fault"),
    QT_TRANSLATE_NOOP("ehss::core", "Clear the fault on the device (its manual says what the status bits mean; a "
                                    "register map can name them under the status signal's \"bits\"), then re-arm."),
    QT_TRANSLATE_NOOP("ehss::core", "status word (%1 register %2) = 0x%3: %4"),
    QT_TRANSLATE_NOOP("ehss::core", "no bit set"),
    QT_TRANSLATE_NOOP("ehss::core", "not active"),
    QT_TRANSLATE_NOOP("ehss::core", "timeout"),
    QT_TRANSLATE_NOOP("ehss::core", "communication error"),
    QT_TRANSLATE_NOOP("ehss::core", "bad reply"),
    QT_TRANSLATE_NOOP("ehss::core", "solver failure"),
    QT_TRANSLATE_NOOP("ehss::core", "modbus://%1: %2"),
    // One master per rig and the safe output (core/rig/ModbusBackend.cpp).
    QT_TRANSLATE_NOOP("ehss::core", "rig in use by another master: %1; stop the other client's run or wait for it to "
                                    "end, then start again"),
    QT_TRANSLATE_NOOP("ehss::core", "rig in use by another master: %1"),
    QT_TRANSLATE_NOOP("ehss::core", "another client controls the rig: function %1 refused with exception 6 (server "
                                    "device busy)"),
    QT_TRANSLATE_NOOP("ehss::core", "another client writes the rig's outputs: holding register %1 (%2) reads 0x%3, "
                                    "this console wrote 0x%4"),
    QT_TRANSLATE_NOOP("ehss::core", "another client writes the rig's outputs: its heartbeat (holding register %1) went "
                                    "from %2 to %3 within 50 ms without this console"),
    QT_TRANSLATE_NOOP("ehss::core", "safe output: the enable coil off failed (%1); the valve and PRV commands at 0 were "
                                    "written"),
    QT_TRANSLATE_NOOP("ehss::core", "safe output: the enable coil off failed (%1); the valve and PRV commands at 0 "
                                    "failed (%2)"),
    QT_TRANSLATE_NOOP("ehss::core", "activation failed: %1"),
    // The C library's and libmodbus's error texts a connect or a transaction reports.
    QT_TRANSLATE_NOOP("ehss::core", "Connection refused"),
    QT_TRANSLATE_NOOP("ehss::core", "Connection timed out"),
    QT_TRANSLATE_NOOP("ehss::core", "Connection reset by peer"),
    QT_TRANSLATE_NOOP("ehss::core", "No route to host"),
    QT_TRANSLATE_NOOP("ehss::core", "Network is unreachable"),
    QT_TRANSLATE_NOOP("ehss::core", "Broken pipe"),
    QT_TRANSLATE_NOOP("ehss::core", "Resource temporarily unavailable"),
    QT_TRANSLATE_NOOP("ehss::core", "Operation now in progress"),
    QT_TRANSLATE_NOOP("ehss::core", "Illegal function"),
    QT_TRANSLATE_NOOP("ehss::core", "Illegal data address"),
    QT_TRANSLATE_NOOP("ehss::core", "Illegal data value"),
    QT_TRANSLATE_NOOP("ehss::core", "Slave device or server failure"),
    QT_TRANSLATE_NOOP("ehss::core", "Slave device or server is busy"),
    QT_TRANSLATE_NOOP("ehss::core", "Invalid data"),
    QT_TRANSLATE_NOOP("ehss::core", "Too many data"),
    QT_TRANSLATE_NOOP("ehss::core", "Response not from requested slave"),
    // The built-in experiments (resources/experiments/*.json, core/experiment/Experiment.cpp).
    QT_TRANSLATE_NOOP("ehss::core", "Harmonic 0.20 - 0.15 cos(2 pi 0.2 t) m, alpha %1 (paper Figs 4-7, 9)"),
    QT_TRANSLATE_NOOP("ehss::core", "Harmonic 0.20 - 0.15 cos(2 pi 0.2 t) m, alpha %1 (paper Fig 8)"),
    QT_TRANSLATE_NOOP("ehss::core", "Multi-step quintic moves 0.05-0.35 m, alpha %1 (paper Figs 10-12)"),
    QT_TRANSLATE_NOOP("ehss::core", "Alpha trade-off study: 0.20 - 0.15 cos(2 pi 0.4 t) m on the non-ideal plant"),
    QT_TRANSLATE_NOOP("ehss::core", "Figs 4-7, 9: measured on the rig (sensor noise, valve deadband, unstated load)."),
    QT_TRANSLATE_NOOP("ehss::core", "Fig 8: slightly smaller tracking error than alpha 0.86, more energy; no figures "
                                    "given."),
    QT_TRANSLATE_NOOP("ehss::core", "Figs 10-12: savings 'about' 62 % and 90 %; energies derived from them."),
    // A run's own label (core/session/RunHistory.cpp) and a sweep point's.
    QT_TRANSLATE_NOOP("ehss::core", "run %1"),
    QT_TRANSLATE_NOOP("ehss::core", "alpha = %1"),
    // Plant profiles (core/model/PlantProfile.cpp).
    QT_TRANSLATE_NOOP("ehss::core", "reference"),
    QT_TRANSLATE_NOOP("ehss::core", "nonideal"),
    QT_TRANSLATE_NOOP("ehss::core", "custom"),
};

struct Compiled {
    const char* source;
    QRegularExpression pattern;
    int fixedLength;  // characters of fixed text: the more, the more specific
};

const std::vector<Compiled>& compiled() {
    static const std::vector<Compiled> all = [] {
        std::vector<Compiled> out;
        static const QRegularExpression placeholder(QStringLiteral("%([1-9])"));
        for (const char* t : kTemplates) {
            const QString s = QString::fromUtf8(t);
            QString re = QStringLiteral("^");
            int fixed = 0, at = 0;
            auto it = placeholder.globalMatch(s);
            // A run's label ("run 3"): its number only, so that no other "run ..." text matches.
            const bool numeric = s == QLatin1String("run %1");
            while (it.hasNext()) {
                const auto m = it.next();
                const QString literal = s.mid(at, m.capturedStart() - at);
                re += QRegularExpression::escape(literal) + QStringLiteral("(?<p") + m.captured(1) +
                      (numeric ? QStringLiteral(">\\d+)") : QStringLiteral(">.+?)"));
                fixed += static_cast<int>(literal.size());
                at = static_cast<int>(m.capturedEnd());
            }
            re += QRegularExpression::escape(s.mid(at)) + QStringLiteral("$");
            fixed += static_cast<int>(s.size() - at);
            out.push_back({t, QRegularExpression(re, QRegularExpression::DotMatchesEverythingOption), fixed});
        }
        std::stable_sort(out.begin(), out.end(),
                         [](const Compiled& a, const Compiled& b) { return a.fixedLength > b.fixedLength; });
        return out;
    }();
    return all;
}

QString translateDepth(const QString& english, int depth) {
    if (english.isEmpty() || depth > 4) return english;
    for (const Compiled& c : compiled()) {
        const QRegularExpressionMatch m = c.pattern.match(english);
        if (!m.hasMatch()) continue;
        QString out = QCoreApplication::translate(kContext, c.source);
        // Fill %1..%9 at once (a variable part that itself contains "%2" is not refilled).
        static const QRegularExpression placeholder(QStringLiteral("%([1-9])"));
        QString filled;
        int at = 0;
        auto it = placeholder.globalMatch(out);
        while (it.hasNext()) {
            const auto p = it.next();
            filled += out.mid(at, p.capturedStart() - at);
            const QString part = m.captured(QStringLiteral("p") + p.captured(1));
            filled += m.capturedStart(QStringLiteral("p") + p.captured(1)) < 0 ? p.captured(0)
                                                                              : localNumber(translateDepth(part, depth + 1));
            at = static_cast<int>(p.capturedEnd());
        }
        return filled + out.mid(at);
    }
    return english;
}

}  // namespace

QString localNumber(const QString& text) {
    static const QRegularExpression fixed(QStringLiteral("^[-+]?\\d+(?:\\.(\\d+))?$"));
    static const QRegularExpression exponent(QStringLiteral("^[-+]?\\d+(?:\\.(\\d+))?[eE][-+]?\\d+$"));
    QLocale locale;
    locale.setNumberOptions(locale.numberOptions() | QLocale::OmitGroupSeparator);  // as num()
    if (locale.decimalPoint() == QLatin1String(".")) return text;  // written as core does
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok) return text;
    if (const auto m = fixed.match(text); m.hasMatch()) {
        return locale.toString(v, 'f', static_cast<int>(m.captured(1).size()));
    }
    if (const auto m = exponent.match(text); m.hasMatch()) {
        return locale.toString(v, 'g', static_cast<int>(m.captured(1).size()) + 1);
    }
    return text;
}

QString coreText(const QString& english) { return translateDepth(english, 0); }

QString num(double v, char format, int precision) {
    // No group separators: 12482,2 (German) and 12482.2 (English) read the same as core's text
    // and as a value box takes them.
    QLocale l;
    l.setNumberOptions(l.numberOptions() | QLocale::OmitGroupSeparator);
    return l.toString(v, format, precision);
}

QStringList coreTemplates() {
    QStringList out;
    for (const char* t : kTemplates) out << QString::fromUtf8(t);
    return out;
}

}  // namespace ehss::ui
