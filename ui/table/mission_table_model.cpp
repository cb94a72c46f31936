#include "mission_table_model.hpp"

#include "ui/status/number_format.hpp"

#include <cmath>

#include <QBrush>
#include <QColor>
#include <QPalette>
#include <QRegularExpression>
#include <QStringList>

#include "ui/model/scenario_document.hpp"
#include "ui/panels/setting_field.hpp"
#include "ui/table/world_text.hpp"

namespace mpcui {

namespace {

const mpc::Setting* setting(const char* path) {
  const mpc::Setting* s = mpc::findSetting(path);
  Q_ASSERT_X(s, "MissionTableModel", path);
  return s;
}

// Shown at the column's decimals, as the number columns beside it; edited exactly (a value typed
// or kept unchanged is not rounded by the cell's own text).
QString triple(const mpc::Vec3& v, int decimals, bool edit) {
  if (!edit) return fmt::vector(v, decimals);
  auto exact = [](double x) { return QString::fromStdString(mpc::formatShortest(x + 0.0)); };
  return QStringLiteral("%1, %2, %3").arg(exact(v.x()), exact(v.y()), exact(v.z()));
}

// The template path of component k of the vector whose x component is `x` ("...Q[0]" -> "...Q[2]").
std::string componentPath(const mpc::Setting& x, int k) {
  std::string path = x.path;
  path[path.size() - 2] = static_cast<char>('0' + k);
  return path;
}

// "Qᵢ" of "Qᵢ x": a vector's name without its component.
QString vectorLabel(const mpc::Setting& x) {
  QString label = settingLabel(x);
  if (label.endsWith(QLatin1String(" x"))) label.chop(2);
  return label;
}

constexpr const char* kDownNote = "The frame is north-east-down: z points down, altitude = \u2212z. Both columns edit the same height.";

}  // namespace

QString formatNumber(double value, int decimals) { return fmt::fixed(value, decimals); }

MissionTableModel::MissionTableModel(ScenarioDocument* document, List list, QObject* parent)
    : QAbstractTableModel(parent), document_(document), list_(list) {
  const auto number = [](const mpc::Setting* s, const QString& header, const QString& tip) {
    return Column{Kind::Number, header, tip.isEmpty() ? QString::fromStdString(s->help) : tip, s};
  };
  const QString down = tr(kDownNote);
  if (list_ == List::Waypoints) {
    const mpc::Setting* z = setting("reference.waypoints[i][2]");
    columns_ = {
        {Kind::Index, tr("#"), tr("Waypoint number, in the order the path flies them"), nullptr},
        number(setting("reference.waypoints[i][0]"), tr("x north [m]"), QString()),
        number(setting("reference.waypoints[i][1]"), tr("y east [m]"), QString()),
        number(&altitudeSetting(*z), tr("Altitude [m]"), down),
        number(z, tr("z down [m]"), down),
        {Kind::Speed, tr("Speed to next [m/s]"),
         tr("Speed of the segment from this waypoint to the next (reference.segment_speeds); the last waypoint "
            "starts none"),
         setting("reference.speed")},
    };
  } else if (list_ == List::Fences) {
    columns_ = {
        {Kind::Index, tr("#"), tr("Fence number"), nullptr},
        {Kind::Extent, tr("Inclusion fence"),
         tr("A polygon the vehicle stays inside in constraint mode: its corners, size and centre (draw one with "
            "Draw fence)"),
         nullptr},
    };
  } else {
    const mpc::Setting* z = setting("obstacles[i].center[2]");
    columns_ = {
        {Kind::Index, tr("#"), tr("Obstacle number, as the view labels it"), nullptr},
        {Kind::Shape, tr("Shape"), QString::fromStdString(setting("obstacles[i].shape")->help), setting("obstacles[i].shape")},
        number(setting("obstacles[i].center[0]"), tr("x north [m]"), QString()),
        number(setting("obstacles[i].center[1]"), tr("y east [m]"), QString()),
        number(&altitudeSetting(*z), tr("Altitude [m]"), down + tr(" A cylinder is vertical and infinite: its height only places its label.")),
        number(z, tr("z down [m]"), down),
        number(setting("obstacles[i].radius"), tr("Radius [m]"), QString()),
        {Kind::Extent, tr("Extent"),
         tr("What the obstacle covers: a radius, a box's edges and yaw, a prism's footprint (corners, size and "
            "centre) and its altitudes; edit them in the side panel"),
         nullptr},
        number(setting("obstacles[i].penalty.K"), tr("K\u1D62"), QString()),
        {Kind::Triple, tr("Q\u1D62 (x, y, z)"), QString::fromStdString(setting("obstacles[i].penalty.Q[0]")->help),
         setting("obstacles[i].penalty.Q[0]")},
        {Kind::Triple, tr("P\u1D62 (x, y, z)"), QString::fromStdString(setting("obstacles[i].constraint.P[0]")->help),
         setting("obstacles[i].constraint.P[0]")},
        {Kind::Triple, tr("Velocity (x, y, z) [m/s]"),
         QString::fromStdString(setting("obstacles[i].velocity[0]")->help) + tr(" \"still\": it does not move."),
         setting("obstacles[i].velocity[0]")},
    };
  }
  rows_ = rowCount();
  connect(document_, &ScenarioDocument::changed, this, [this](const ChangeSet& c) {
    const ChangeSet::Kind kind = list_ == List::Waypoints ? ChangeSet::Reference
                                 : list_ == List::Fences  ? ChangeSet::Boundaries
                                                          : ChangeSet::Obstacles;
    if (c.has(kind)) documentChanged();
  });
}

int MissionTableModel::columnOf(Kind kind, const std::string& path) const {
  for (size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].kind == kind && (path.empty() || (columns_[c].setting && columns_[c].setting->path == path &&
                                                      columns_[c].setting->displayFactor > 0)))
      return static_cast<int>(c);
  return -1;
}

void MissionTableModel::documentChanged() {
  const int rows = rowCount();
  if (rows != rows_) {
    // Items came or went somewhere: the view keeps what it can of its selection (MissionTable).
    beginResetModel();
    rows_ = rows;
    endResetModel();
    return;
  }
  if (rows > 0) emit dataChanged(index(0, 0), index(rows - 1, columnCount() - 1));
}

int MissionTableModel::rowCount(const QModelIndex& parent) const {
  if (parent.isValid()) return 0;
  const mpc::Scenario& s = document_->scenario();
  if (list_ == List::Fences) return static_cast<int>(s.boundaries.size());
  return static_cast<int>(list_ == List::Waypoints ? s.reference.waypoints.size() : s.obstacles.size());
}

int MissionTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(columns_.size());
}

QString MissionTableModel::rowName(int row) const {
  if (list_ == List::Waypoints) return tr("waypoint #%1").arg(row + 1);
  if (list_ == List::Fences) return tr("fence #%1").arg(row + 1);
  const auto& o = document_->scenario().obstacles;
  if (row < 0 || row >= static_cast<int>(o.size())) return tr("obstacle #%1").arg(row + 1);
  return QStringLiteral("%1 #%2").arg(QLatin1String(mpc::toString(o[static_cast<size_t>(row)].shape))).arg(row + 1);
}

double MissionTableModel::storedValue(const Column& c, int row) const {
  const mpc::Scenario& s = document_->scenario();
  if (c.kind == Kind::Speed) return s.reference.segmentSpeed(static_cast<size_t>(row));
  return c.setting->get(s, static_cast<size_t>(row));
}

QVariant MissionTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const Column& c = column(index.column());
  const int row = index.row();
  const mpc::Scenario& s = document_->scenario();
  const bool lastWaypoint = list_ == List::Waypoints && row + 1 == static_cast<int>(s.reference.waypoints.size());
  const mpc::Obstacle* o = list_ == List::Obstacles ? &s.obstacles[static_cast<size_t>(row)] : nullptr;
  if (role == Qt::TextAlignmentRole)
    return QVariant::fromValue(c.kind == Kind::Shape || c.kind == Kind::Triple || c.kind == Kind::Extent
                                   ? Qt::AlignLeft | Qt::AlignVCenter
                                   : Qt::AlignRight | Qt::AlignVCenter);
  if (role == Qt::ToolTipRole) {
    if (c.kind == Kind::Speed && lastWaypoint) return tr("The last waypoint starts no segment: nothing to fly after it.");
    return c.tip;
  }
  if (role == Qt::ForegroundRole) {
    // What does not act on the flight reads grey: a cylinder's or prism's height (their ends are
    // their bottom and top), a box's or prism's radius, the last waypoint's speed, a still
    // obstacle's velocity.
    const bool shaped = o && (o->shape == mpc::ObstacleShape::Box || o->shape == mpc::ObstacleShape::Prism);
    const bool cylinderHeight = o && (o->shape == mpc::ObstacleShape::Cylinder || o->shape == mpc::ObstacleShape::Prism) &&
                                c.setting && c.setting->path == "obstacles[i].center[2]";
    const bool unusedRadius = shaped && c.setting && c.setting->path == "obstacles[i].radius";
    const bool still = o && c.setting && c.setting->path == "obstacles[i].velocity[0]" && !o->moves();
    if (cylinderHeight || unusedRadius || still || (c.kind == Kind::Speed && lastWaypoint))
      return QBrush(QPalette().color(QPalette::Disabled, QPalette::Text));
    return {};
  }
  if (role != Qt::DisplayRole && role != Qt::EditRole) return {};
  switch (c.kind) {
    case Kind::Index:
      return row + 1;
    case Kind::Extent:
      if (o) return obstacleExtent(*o);
      return footprintText(s.boundaries[static_cast<size_t>(row)].vertices, Eigen::Vector2d::Zero());
    case Kind::Shape:
      if (role == Qt::EditRole) return static_cast<int>(o->shape);
      return QString::fromLatin1(mpc::toString(o->shape));
    case Kind::Speed:
      if (lastWaypoint) return role == Qt::EditRole ? QVariant() : QVariant(QStringLiteral("\u2014"));
      [[fallthrough]];
    case Kind::Number: {
      const double shown = storedValue(c, row) * c.setting->displayFactor;
      if (role == Qt::EditRole) return shown;
      return formatNumber(shown, c.setting->decimals);
    }
    case Kind::Triple: {
      const mpc::Vec3 v(c.setting->get(s, static_cast<size_t>(row)), mpc::findSetting(componentPath(*c.setting, 1))->get(s, static_cast<size_t>(row)),
                        mpc::findSetting(componentPath(*c.setting, 2))->get(s, static_cast<size_t>(row)));
      if (role == Qt::DisplayRole && c.setting->path == "obstacles[i].velocity[0]" && v == mpc::Vec3::Zero())
        return tr("still");
      return triple(v, c.setting->decimals, role == Qt::EditRole);
    }
  }
  return {};
}

QVariant MissionTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || section < 0 || section >= columnCount()) return {};
  if (role == Qt::DisplayRole) return column(section).header;
  if (role == Qt::ToolTipRole) return column(section).tip;
  return {};
}

Qt::ItemFlags MissionTableModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
  const Column& c = column(index.column());
  const bool lastWaypoint = list_ == List::Waypoints && index.row() + 1 == rowCount();
  if (c.kind != Kind::Index && c.kind != Kind::Extent && !(c.kind == Kind::Speed && lastWaypoint)) f |= Qt::ItemIsEditable;
  return f;
}

bool MissionTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (role != Qt::EditRole || !index.isValid() || !(flags(index) & Qt::ItemIsEditable)) return false;
  const Column& c = column(index.column());
  const int row = index.row();
  if (c.kind == Kind::Triple) return setTriple(c, row, value.toString());
  bool ok = false;
  const double number = value.toDouble(&ok);
  if (c.kind == Kind::Shape) {
    if (!ok) return false;
    return document_->setSettings({{mpc::settingPath(*c.setting, static_cast<size_t>(row)), number}},
                                  tr("%1 of %2").arg(settingLabel(*c.setting), rowName(row)));
  }
  if (!ok || !std::isfinite(number)) {
    emit refused(tr("%1 of %2: \"%3\" is not a number; kept %4")
                     .arg(settingLabel(*c.setting), rowName(row), value.toString(), data(index, Qt::DisplayRole).toString()));
    return false;
  }
  return setNumber(c, row, number);
}

bool MissionTableModel::setNumber(const Column& c, int row, double shown) {
  const auto item = static_cast<size_t>(row);
  const double stored = shown / c.setting->displayFactor;
  if (c.kind == Kind::Speed) return document_->setSegmentSpeed(row, stored);
  if (list_ == List::Waypoints) {
    // The mouse's command: a waypoint moves as a drag moves it.
    mpc::Scenario next = document_->scenario();
    c.setting->set(next, item, stored);
    const auto& w = next.reference.waypoints;
    const mpc::Vec3& p = w[item];
    const bool tooShort = (item > 0 && (p - w[item - 1]).norm() < ScenarioDocument::kMinSegment) ||
                          (item + 1 < w.size() && (w[item + 1] - p).norm() < ScenarioDocument::kMinSegment);
    if (tooShort) {
      emit refused(tr("%1 of %2: a segment would be shorter than %3 m; kept %4 m")
                       .arg(settingLabel(*c.setting), rowName(row))
                       .arg(ScenarioDocument::kMinSegment)
                       .arg(formatNumber(storedValue(c, row) * c.setting->displayFactor, c.setting->decimals)));
      return false;
    }
    return document_->moveWaypoint(row, p);
  }
  // The side panel's command, named as the side panel names it.
  return document_->setSettings({{mpc::settingPath(*c.setting, item), stored}},
                                tr("%1 of %2").arg(settingLabel(*c.setting), rowName(row)));
}

bool MissionTableModel::setTriple(const Column& c, int row, const QString& text) {
  static const QRegularExpression separators(QStringLiteral("[,;\\s]+"));
  const QStringList parts = text.trimmed().split(separators, Qt::SkipEmptyParts);
  std::vector<std::pair<std::string, double>> values;
  for (int k = 0; k < parts.size() && parts.size() == 3; ++k) {
    bool ok = false;
    const double v = parts[k].toDouble(&ok);
    if (!ok || !std::isfinite(v)) break;
    values.emplace_back(mpc::settingPath(*mpc::findSetting(componentPath(*c.setting, k)), static_cast<size_t>(row)), v);
  }
  if (values.size() != 3) {
    emit refused(tr("%1 of %2: needs three numbers x, y, z (got \"%3\"); kept %4")
                     .arg(vectorLabel(*c.setting), rowName(row), text, data(index(row, columnOf(Kind::Triple, c.setting->path)), Qt::EditRole).toString()));
    return false;
  }
  return document_->setSettings(values, tr("%1 of %2").arg(vectorLabel(*c.setting), rowName(row)));
}

}  // namespace mpcui
