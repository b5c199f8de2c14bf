#pragma once
// The shadow twin's alarm causes in the user's language: the core gives them as static English
// text (rig::twinCauses(), core/rig/ResidualMonitor.cpp); their translations live in the context
// "TwinCause" of the application's .ts files, extracted by lupdate from TwinCauses.cpp.
#include <QString>
#include <span>

namespace ehss::ui {

// The cause in the installed language; a text without a translation is shown as given.
QString twinCauseText(const char* cause);
// The English texts lupdate extracts (tst_ui_twin: the same list as the core's).
std::span<const char* const> twinCauseSources();

}  // namespace ehss::ui
