#include "wheel_guard.hpp"

#include <QCoreApplication>
#include <QEvent>
#include <QWidget>

namespace mpcui {

bool WheelGuard::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::Wheel) return false;
  const auto* widget = qobject_cast<QWidget*>(watched);
  if (widget == nullptr || widget->hasFocus()) return false;
  // Filtered and ignored: QApplication hands a wheel event on to the parent widget when it was
  // not accepted, so the scroll area around the panel scrolls while this widget stays unchanged.
  event->ignore();
  return true;
}

void guardWheel(QWidget* widget) {
  static WheelGuard* const guard = new WheelGuard(QCoreApplication::instance());
  widget->setFocusPolicy(Qt::StrongFocus);
  widget->installEventFilter(guard);
}

}  // namespace mpcui
