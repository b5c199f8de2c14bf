#pragma once
// The application's translations: ehss_lab_<code>.qm embedded under :/i18n/ (built from
// resources/translations/*.ts by qt_add_translations), plus Qt's own qtbase_<code>.qm from Qt's
// translations folder (standard dialog buttons, the file dialog). English is the source language
// and needs no file. Installed once at start-up, before the first window is built.
#include <QString>
#include <QStringList>
#include <memory>

class QTranslator;

namespace ehss::ui {

class Translations {
public:
    // qtTranslationsDir: where Qt's own qtbase_<code>.qm are looked up; by default Qt's
    // QLibraryInfo::TranslationsPath (Debian: /usr/share/qt6/translations, from the package
    // qt6-translations-l10n).
    explicit Translations(QString qtTranslationsDir = defaultQtTranslationsDir());
    ~Translations();
    Translations(const Translations&) = delete;
    Translations& operator=(const Translations&) = delete;

    static QString defaultQtTranslationsDir();
    // Language codes with a translation, "en" (the source language) first.
    static QStringList available();
    // The language of the translation installed now by any Translations, "en" if none (what
    // the help browser shows its pages in).
    static QString current();

    // Installs the translation for code ("de", "de_DE", "en"). Returns false, with a warning
    // naming the code and the available languages, when there is none; the application then
    // stays in English. Returns true with a warning when the application's translation is
    // installed but Qt's own (qtbase_<code>.qm) is not found: Qt's standard buttons and
    // dialogs then stay in English.
    bool install(const QString& code, QString* warning = nullptr);
    // Installs the best translation for the system locale's UI languages; English if none.
    // The warning, if any, is the one about Qt's own translation.
    void installForSystemLocale(QString* warning = nullptr);
    // The language in use ("en" when no translation is installed).
    QString language() const { return language_; }
    // True when Qt's own translation for language() is installed.
    bool hasQtTranslation() const { return qt_ != nullptr; }

private:
    void remove();
    QString qtDir_;
    std::unique_ptr<QTranslator> app_;
    std::unique_ptr<QTranslator> qt_;  // Qt's own strings (standard buttons), if found
    QString language_ = QStringLiteral("en");
};

}  // namespace ehss::ui
