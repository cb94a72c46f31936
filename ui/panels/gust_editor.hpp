#pragma once
// The wind's discrete gusts (environment.wind.gusts) in the side panel's Environment group: a
// list of the scenario's gusts with Add and Remove, and the fields of the selected gust (the
// description's gust settings, SettingField rows with their ranges, wheel guard and refusals).
// Every edit is one undo step on the document (add, remove, or one field through setSettings). A
// gust is drawn into a run's wind at its start (the description flags gusts Restart), so each
// edit restarts the run at t = 0 at once, as "Apply and restart" does for the other restart
// settings, and emits restartApplied: holding gust edits pending would leave the list showing
// gusts the running flight does not have.
#include <vector>

#include <QWidget>

class QListWidget;
class QPushButton;

namespace mpcui {

class ScenarioDocument;
class SettingField;

class GustEditor : public QWidget {
  Q_OBJECT

 public:
  explicit GustEditor(ScenarioDocument* document, QWidget* parent = nullptr);

  QListWidget* list() const { return list_; }
  QPushButton* addButton() const { return add_; }
  QPushButton* removeButton() const { return remove_; }
  // The selected gust's fields, by template path ("environment.wind.gusts[i].start").
  SettingField* field(const QString& path) const;
  int selected() const;  // -1 when none

  // Appended when the operator presses Add: after the last gust (1 s later), 2 s long, 3 m/s across
  // the x axis of the paper frame (y): what a crosswind gust on the paper's path looks like.
  static constexpr double kNewDuration = 2.0, kNewAmplitudeY = 3.0, kNewFirstStart = 5.0;

 signals:
  void message(const QString& text);
  void restartApplied();

 private:
  void addGust();
  void removeGust();
  void edited(SettingField* field, double value);
  void refresh();

  ScenarioDocument* document_;
  QListWidget* list_ = nullptr;
  QPushButton* add_ = nullptr;
  QPushButton* remove_ = nullptr;
  QWidget* fields_ = nullptr;
  std::vector<SettingField*> fieldList_;
};

}  // namespace mpcui
