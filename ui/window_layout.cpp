#include "window_layout.hpp"

#include <QComboBox>
#include <QMainWindow>
#include <QScreen>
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

QRect fittedGeometry(const QRect& window, const QSize& frame, const QRect& available) {
  const QSize room = (available.size() - frame).expandedTo(QSize(1, 1));
  QRect fitted(window.topLeft(), window.size().boundedTo(room));
  // The frame's top-left lies at the window's position less the frame's share; keep it on screen.
  const int left = available.left() + frame.width() / 2;
  const int top = available.top() + frame.height() - frame.width() / 2;
  const int right = available.right() - frame.width() / 2;
  const int bottom = available.bottom() - frame.width() / 2;
  if (fitted.right() > right) fitted.moveRight(right);
  if (fitted.bottom() > bottom) fitted.moveBottom(bottom);
  if (fitted.left() < left) fitted.moveLeft(left);
  if (fitted.top() < top) fitted.moveTop(top);
  return fitted;
}

void fitWindowToScreen(QWidget* window) {
  if (window->isMaximized() || window->isFullScreen()) return;
  const QScreen* screen = window->screen();
  if (screen == nullptr) return;
  const QSize frame = window->frameGeometry().size() - window->geometry().size();
  const QRect fitted = fittedGeometry(window->geometry(), frame, screen->availableGeometry());
  if (fitted != window->geometry()) window->setGeometry(fitted);
}

}  // namespace mpcui
