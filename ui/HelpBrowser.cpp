#include "HelpBrowser.h"

#include <QKeyEvent>

#include <QDesktopServices>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QScrollBar>
#include <QSplitter>
#include <QStyle>
#include <QTextBrowser>
#include <QToolButton>
#include <QVBoxLayout>

#include "Translations.h"

namespace ehss::ui {

namespace {
const QString kHelpRoot = QStringLiteral("qrc:/help/");
const QString kHelpPath = QStringLiteral("/help/");

bool isEnglish(const QString& lang) { return lang.isEmpty() || lang == QLatin1String("en"); }

// The Markdown text of an embedded page URL (empty if it is not one).
QString readPage(const QUrl& url) {
    const QUrl u = url.adjusted(QUrl::RemoveFragment);
    if (!HelpBrowser::isHelpPage(u)) return {};
    QFile f(QLatin1Char(':') + u.path());
    if (!f.open(QIODevice::ReadOnly)) return {};
    return QString::fromUtf8(f.readAll());
}
}  // namespace

std::vector<HelpPage> HelpBrowser::pages() {
    return {
        {QStringLiteral("index.md"), tr("User guide")},
        {QStringLiteral("charts.md"), tr("The charts")},
        {QStringLiteral("supplies.md"), tr("Supply architectures")},
        {QStringLiteral("alpha.md"), tr("Alpha and the energy trade-off")},
        {QStringLiteral("controllers.md"), tr("Controllers")},
        {QStringLiteral("sweeps.md"), tr("Sweeps and studies")},
        {QStringLiteral("rig.md"), tr("Connecting a rig")},
    };
}

QString HelpBrowser::language() { return Translations::current(); }

QUrl HelpBrowser::pageUrl(const QString& file, const QString& lang) {
    return QUrl(isEnglish(lang) ? kHelpRoot : kHelpRoot + lang + QLatin1Char('/')).resolved(QUrl(file));
}

QUrl HelpBrowser::pageUrl(const QString& file) {
    const QString lang = language();
    if (!isEnglish(lang)) {
        const QUrl translated = pageUrl(file, lang);
        if (isHelpPage(translated.adjusted(QUrl::RemoveFragment))) return translated;
    }
    return pageUrl(file, QStringLiteral("en"));
}

QString HelpBrowser::pageMarkdown(const QString& file, const QString& lang) { return readPage(pageUrl(file, lang)); }

QString HelpBrowser::pageMarkdown(const QString& file) { return readPage(pageUrl(file)); }

QUrl HelpBrowser::resolveLink(const QUrl& from, const QUrl& link) {
    if (!link.isRelative()) return link;
    return (from.isValid() && !from.isEmpty() ? from : pageUrl(QStringLiteral("index.md"))).resolved(link);
}

QUrl HelpBrowser::localized(const QUrl& url) {
    if (url.scheme() != QLatin1String("qrc") || !url.path().startsWith(kHelpPath)) return url;
    QString file = url.path().mid(kHelpPath.size());  // "charts.md" or "de/charts.md"
    const qsizetype slash = file.indexOf(QLatin1Char('/'));
    if (slash > 0 && QFileInfo(QLatin1Char(':') + kHelpPath + file.left(slash)).isDir()) file = file.mid(slash + 1);
    QUrl u = pageUrl(file);
    u.setFragment(url.fragment());
    return u;
}

bool HelpBrowser::isHelpPage(const QUrl& url) {
    if (url.scheme() != QLatin1String("qrc") || !url.path().startsWith(kHelpPath)) return false;
    return QFileInfo(QLatin1Char(':') + url.path()).isFile();
}

HelpBrowser::HelpBrowser(QWidget* parent) : QWidget(parent, Qt::Window) {
    setObjectName("helpBrowser");
    setWindowTitle(tr("EHSS Lab — User guide"));
    resize(900, 640);

    auto tool = [this](QStyle::StandardPixmap icon, const QString& text, const QString& tip, const char* name) {
        auto* b = new QToolButton;
        b->setObjectName(name);
        b->setIcon(style()->standardIcon(icon));
        b->setText(text);
        b->setToolTip(tip);
        b->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
        b->setAutoRaise(true);
        return b;
    };
    back_ = tool(QStyle::SP_ArrowBack, tr("Back"), tr("Previous page (Alt+Left)"), "helpBack");
    back_->setShortcut(QKeySequence::Back);
    forward_ = tool(QStyle::SP_ArrowForward, tr("Forward"), tr("Next page (Alt+Right)"), "helpForward");
    forward_->setShortcut(QKeySequence::Forward);
    home_ = tool(QStyle::SP_DirHomeIcon, tr("Contents"), tr("The guide's first page"), "helpHome");
    back_->setEnabled(false);
    forward_->setEnabled(false);
    message_ = new QLabel;
    message_->setObjectName("helpMessage");
    message_->setStyleSheet("color: #b03a2e;");
    auto* bar = new QHBoxLayout;
    bar->setContentsMargins(4, 2, 4, 2);
    bar->addWidget(back_);
    bar->addWidget(forward_);
    bar->addWidget(home_);
    bar->addSpacing(12);
    bar->addWidget(message_, 1);

    contents_ = new QListWidget;
    contents_->setObjectName("helpContents");
    for (const auto& p : pages()) {
        auto* item = new QListWidgetItem(p.title, contents_);
        item->setData(Qt::UserRole, p.file);
    }
    text_ = new QTextBrowser;
    text_->setObjectName("helpText");
    text_->setOpenLinks(false);  // links go through openLink(): pages, anchors, external
    text_->setSearchPaths({QStringLiteral(":/help")});
    auto* split = new QSplitter;
    split->addWidget(contents_);
    split->addWidget(text_);
    split->setStretchFactor(0, 0);
    split->setStretchFactor(1, 1);
    split->setSizes({210, 690});

    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(0);
    v->addLayout(bar);
    v->addWidget(split, 1);

    connect(back_, &QToolButton::clicked, text_, &QTextBrowser::backward);
    connect(forward_, &QToolButton::clicked, text_, &QTextBrowser::forward);
    connect(home_, &QToolButton::clicked, this, [this] { showPage(QStringLiteral("index.md")); });
    connect(text_, &QTextBrowser::backwardAvailable, back_, &QToolButton::setEnabled);
    connect(text_, &QTextBrowser::forwardAvailable, forward_, &QToolButton::setEnabled);
    connect(text_, &QTextBrowser::anchorClicked, this, &HelpBrowser::openLink);
    connect(text_, &QTextBrowser::sourceChanged, this, &HelpBrowser::onSourceChanged);
    connect(contents_, &QListWidget::itemActivated, this,
            [this](QListWidgetItem* it) { showPage(it->data(Qt::UserRole).toString()); });
    connect(contents_, &QListWidget::itemClicked, this,
            [this](QListWidgetItem* it) { showPage(it->data(Qt::UserRole).toString()); });
}

bool HelpBrowser::showPage(const QString& file) {
    const QUrl u = pageUrl(file);
    show();
    raise();
    activateWindow();
    if (!isHelpPage(u)) {
        message_->setText(tr("no help page '%1'").arg(file));
        return false;
    }
    message_->clear();
    QUrl withoutFragment = u;
    withoutFragment.setFragment(QString());
    if (text_->source().adjusted(QUrl::RemoveFragment) == withoutFragment && !u.hasFragment()) {
        text_->scrollToAnchor(QString());
        text_->verticalScrollBar()->setValue(0);
        return true;
    }
    text_->setSource(u, QTextDocument::MarkdownResource);
    return true;
}

QUrl HelpBrowser::currentUrl() const { return text_->source(); }

QString HelpBrowser::currentFile() const { return text_->source().adjusted(QUrl::RemoveFragment).fileName(); }

void HelpBrowser::openLink(const QUrl& link) {
    const QUrl target = localized(resolveLink(text_->source(), link));
    if (target.scheme() == QLatin1String("http") || target.scheme() == QLatin1String("https") ||
        target.scheme() == QLatin1String("mailto")) {
        QDesktopServices::openUrl(target);
        return;
    }
    if (!isHelpPage(target.adjusted(QUrl::RemoveFragment))) {
        message_->setText(tr("no help page '%1'").arg(link.toString()));
        return;
    }
    message_->clear();
    text_->setSource(target, QTextDocument::MarkdownResource);
}

void HelpBrowser::onSourceChanged(const QUrl& url) {
    const QString file = url.adjusted(QUrl::RemoveFragment).fileName();
    for (int i = 0; i < contents_->count(); ++i) {
        if (contents_->item(i)->data(Qt::UserRole).toString() == file) {
            QSignalBlocker block(contents_);
            contents_->setCurrentRow(i);
            setWindowTitle(tr("EHSS Lab — User guide: %1").arg(contents_->item(i)->text()));
        }
    }
}

void HelpBrowser::keyPressEvent(QKeyEvent* e) {
    // Esc closes the guide (the main window declines its emergency-stop shortcut here).
    if (e->key() == Qt::Key_Escape) {
        close();
        return;
    }
    QWidget::keyPressEvent(e);
}

}  // namespace ehss::ui
