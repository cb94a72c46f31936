#include "gust_editor.hpp"

#include <algorithm>

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "core/io/settings.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/setting_field.hpp"

namespace mpcui {

namespace {

QString gustText(int index, const mpc::Gust& g) {
  return QStringLiteral("#%1  %2 s + %3 s  [%4, %5, %6] m/s")
      .arg(index + 1)
      .arg(g.start, 0, 'g', 4)
      .arg(g.duration, 0, 'g', 4)
      .arg(g.amplitude.x(), 0, 'g', 3)
      .arg(g.amplitude.y(), 0, 'g', 3)
      .arg(g.amplitude.z(), 0, 'g', 3);
}

}  // namespace

GustEditor::GustEditor(ScenarioDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  setObjectName(QStringLiteral("gustEditor"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 4, 0, 0);
  layout->setSpacing(3);
  layout->addWidget(new QLabel(tr("Gusts (1 \xE2\x88\x92 cosine)"), this));
  list_ = new QListWidget(this);
  list_->setObjectName(QStringLiteral("gustList"));
  list_->setMaximumHeight(4 * list_->fontMetrics().lineSpacing() + 8);
  list_->setToolTip(tr("The wind's discrete gusts: start, duration and peak wind (paper frame)"));
  layout->addWidget(list_);
  auto* buttons = new QHBoxLayout;
  add_ = new QPushButton(tr("Add gust"), this);
  add_->setObjectName(QStringLiteral("gustAdd"));
  add_->setToolTip(tr("Appends a gust after the last one; the run restarts at t = 0."));
  remove_ = new QPushButton(tr("Remove gust"), this);
  remove_->setObjectName(QStringLiteral("gustRemove"));
  remove_->setToolTip(tr("Removes the selected gust; the run restarts at t = 0."));
  buttons->addWidget(add_);
  buttons->addWidget(remove_);
  layout->addLayout(buttons);

  fields_ = new QWidget(this);
  auto* fl = new QVBoxLayout(fields_);
  fl->setContentsMargins(0, 0, 0, 0);
  fl->setSpacing(3);
  layout->addWidget(fields_);
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.list != mpc::SettingList::Gusts) continue;
    auto* f = new SettingField(s, fields_);
    fl->addWidget(f->widget());
    fieldList_.push_back(f);
    connect(f, &SettingField::edited, this, [this, f](double v) { edited(f, v); });
    connect(f, &SettingField::refused, this, &GustEditor::message);
    connect(f, &SettingField::gestureBegan, document_, &ScenarioDocument::beginGesture);
    connect(f, &SettingField::gestureEnded, document_, &ScenarioDocument::endGesture);
  }

  connect(add_, &QPushButton::clicked, this, &GustEditor::addGust);
  connect(remove_, &QPushButton::clicked, this, &GustEditor::removeGust);
  connect(list_, &QListWidget::currentRowChanged, this, &GustEditor::refresh);
  connect(document_, &ScenarioDocument::changed, this, &GustEditor::refresh);
  connect(document_, &ScenarioDocument::editRefused, this, &GustEditor::refresh);
  refresh();
}

SettingField* GustEditor::field(const QString& path) const {
  for (SettingField* f : fieldList_)
    if (QString::fromStdString(f->setting().path) == path) return f;
  return nullptr;
}

int GustEditor::selected() const {
  const int row = list_->currentRow();
  return row >= 0 && row < static_cast<int>(document_->scenario().environment.wind.gusts.size()) ? row : -1;
}

void GustEditor::addGust() {
  const std::vector<mpc::Gust>& gusts = document_->scenario().environment.wind.gusts;
  mpc::Gust g;
  g.start = kNewFirstStart;
  for (const mpc::Gust& other : gusts) g.start = std::max(g.start, other.start + other.duration + 1.0);
  g.duration = kNewDuration;
  g.amplitude = mpc::Vec3(0.0, kNewAmplitudeY, 0.0);
  const int index = document_->addGust(g);
  if (index < 0) return;
  list_->setCurrentRow(index);
  emit message(tr("Gust #%1 added: the simulation restarted at t = 0.").arg(index + 1));
  emit restartApplied();
}

void GustEditor::removeGust() {
  const int index = selected();
  if (index < 0 || !document_->removeGust(index)) return;
  emit message(tr("Gust #%1 removed: the simulation restarted at t = 0.").arg(index + 1));
  emit restartApplied();
}

void GustEditor::edited(SettingField* field, double value) {
  const int index = selected();
  if (index < 0) return;
  const mpc::Setting& s = field->setting();
  const auto item = static_cast<std::size_t>(index);
  if (value == s.get(document_->scenario(), item)) return;
  if (document_->setSettings({{mpc::settingPath(s, item), value}},
                             tr("%1 of gust #%2").arg(settingLabel(s)).arg(index + 1)))
    emit restartApplied();
}

void GustEditor::refresh() {
  const std::vector<mpc::Gust>& gusts = document_->scenario().environment.wind.gusts;
  const int count = static_cast<int>(gusts.size());
  {
    // Rows follow the document (an edit, an undo, another file); the selection stays on its row,
    // or on the last one when that row went.
    const QSignalBlocker blocker(list_);
    const int keep = list_->currentRow();
    while (list_->count() > count) delete list_->takeItem(list_->count() - 1);
    while (list_->count() < count) list_->addItem(QString());
    for (int i = 0; i < count; ++i) list_->item(i)->setText(gustText(i, gusts[static_cast<std::size_t>(i)]));
    list_->setCurrentRow(count == 0 ? -1 : std::clamp(keep < 0 ? 0 : keep, 0, count - 1));
  }
  const int index = selected();
  remove_->setEnabled(index >= 0);
  fields_->setVisible(index >= 0);
  if (index < 0) return;
  for (SettingField* f : fieldList_) {
    const double v = f->setting().get(document_->scenario(), static_cast<std::size_t>(index));
    if (f->value() != v) f->setValue(v);
  }
}

}  // namespace mpcui
