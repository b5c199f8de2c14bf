#pragma once
// What the help tests read out of a Markdown page: its links, anchors and headings, as Qt's
// Markdown importer (the one the help browser uses) sees them.
#include <QList>
#include <QStringList>
#include <QTextBlock>
#include <QTextDocument>
#include <QUrl>

namespace ehss::test {

// Every link target in a Markdown page, in order, as written.
inline QList<QUrl> linksOf(const QString& markdown) {
    QTextDocument doc;
    doc.setMarkdown(markdown);
    QList<QUrl> links;
    for (QTextBlock b = doc.begin(); b.isValid(); b = b.next()) {
        for (auto it = b.begin(); !it.atEnd(); ++it) {
            const QTextCharFormat f = it.fragment().charFormat();
            if (f.isAnchor() && !f.anchorHref().isEmpty()) links << QUrl(f.anchorHref());
        }
    }
    return links;
}

// Every anchor name a Markdown page defines.
inline QStringList anchorsOf(const QString& markdown) {
    QTextDocument doc;
    doc.setMarkdown(markdown);
    QStringList names;
    for (QTextBlock b = doc.begin(); b.isValid(); b = b.next()) {
        for (auto it = b.begin(); !it.atEnd(); ++it) names << it.fragment().charFormat().anchorNames();
    }
    return names;
}

// The heading levels of a Markdown page, in order (1 for "#", 2 for "##").
inline QList<int> headingsOf(const QString& markdown) {
    QTextDocument doc;
    doc.setMarkdown(markdown);
    QList<int> levels;
    for (QTextBlock b = doc.begin(); b.isValid(); b = b.next()) {
        if (b.blockFormat().headingLevel() > 0) levels << b.blockFormat().headingLevel();
    }
    return levels;
}

inline bool isExternal(const QUrl& u) {
    return u.scheme() == QLatin1String("http") || u.scheme() == QLatin1String("https") ||
           u.scheme() == QLatin1String("mailto");
}

}  // namespace ehss::test
