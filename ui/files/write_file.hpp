#pragma once
// The planner's exports of bytes it makes itself (PNG, SVG) through the core's one write path
// (core/io/output_file.hpp): written beside the file, synced, renamed over it only when all went
// well; a failure keeps the old file and says why ("No space left on device").
#include <QByteArray>
#include <QImage>
#include <QString>

namespace mpcui {

// False with the cause ("cannot write "PATH": ...") in *error.
bool writeFileSafely(const QString& path, const QByteArray& bytes, QString* error);
// The image encoded as PNG in memory first, so that a failed encoding writes nothing.
bool writePng(const QImage& image, const QString& path, QString* error);

}  // namespace mpcui
