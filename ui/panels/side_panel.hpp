#pragma once
// The side panel: every scenario setting of the description (core/io/settings.hpp), one group box per
// description group and one row per setting, the rarely changed ones (Setting::advanced) under a
// collapsed "Advanced" part of their group. It edits through ScenarioDocument::setSettings (one
// undo step per edit, named by the setting's label) and refreshes every row from the document.
//
// Live settings apply at once (the worker takes them at its next control period). Restart
// settings are held as pending edits (the row in italics, a note under "Apply and restart") until
// the button applies them together as one undo step; the run then starts again from t = 0 and
// plays (restartApplied).
//
// List items: the waypoints (reference.waypoints[i]) are edited in the view and the mission table
// (ui/table). Of the obstacles (obstacles[i].*) the panel shows the one selected in the view, in
// "Selected obstacle", its centre's height as its altitude (-z); the wind's gusts
// (environment.wind.gusts[i]) have a list with the selected gust's fields in the Environment
// group (gust_editor.hpp), whose edits restart the run at once.
#include <map>
#include <string>
#include <vector>

#include <QWidget>

#include "core/io/settings.hpp"

class QComboBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QScrollArea;
class QVBoxLayout;

namespace mpcui {

class GustEditor;
class ScenarioDocument;
class ParamRow;
class SettingField;

class SidePanel : public QWidget {
  Q_OBJECT

 public:
  explicit SidePanel(ScenarioDocument* document, QWidget* parent = nullptr);

  // A row by the objectName rule of SettingField: the setting's path ("position_mpc.k1",
  // "position_mpc.Q[5]"), the selected obstacle's by template ("obstacles[i].radius").
  ParamRow* row(const QString& path) const;
  QComboBox* choiceBox(const QString& path) const;
  QComboBox* avoidanceBox() const { return choiceBox(QStringLiteral("avoidance")); }
  SettingField* field(const QString& path) const;
  const std::vector<SettingField*>& fields() const { return fields_; }
  // Applies the pending restart settings; enabled while there are some.
  QPushButton* applyStructureButton() const { return apply_; }
  QLabel* pendingNote() const { return note_; }
  QScrollArea* scrollArea() const { return scroll_; }
  GustEditor* gusts() const { return gusts_; }
  // Restart settings edited and not applied yet, by path.
  const std::map<std::string, double>& pending() const { return pending_; }

 signals:
  void message(const QString& text);
  // The pending restart settings were applied: the run restarted at t = 0 and should play.
  void restartApplied();

 private:
  QGroupBox* buildGroup(mpc::SettingGroup group, QWidget* parent);
  QGroupBox* buildSelectedObstacle(QWidget* parent);
  SettingField* addField(const mpc::Setting& setting, QWidget* parent, QVBoxLayout* layout);
  void edited(SettingField* field, double value);
  void applyPending();
  void clearPending();
  void refresh();
  void refreshFooter();

  ScenarioDocument* document_;
  std::vector<SettingField*> fields_;
  std::map<std::string, double> pending_;
  QScrollArea* scroll_ = nullptr;
  QLabel* obstacleTitle_ = nullptr;
  QWidget* obstacleFields_ = nullptr;
  QLabel* note_ = nullptr;
  QPushButton* apply_ = nullptr;
  GustEditor* gusts_ = nullptr;
};

}  // namespace mpcui
