#pragma once
// Help > About: the program's version (CMake's project version) and where its manual is.
#include <QString>

class QWidget;

namespace mpcui {

QString aboutText();
void showAbout(QWidget* parent);

}  // namespace mpcui
