#pragma once
// The user guide: the Markdown pages embedded under qrc:/help/ (resources/help/*.md) shown in
// a QTextBrowser, with a contents list, back / forward / home, and links between pages
// (`charts.md` resolves against the current page). External links (http, https, mailto) open
// in the desktop's browser; a link to a page that does not exist is refused with a message.
// Pages are shown in the language of the installed translation (Translations::current()):
// qrc:/help/de/<file> for German (resources/help/de/, same file names and anchors), falling
// back to the English page, page by page, where a translation has none.
#include <QUrl>
#include <QWidget>
#include <vector>

class QLabel;
class QListWidget;
class QTextBrowser;
class QToolButton;

class QKeyEvent;

namespace ehss::ui {

struct HelpPage {
    QString file;   // "charts.md", relative to qrc:/help/ (or qrc:/help/<lang>/)
    QString title;  // translated menu / contents title
};

class HelpBrowser : public QWidget {
    Q_OBJECT
public:
    // A top-level window (Qt::Window) owned by parent.
    explicit HelpBrowser(QWidget* parent = nullptr);

    // Every page of the guide, index first, in contents order.
    static std::vector<HelpPage> pages();
    // The language the pages are shown in: that of the installed translation ("en" if none).
    static QString language();
    // qrc:/help/<lang>/<file> in language() if that page exists, else the English qrc:/help/<file>.
    static QUrl pageUrl(const QString& file);
    // The page in one language, without fallback: qrc:/help/<file> for "en", else qrc:/help/<lang>/<file>.
    static QUrl pageUrl(const QString& file, const QString& lang);
    // The Markdown text of the page pageUrl(file) shows (empty if it does not exist).
    static QString pageMarkdown(const QString& file);
    // The Markdown text of the page in one language, without fallback (empty if there is none).
    static QString pageMarkdown(const QString& file, const QString& lang);
    // A link target seen from page `from`, resolved to an absolute URL.
    static QUrl resolveLink(const QUrl& from, const QUrl& link);
    // A help page URL of any language (qrc:/help/[<lang>/]<file>#anchor) as pageUrl() would
    // show it now, anchor kept; other URLs unchanged.
    static QUrl localized(const QUrl& url);
    // True when url is an embedded help page that exists.
    static bool isHelpPage(const QUrl& url);

    // Shows the window on a page ("index.md", "charts.md", optionally "charts.md#anchor").
    // False (and the message shown) if the page does not exist.
    bool showPage(const QString& file);
    QUrl currentUrl() const;
    QString currentFile() const;
    QTextBrowser* textBrowser() const { return text_; }

private:
    void openLink(const QUrl& link);
    void onSourceChanged(const QUrl& url);

    QTextBrowser* text_ = nullptr;
    QListWidget* contents_ = nullptr;
    QToolButton* back_ = nullptr;
    QToolButton* forward_ = nullptr;
    QToolButton* home_ = nullptr;
    QLabel* message_ = nullptr;

protected:
    void keyPressEvent(QKeyEvent* e) override;  // Esc closes the guide
};

}  // namespace ehss::ui
