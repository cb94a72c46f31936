#pragma once
// The window as the operator left it: geometry, docks and toolbars (QMainWindow::saveState) and
// the simulation speed, kept in QSettings when the window closes and restored when the next one
// opens. Nothing is restored that no longer fits: a window kept on a larger screen (or the default
// size on a small one) is shrunk and moved into the screen's available area, since Qt's own check
// lets a saved size that fits the old screen stand, with the side panel and status bar off-screen.
#include <QRect>

class QComboBox;
class QMainWindow;
class QWidget;

namespace mpcui {

inline constexpr const char* kGeometryKey = "window/geometry";
inline constexpr const char* kStateKey = "window/state";
inline constexpr const char* kSpeedKey = "window/speed";

// Restores what saveWindowLayout kept; `speed`'s items carry a SimSpeed as data. False when
// nothing was kept (the caller keeps its default size).
bool restoreWindowLayout(QMainWindow* window, QComboBox* speed);
void saveWindowLayout(const QMainWindow* window, const QComboBox* speed);

// `window` (its frame, `frame` pixels wide and high beyond it) shrunk to fit `available` and moved
// inside it; unchanged when it already fits.
QRect fittedGeometry(const QRect& window, const QSize& frame, const QRect& available);
// Applies fittedGeometry on the screen the window is on (a maximised or full-screen window is the
// window manager's to fit).
void fitWindowToScreen(QWidget* window);

}  // namespace mpcui
