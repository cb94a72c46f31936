#pragma once
// The window as the operator left it: geometry, docks and toolbars (QMainWindow::saveState) and
// the simulation speed, kept in QSettings when the window closes and restored when the next one
// opens. Nothing is restored that no longer fits: Qt places a saved geometry back on a screen.
class QComboBox;
class QMainWindow;

namespace mpcui {

inline constexpr const char* kGeometryKey = "window/geometry";
inline constexpr const char* kStateKey = "window/state";
inline constexpr const char* kSpeedKey = "window/speed";

// Restores what saveWindowLayout kept; `speed`'s items carry a SimSpeed as data. False when
// nothing was kept (the caller keeps its default size).
bool restoreWindowLayout(QMainWindow* window, QComboBox* speed);
void saveWindowLayout(const QMainWindow* window, const QComboBox* speed);

}  // namespace mpcui
