#include "Translations.h"

#include <QCoreApplication>
#include <QDir>
#include <QLibraryInfo>
#include <QLocale>
#include <QTranslator>
#include <utility>

namespace ehss::ui {

namespace {
const QString kDir = QStringLiteral(":/i18n");
const QString kPrefix = QStringLiteral("ehss_lab_");
// The instance whose translation is installed now (translators are process-wide).
const Translations* gActive = nullptr;
}  // namespace

Translations::Translations(QString qtTranslationsDir) : qtDir_(std::move(qtTranslationsDir)) {}

Translations::~Translations() { remove(); }

QString Translations::defaultQtTranslationsDir() { return QLibraryInfo::path(QLibraryInfo::TranslationsPath); }

QStringList Translations::available() {
    QStringList codes{QStringLiteral("en")};
    const QStringList files = QDir(kDir).entryList({kPrefix + QStringLiteral("*.qm")}, QDir::Files, QDir::Name);
    for (const QString& f : files) codes << f.mid(kPrefix.size(), f.size() - kPrefix.size() - 3);
    return codes;
}

QString Translations::current() { return gActive ? gActive->language() : QStringLiteral("en"); }

void Translations::remove() {
    for (auto* t : {&app_, &qt_}) {
        if (*t) QCoreApplication::removeTranslator(t->get());
        t->reset();
    }
    language_ = QStringLiteral("en");
    if (gActive == this) {
        gActive = nullptr;
        QLocale::setDefault(QLocale::system());
    }
}

bool Translations::install(const QString& code, QString* warning) {
    remove();
    if (warning) warning->clear();
    const QLocale locale(code);
    const QString lang = QLocale::languageToCode(locale.language());
    if (lang == QLatin1String("en") && code.startsWith(QLatin1String("en"))) return true;
    auto app = std::make_unique<QTranslator>();
    // Tries ehss_lab_de_DE.qm, then ehss_lab_de.qm.
    if (code.isEmpty() || locale.language() == QLocale::C || !app->load(locale, QStringLiteral("ehss_lab"), QStringLiteral("_"), kDir)) {
        if (warning) {
            *warning = QCoreApplication::translate("ehss::ui::Translations",
                                                   "no translation for language '%1' (available: %2); using English")
                           .arg(code, available().join(QStringLiteral(", ")));
        }
        return false;
    }
    QCoreApplication::installTranslator(app.get());
    app_ = std::move(app);
    language_ = lang;
    gActive = this;
    // Numbers in the language's form too (German: 1.000,02); value boxes read either form.
    QLocale::setDefault(locale);
    // Qt's own strings: qtbase_de_AT.qm, then qtbase_de.qm.
    auto qt = std::make_unique<QTranslator>();
    if (qt->load(locale, QStringLiteral("qtbase"), QStringLiteral("_"), qtDir_)) {
        QCoreApplication::installTranslator(qt.get());
        qt_ = std::move(qt);
    } else if (warning) {
        *warning = QCoreApplication::translate("ehss::ui::Translations",
                                               "Qt's own translation qtbase_%1.qm is not in '%2'; Qt's standard "
                                               "buttons and dialogs stay in English")
                       .arg(lang, QDir::toNativeSeparators(qtDir_));
    }
    return true;
}

void Translations::installForSystemLocale(QString* warning) {
    if (warning) warning->clear();
    for (const QString& ui : QLocale::system().uiLanguages()) {
        const QString code = QLocale(ui).name();
        if (code.startsWith(QLatin1String("en")) || code == QLatin1String("C")) return;  // English first: keep it
        if (install(code, warning)) return;
        if (warning) warning->clear();  // no translation for this one: try the next, quietly
    }
}

}  // namespace ehss::ui
