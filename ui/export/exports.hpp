#pragma once
// What the planner writes besides the scenario: the current run as CSV (the columns of mpc-sim
// --out), the 3D view as PNG, the plots as PNG or SVG. Each reports success
// through message() and failure in a message box over `dialogParent`.
#include <QObject>

class QWidget;

namespace mpcui {

class PlotsPanel;
class RecordFeed;
class SceneView;

class Exports : public QObject {
  Q_OBJECT

 public:
  Exports(RecordFeed* feed, SceneView* view, PlotsPanel* plots, QWidget* dialogParent);

  bool exportRunCsv(const QString& path);
  bool exportViewPng(const QString& path);
  bool exportPlotsPng(const QString& path);
  bool exportPlots(const QString& path);  // PNG or SVG, by the suffix
  // The same, asking for the path first.
  void exportRunCsvDialog();
  void exportViewPngDialog();
  void exportPlotsDialog();

 signals:
  void message(const QString& text, int timeoutMs);

 private:
  // The message box or the status message after writing an image ("plots", "view").
  bool reportImageWrite(bool written, const QString& path, const QString& what, const QString& error);

  RecordFeed* feed_;
  SceneView* view_;
  PlotsPanel* plots_;
  QWidget* parent_;
};

}  // namespace mpcui
