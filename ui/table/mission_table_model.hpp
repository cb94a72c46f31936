#pragma once
// The mission table's rows over the ScenarioDocument: one model per list (the reference's
// waypoints, the obstacles), one row per item, one column per value an operator sets. It reads
// the document on every change (mouse drags, undo, redo, file open) and writes through the same
// document commands as the mouse and the side panel: moveWaypoint and setSegmentSpeed for a
// waypoint, setSettings (named like the side panel's edits, "Radius of sphere #1") for an
// obstacle, each accepted edit one undo step; a refused one leaves the scenario as it was.
//
// Heights: the frame is north-east-down, so both "altitude" (= -z, what an operator reads as
// height) and "z (down)" (what the file holds) are columns, side by side, editing the same value.
#include <QAbstractTableModel>
#include <QString>

#include <vector>

#include "core/io/settings.hpp"

namespace mpcui {

class ScenarioDocument;

class MissionTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  // Fences: the inclusion fences (boundaries), read-only rows (drawn with Draw fence).
  enum class List { Waypoints, Obstacles, Fences };
  // What a column shows. Number: one setting; Triple: a vector setting's three components as
  // "x, y, z" in one cell; Shape: a choice; Speed: the segment leaving the waypoint; Extent: an
  // obstacle's size (or a fence's footprint) in words, read-only (world_text.hpp).
  enum class Kind { Index, Number, Triple, Shape, Speed, Extent };
  struct Column {
    Kind kind = Kind::Number;
    QString header;  // with the unit, e.g. "Radius [m]"
    QString tip;
    // Number and Speed: the setting whose label, range and decimals the cell follows (altitude:
    // the z setting shown with the opposite sign, altitudeSetting); Triple: its x component.
    const mpc::Setting* setting = nullptr;
  };

  MissionTableModel(ScenarioDocument* document, List list, QObject* parent = nullptr);

  List list() const { return list_; }
  const Column& column(int section) const { return columns_[static_cast<size_t>(section)]; }
  int columnOf(Kind kind, const std::string& path = std::string()) const;

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  // EditRole values: a Number or Speed cell takes the shown value (altitude, not z) as a double,
  // a Triple "x, y, z" text, a Shape the choice's index. false when refused (refused() says why).
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;

  // "sphere #2", "waypoint #3": what undo steps and messages call a row.
  QString rowName(int row) const;

 signals:
  // An edit refused before it reached the document (not a number, a segment too short), naming
  // the field; the document's own refusals go out as ScenarioDocument::editRefused.
  void refused(const QString& message);

 private:
  void documentChanged();
  double storedValue(const Column& c, int row) const;
  bool setNumber(const Column& c, int row, double shown);
  bool setTriple(const Column& c, int row, const QString& text);

  ScenarioDocument* document_;
  List list_;
  std::vector<Column> columns_;
  int rows_ = 0;
};

// "0.50" at the setting's decimals, never "-0.00".
QString formatNumber(double value, int decimals);

}  // namespace mpcui
