#include "TwinCauses.h"

#include <QCoreApplication>

namespace ehss::ui {

namespace {
constexpr const char* kSources[] = {
    QT_TRANSLATE_NOOP("TwinCause",
                      "a steady offset on x alone: position transmitter drift (or a velocity transmitter offset)"),
    QT_TRANSLATE_NOOP("TwinCause", "a steady offset on p1 alone: p1 transmitter drift"),
    QT_TRANSLATE_NOOP("TwinCause", "a steady offset on p2 alone: p2 transmitter drift"),
    QT_TRANSLATE_NOOP("TwinCause", "a steady offset on ps alone: ps transmitter drift"),
    QT_TRANSLATE_NOOP("TwinCause", "supply pressure below the twin at the same command: pump or PRV fault"),
    QT_TRANSLATE_NOOP("TwinCause", "p1 and p2 closer to each other than the twin: internal leakage up or valve flow "
                                   "gain down (worn spool)"),
    QT_TRANSLATE_NOOP("TwinCause", "p1 and p2 pushed apart or both up against the twin: a load force the twin does not have"),
    QT_TRANSLATE_NOOP("TwinCause", "p1 and p2 both below the twin: external leakage up or a pressure loss"),
    QT_TRANSLATE_NOOP("TwinCause", "motion differs from the twin with the chamber pressures as the twin's: friction or "
                                   "a load force"),
    QT_TRANSLATE_NOOP("TwinCause", "supply pressure differs from the twin: pump, PRV or ps transmitter"),
    QT_TRANSLATE_NOOP("TwinCause", "chamber pressure differs from the twin: load, leakage or transmitter"),
};
}  // namespace

QString twinCauseText(const char* cause) { return QCoreApplication::translate("TwinCause", cause); }

std::span<const char* const> twinCauseSources() { return kSources; }

}  // namespace ehss::ui
