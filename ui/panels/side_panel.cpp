#include "side_panel.hpp"

#include <cmath>

#include <QComboBox>
#include <QFrame>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalBlocker>
#include <QStringList>
#include <QToolButton>
#include <QVBoxLayout>

#include "core/control/controller_params.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/gust_editor.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/setting_field.hpp"

namespace mpcui {

namespace {

using mpc::SettingGroup;

// The panel's order: what an operator changes while watching a flight first.
constexpr SettingGroup kOrder[] = {SettingGroup::Obstacles, SettingGroup::PositionMpc, SettingGroup::AttitudeMpc,
                                   SettingGroup::Reference, SettingGroup::Run,         SettingGroup::Vehicle,
                                   SettingGroup::Environment, SettingGroup::Estimator};

QString pathOf(const mpc::Setting& s) { return QString::fromStdString(s.path); }

// The selected obstacle's rows of its own shape: a box's size and yaw, a cylinder's or prism's
// ends; a radius only where there is one (a box's and a prism's extent is their size and
// footprint), a height only where it is not a prism's ends.
bool shownFor(const mpc::Setting& s, const mpc::Scenario& scenario, std::size_t item) {
  if (s.inItem && !s.inItem(scenario, item)) return false;
  const mpc::ObstacleShape shape = scenario.obstacles[item].shape;
  if (s.path == "obstacles[i].radius")
    return shape == mpc::ObstacleShape::Sphere || shape == mpc::ObstacleShape::Cylinder;
  if (s.path == "obstacles[i].center[2]") return shape != mpc::ObstacleShape::Prism;
  return true;
}

}  // namespace

SidePanel::SidePanel(ScenarioDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->setSpacing(4);

  // The groups scroll; the Apply and restart footer stays in sight below them.
  auto* content = new QWidget;
  auto* layout = new QVBoxLayout(content);
  layout->setContentsMargins(6, 6, 6, 6);
  for (SettingGroup g : kOrder) {
    layout->addWidget(buildGroup(g, content));
    if (g == SettingGroup::Obstacles) layout->addWidget(buildSelectedObstacle(content));
  }
  layout->addStretch(1);
  scroll_ = new QScrollArea(this);
  scroll_->setObjectName(QStringLiteral("settingsScroll"));
  scroll_->setWidget(content);
  scroll_->setWidgetResizable(true);
  scroll_->setFrameShape(QFrame::NoFrame);
  scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll_->setMinimumWidth(content->sizeHint().width() + scroll_->verticalScrollBar()->sizeHint().width() + 4);
  outer->addWidget(scroll_, 1);

  auto* footer = new QWidget(this);
  auto* fl = new QVBoxLayout(footer);
  fl->setContentsMargins(6, 0, 6, 6);
  apply_ = new QPushButton(tr("Apply and restart"), footer);
  apply_->setObjectName(QStringLiteral("applyRestart"));
  // A click leaves the keyboard focus where it was: the button disables itself once applied, and
  // a focused disabled button would hand the focus on to an unrelated field.
  apply_->setFocusPolicy(Qt::TabFocus);
  apply_->setToolTip(tr("The settings in italics change the size or the timing of the problems, or what a run draws "
                        "at its start: applying them restarts the simulation at t = 0."));
  fl->addWidget(apply_);
  // Three lines are reserved: the note appearing or growing never moves the button (the first
  // click must land where the operator aimed).
  note_ = new QLabel(footer);
  note_->setObjectName(QStringLiteral("pendingNote"));
  note_->setWordWrap(true);
  note_->setTextFormat(Qt::RichText);
  note_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  note_->setFixedHeight(3 * note_->fontMetrics().lineSpacing() + 4);
  fl->addWidget(note_);
  outer->addWidget(footer);
  connect(apply_, &QPushButton::clicked, this, &SidePanel::applyPending);

  connect(document_, &ScenarioDocument::changed, this, &SidePanel::refresh);
  connect(document_, &ScenarioDocument::selectionChanged, this, &SidePanel::refresh);
  // Undo, redo and a new document make pending edits of the old state meaningless.
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &SidePanel::clearPending);
  connect(document_, &ScenarioDocument::historyApplied, this, &SidePanel::clearPending);
  // A refused edit leaves the document as it was: show its values again, not the refused one.
  connect(document_, &ScenarioDocument::editRefused, this, &SidePanel::refresh);
  refresh();
}

SettingField* SidePanel::addField(const mpc::Setting& setting, QWidget* parent, QVBoxLayout* layout) {
  auto* f = new SettingField(setting, parent);
  layout->addWidget(f->widget());
  fields_.push_back(f);
  connect(f, &SettingField::edited, this, [this, f](double v) { edited(f, v); });
  connect(f, &SettingField::refused, this, &SidePanel::message);
  // One undo step per slider gesture, however many values the drag went through.
  connect(f, &SettingField::gestureBegan, document_, &ScenarioDocument::beginGesture);
  connect(f, &SettingField::gestureEnded, document_, &ScenarioDocument::endGesture);
  return f;
}

QGroupBox* SidePanel::buildGroup(SettingGroup group, QWidget* parent) {
  auto* box = new QGroupBox(QString::fromLatin1(mpc::groupLabel(group)), parent);
  box->setObjectName(QStringLiteral("group.") + QString::fromLatin1(mpc::toString(group)));
  box->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
  auto* layout = new QVBoxLayout(box);
  layout->setSpacing(3);
  QWidget* advanced = nullptr;
  QVBoxLayout* advancedLayout = nullptr;
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.group != group || s.list != mpc::SettingList::None || s.advanced) continue;
    addField(s, box, layout);
  }
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.group != group || s.list != mpc::SettingList::None || !s.advanced) continue;
    if (advanced == nullptr) {
      auto* toggle = new QToolButton(box);
      toggle->setObjectName(QStringLiteral("advanced.") + QString::fromLatin1(mpc::toString(group)));
      toggle->setText(tr("Advanced"));
      toggle->setCheckable(true);
      toggle->setChecked(false);
      toggle->setArrowType(Qt::RightArrow);
      toggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
      toggle->setAutoRaise(true);
      layout->addWidget(toggle);
      advanced = new QWidget(box);
      advanced->setObjectName(toggle->objectName() + QStringLiteral(".content"));
      advancedLayout = new QVBoxLayout(advanced);
      advancedLayout->setContentsMargins(0, 0, 0, 0);
      advancedLayout->setSpacing(3);
      layout->addWidget(advanced);
      advanced->setVisible(false);  // collapsed until asked for
      connect(toggle, &QToolButton::toggled, advanced, [toggle, advanced](bool open) {
        toggle->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
        advanced->setVisible(open);
      });
    }
    addField(s, advanced, advancedLayout);
  }
  if (group == SettingGroup::Environment) {
    gusts_ = new GustEditor(document_, box);
    layout->insertWidget(advanced ? layout->indexOf(advanced) - 1 : layout->count(), gusts_);
    connect(gusts_, &GustEditor::message, this, &SidePanel::message);
    connect(gusts_, &GustEditor::restartApplied, this, &SidePanel::restartApplied);
  }
  return box;
}

QGroupBox* SidePanel::buildSelectedObstacle(QWidget* parent) {
  auto* box = new QGroupBox(tr("Selected obstacle"), parent);
  box->setObjectName(QStringLiteral("group.selected_obstacle"));
  box->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
  auto* layout = new QVBoxLayout(box);
  obstacleTitle_ = new QLabel(box);
  obstacleTitle_->setObjectName(QStringLiteral("obstacleTitle"));
  obstacleTitle_->setWordWrap(true);
  layout->addWidget(obstacleTitle_);
  obstacleFields_ = new QWidget(box);
  auto* fl = new QVBoxLayout(obstacleFields_);
  fl->setContentsMargins(0, 0, 0, 0);
  fl->setSpacing(3);
  layout->addWidget(obstacleFields_);
  // Heights read as altitudes (the frame's z points down: z = 2 is 2 m below the origin): the
  // centre's z is shown as its altitude, in its place.
  for (const mpc::Setting& s : mpc::settings())
    if (s.list == mpc::SettingList::Obstacles)
      addField(s.path == "obstacles[i].center[2]" ? altitudeSetting(s) : s, obstacleFields_, fl);
  auto* remove = new QPushButton(tr("Delete obstacle"), obstacleFields_);
  remove->setToolTip(tr("Removes the selected obstacle (Delete key in the view)."));
  fl->addWidget(remove);
  connect(remove, &QPushButton::clicked, this, [this] {
    if (document_->selectedObstacle() >= 0) document_->removeObstacle(document_->selectedObstacle());
  });
  return box;
}

ParamRow* SidePanel::row(const QString& path) const {
  const SettingField* f = field(path);
  return f ? f->row() : nullptr;
}

QComboBox* SidePanel::choiceBox(const QString& path) const {
  const SettingField* f = field(path);
  return f ? f->combo() : nullptr;
}

SettingField* SidePanel::field(const QString& path) const {
  for (SettingField* f : fields_)
    if (pathOf(f->setting()) == path) return f;
  return nullptr;
}

void SidePanel::edited(SettingField* field, double value) {
  const mpc::Setting& s = field->setting();
  const mpc::Scenario& scenario = document_->scenario();
  if (s.list == mpc::SettingList::Obstacles) {
    const int i = document_->selectedObstacle();
    if (i < 0 || i >= static_cast<int>(scenario.obstacles.size())) return;
    const auto item = static_cast<std::size_t>(i);
    const QString name = QStringLiteral("%1 #%2")
                             .arg(QString::fromLatin1(mpc::toString(scenario.obstacles[item].shape)))
                             .arg(i + 1);
    document_->setSettings({{mpc::settingPath(s, item), value}},
                           QStringLiteral("%1 of %2").arg(settingLabel(s), name));
    return;
  }
  if (s.apply == mpc::SettingApply::Restart) {
    if (value == s.get(scenario, 0))
      pending_.erase(s.path);
    else
      pending_[s.path] = value;
    refresh();
    return;
  }
  document_->setSettings({{s.path, value}}, settingLabel(s));
}

void SidePanel::applyPending() {
  if (pending_.empty()) return;
  std::vector<std::pair<std::string, double>> values(pending_.begin(), pending_.end());
  QStringList labels;  // in the description's (the file's) order
  for (const mpc::Setting& s : mpc::settings())
    if (pending_.count(s.path)) labels << settingLabel(s);
  pending_.clear();
  // A refused combination has already said why (editRefused): claiming a restart would hide it.
  if (document_->setSettings(values, labels.join(QStringLiteral(", ")))) {
    emit message(tr("%1 applied: the simulation restarted at t = 0.").arg(labels.join(QStringLiteral(", "))));
    emit restartApplied();
  }
  refresh();
}

void SidePanel::clearPending() {
  pending_.clear();
  refresh();
}

void SidePanel::refresh() {
  const mpc::Scenario& sc = document_->scenario();
  const int selected = document_->selectedObstacle();
  const bool haveObstacle = selected >= 0 && selected < static_cast<int>(sc.obstacles.size());
  for (SettingField* f : fields_) {
    const mpc::Setting& s = f->setting();
    double v = 0.0;
    if (s.list == mpc::SettingList::Obstacles) {
      if (!haveObstacle) continue;
      const bool shown = shownFor(s, sc, static_cast<std::size_t>(selected));
      f->widget()->setVisible(shown);
      if (!shown) continue;
      v = s.get(sc, static_cast<std::size_t>(selected));
    } else {
      const auto it = pending_.find(s.path);
      v = it != pending_.end() ? it->second : s.get(sc, 0);
    }
    // Only a row that shows something else is set: a field being typed in keeps its text.
    if (f->value() != v) f->setValue(v);
    f->setPending(pending_.count(s.path) != 0);
  }
  if (haveObstacle) {
    const mpc::Obstacle& o = sc.obstacles[static_cast<std::size_t>(selected)];
    obstacleTitle_->setText(tr("#%1 %2. Altitude = \u2212z: the frame's z points down.")
                                .arg(selected + 1)
                                .arg(QString::fromLatin1(mpc::toString(o.shape))));
  } else if (document_->selectedBoundary() >= 0) {
    // A fence has no fields: its corners are edited in the view.
    obstacleTitle_->setText(tr("Fence #%1 selected (an inclusion fence, not an obstacle): drag its white corners in the "
                               "view; Delete removes it.")
                                .arg(document_->selectedBoundary() + 1));
  } else {
    obstacleTitle_->setText(tr("None selected. Click an obstacle in <i>Select / move</i>, or place one."));
  }
  obstacleFields_->setVisible(haveObstacle);
  refreshFooter();
}

void SidePanel::refreshFooter() {
  mpc::Scenario next = document_->scenario();
  QStringList labels;
  for (const mpc::Setting& s : mpc::settings()) {
    const auto it = pending_.find(s.path);
    if (it == pending_.end()) continue;
    s.set(next, 0, it->second);
    labels << settingLabel(s).toHtmlEscaped();
  }
  apply_->setEnabled(!pending_.empty());
  QString text = tr("P<sub>p</sub> = %1, P<sub>r</sub> = %2 samples.")
                     .arg(mpc::horizonSteps(next.positionMpc.horizon, next.sampleTime))
                     .arg(mpc::horizonSteps(next.attitudeMpc.horizon, next.sampleTime));
  if (!labels.empty()) text += tr(" <b>Not applied yet (needs a restart):</b> %1.").arg(labels.join(QStringLiteral(", ")));
  note_->setText(text);
}

}  // namespace mpcui
