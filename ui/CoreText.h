#pragma once
// Core's messages in the language of the GUI.
//
// core/ is Qt-free and writes its texts in English: the CLI, the JSON and the exported event
// records keep them so (a recording reads the same on every machine). The GUI shows them
// through coreText(), which translates by template: each entry of the table in CoreText.cpp is
// an English message with %1..%9 for its variable parts (QT_TRANSLATE_NOOP, context
// "ehss::core", translated in resources/translations/*.ts like every other string). A text is
// matched against the templates, most specific (longest fixed text) first; each variable part
// is itself translated (the trip cause inside "safety trip: %1; ...") and a variable part that
// is a number is written in the locale (German: "1000,02", "t = 5,828 s"; no group separators). A text that no
// template matches is shown as it is: never dropped, never garbled.
#include <QString>
#include <QStringList>
#include <string>

namespace ehss::ui {

QString coreText(const QString& english);
inline QString coreText(const std::string& english) { return coreText(QString::fromStdString(english)); }

// A number as core wrote it ("5.828", "-0.110", "1e+09", "1000") in the locale's form with the
// same number of decimals; anything else unchanged.
QString localNumber(const QString& text);

// A number the GUI writes itself, in the locale's form (QLocale().toString, no group separators).
QString num(double v, char format = 'g', int precision = 6);

// The English templates (tests: each has a translation, none hides another).
QStringList coreTemplates();

}  // namespace ehss::ui
