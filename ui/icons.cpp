#include "icons.hpp"

#include <functional>

#include <QPainter>
#include <QPainterPath>
#include <QPixmap>
#include <QRadialGradient>

namespace mpcui::icons {

namespace {

QIcon draw(const std::function<void(QPainter&)>& paint) {
  QIcon icon;
  for (int size : {16, 24, 32, 48}) {
    QPixmap pm(size, size);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    p.scale(size / 24.0, size / 24.0);  // draw on a 24 x 24 canvas
    paint(p);
    icon.addPixmap(pm);
  }
  return icon;
}

const QColor kInk(70, 75, 85);
const QColor kOrange(255, 158, 26);
const QColor kBlue(64, 140, 255);
const QColor kGreen(64, 217, 90);

}  // namespace

QIcon selectTool() {
  return draw([](QPainter& p) {
    QPainterPath arrow;
    arrow.moveTo(5, 3);
    arrow.lineTo(5, 19);
    arrow.lineTo(9.5, 15);
    arrow.lineTo(12.5, 21);
    arrow.lineTo(15, 20);
    arrow.lineTo(12, 14);
    arrow.lineTo(18, 14);
    arrow.closeSubpath();
    p.setPen(QPen(kInk, 1.2));
    p.setBrush(Qt::white);
    p.drawPath(arrow);
  });
}

QIcon pathTool() {
  return draw([](QPainter& p) {
    const QPointF pts[] = {{3, 19}, {9, 8}, {15, 15}, {21, 4}};
    p.setPen(QPen(kOrange, 2.2));
    p.drawPolyline(pts, 4);
    p.setPen(QPen(kInk, 1));
    p.setBrush(QColor(255, 218, 150));
    for (const auto& q : pts) p.drawEllipse(q, 2.4, 2.4);
  });
}

QIcon sphereTool() {
  return draw([](QPainter& p) {
    QRadialGradient g(QPointF(9, 9), 11);
    g.setColorAt(0, QColor(170, 205, 255));
    g.setColorAt(1, kBlue);
    p.setPen(QPen(kInk, 1));
    p.setBrush(g);
    p.drawEllipse(QPointF(12, 12), 8.5, 8.5);
  });
}

QIcon cylinderTool() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 1));
    p.setBrush(kGreen);
    p.drawRect(QRectF(6, 5, 12, 15));
    p.setBrush(QColor(160, 240, 175));
    p.drawEllipse(QRectF(6, 2.5, 12, 5));
    p.setBrush(Qt::NoBrush);
    p.drawArc(QRectF(6, 17.5, 12, 5), 180 * 16, 180 * 16);
  });
}

QIcon boxTool() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 1));
    p.setBrush(QColor(150, 120, 230));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{4, 8}, {14, 8}, {14, 21}, {4, 21}}});
    p.setBrush(QColor(200, 185, 245));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{4, 8}, {10, 3}, {20, 3}, {14, 8}}});
    p.setBrush(QColor(115, 90, 200));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{14, 8}, {20, 3}, {20, 16}, {14, 21}}});
  });
}

QIcon prismTool() {
  return draw([](QPainter& p) {
    const QPointF pts[] = {{3, 20}, {3, 9}, {11, 9}, {11, 4}, {21, 4}, {21, 20}};
    p.setPen(QPen(kInk, 1));
    p.setBrush(QColor(200, 185, 245));
    p.drawPolygon(pts, 6);
    p.setBrush(QColor(255, 218, 150));
    for (const auto& q : pts) p.drawEllipse(q, 2.0, 2.0);
  });
}

QIcon fenceTool() {
  return draw([](QPainter& p) {
    const QPointF pts[] = {{3, 6}, {14, 3}, {21, 12}, {12, 21}, {4, 16}};
    p.setPen(QPen(kGreen.darker(120), 2, Qt::DashLine));
    p.setBrush(QColor(64, 217, 90, 60));
    p.drawPolygon(pts, 5);
  });
}

QIcon fitView() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 2));
    for (int k = 0; k < 4; ++k) {
      p.save();
      p.translate(12, 12);
      p.rotate(90 * k);
      p.drawPolyline(QVector<QPointF>{{-9, -4}, {-9, -9}, {-4, -9}});
      p.restore();
    }
    p.setBrush(kBlue);
    p.setPen(Qt::NoPen);
    p.drawEllipse(QPointF(12, 12), 4, 4);
  });
}

QIcon topView() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 1.2));
    p.setBrush(QColor(220, 225, 235));
    p.drawRect(QRectF(4, 4, 16, 16));
    p.setPen(QPen(kOrange, 2));
    p.drawLine(QPointF(6, 6), QPointF(18, 18));
    p.setPen(QPen(kInk, 1.2));
    p.setBrush(kBlue);
    p.drawEllipse(QPointF(10, 10), 2.5, 2.5);
  });
}

QIcon sideView() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 1.5));
    p.drawLine(QPointF(2, 20), QPointF(22, 20));
    p.setPen(QPen(kOrange, 2));
    p.drawLine(QPointF(3, 12), QPointF(21, 12));
    p.setPen(QPen(kInk, 1.2));
    p.setBrush(kBlue);
    p.drawEllipse(QPointF(9, 12), 3.5, 3.5);
    p.setBrush(kGreen);
    p.drawRect(QRectF(15, 4, 4, 16));
  });
}

QIcon isoView() {
  return draw([](QPainter& p) {
    p.setPen(QPen(kInk, 1.2));
    p.setBrush(QColor(220, 225, 235));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{12, 3}, {21, 8}, {12, 13}, {3, 8}}});
    p.setBrush(QColor(180, 188, 200));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{3, 8}, {12, 13}, {12, 22}, {3, 17}}});
    p.setBrush(QColor(150, 158, 170));
    p.drawPolygon(QPolygonF{QVector<QPointF>{{21, 8}, {12, 13}, {12, 22}, {21, 17}}});
  });
}

}  // namespace mpcui::icons
