#include "window_layout.hpp"

#include <QComboBox>
#include <QMainWindow>
#include <QSettings>

namespace mpcui {

bool restoreWindowLayout(QMainWindow* window, QComboBox* speed) {
  const QSettings settings;
  const int index = speed->findData(settings.value(QLatin1String(kSpeedKey), -1).toInt());
  if (index >= 0) speed->setCurrentIndex(index);  // the combo box tells the worker
  const QByteArray geometry = settings.value(QLatin1String(kGeometryKey)).toByteArray();
  if (geometry.isEmpty()) return false;
  window->restoreGeometry(geometry);
  window->restoreState(settings.value(QLatin1String(kStateKey)).toByteArray());
  return true;
}

void saveWindowLayout(const QMainWindow* window, const QComboBox* speed) {
  QSettings settings;
  settings.setValue(QLatin1String(kGeometryKey), window->saveGeometry());
  settings.setValue(QLatin1String(kStateKey), window->saveState());
  settings.setValue(QLatin1String(kSpeedKey), speed->currentData().toInt());
}

}  // namespace mpcui
