#pragma once
// A most-recent-first list in the settings (recent setups, recent rig connections).
#include <QSettings>
#include <QString>
#include <QStringList>

namespace ehss::ui {

// Puts value first in the list under key (once), keeping at most max entries.
inline void pushRecent(QSettings& settings, const char* key, const QString& value, int max) {
    QStringList r = settings.value(key).toStringList();
    r.removeAll(value);
    r.prepend(value);
    while (r.size() > max) r.removeLast();
    settings.setValue(key, r);
}

}  // namespace ehss::ui
