#pragma once
// The side panel: avoidance mode, the paper's weights, the reference, the selected obstacle and
// the structural settings. It edits through ScenarioDocument and refreshes from its signals.
#include <functional>
#include <vector>

#include <QWidget>

#include "core/scenario.hpp"

class QComboBox;
class QCheckBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QPushButton;

namespace mpcui {

class ScenarioDocument;
class ParamRow;

class SidePanel : public QWidget {
  Q_OBJECT

 public:
  explicit SidePanel(ScenarioDocument* document, QWidget* parent = nullptr);

  // Rows are also reachable by objectName (e.g. "k1", "Q1_eps_x", "obstacle_K"), for tests.
  ParamRow* row(const QString& name) const;
  QComboBox* avoidanceBox() const { return avoidance_; }
  QPushButton* applyStructureButton() const { return applyStructure_; }

 signals:
  void message(const QString& text);

 private:
  QGroupBox* buildAvoidance();
  QGroupBox* buildReference();
  QGroupBox* buildPosition();
  QGroupBox* buildAttitude();
  QGroupBox* buildObstacle();
  QGroupBox* buildStructure();
  ParamRow* addRow(QWidget* group, const QString& name, const QString& label, const QString& unit, double lo,
                   double hi, int decimals, bool log, const QString& tip);
  void refreshAll();
  void refreshObstacle();
  void refreshStructure();
  void editPosition(const std::function<void(mpc::PositionMpcParams&)>& edit);
  void editAttitude(const std::function<void(mpc::AttitudeMpcParams&)>& edit);
  void editObstacle(const std::function<void(mpc::Obstacle&)>& edit);
  // Plain-text label of the ParamRow whose signal is being handled, for the undo text.
  QString editedName() const;

  ScenarioDocument* document_;
  std::vector<ParamRow*> rows_;
  QComboBox* avoidance_ = nullptr;
  QCheckBox* unlimitedRange_ = nullptr;
  QGroupBox* obstacleGroup_ = nullptr;
  QLabel* obstacleTitle_ = nullptr;
  QWidget* obstacleFields_ = nullptr;
  QDoubleSpinBox* sampleTime_ = nullptr;
  QDoubleSpinBox* positionHorizon_ = nullptr;
  QDoubleSpinBox* attitudeHorizon_ = nullptr;
  QLabel* structureInfo_ = nullptr;
  QPushButton* applyStructure_ = nullptr;
};

}  // namespace mpcui
