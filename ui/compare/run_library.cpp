#include "run_library.hpp"

#include <algorithm>

namespace mpcui {

namespace {
// Mid-bright hues that read on the dark 3D background and on the plots' white. The first ones
// avoid the live run's colours: red, green and blue (the plots' x, y, z), orange (the path), cyan
// (the trail), magenta (the plan).
const QColor kPalette[] = {QColor(0xa0, 0x5c, 0xff), QColor(0x00, 0x96, 0x88), QColor(0xff, 0x6f, 0x9c),
                           QColor(0x8d, 0x9a, 0x00), QColor(0xb5, 0x65, 0x1d), QColor(0xd4, 0xa8, 0x00),
                           QColor(0x79, 0x86, 0xcb), QColor(0x9e, 0x9e, 0x9e), QColor(0xe6, 0x19, 0x4b),
                           QColor(0x3c, 0xb4, 0x4b), QColor(0x4a, 0x7d, 0xff), QColor(0x6d, 0x4c, 0x41)};
static_assert(sizeof(kPalette) / sizeof(kPalette[0]) >= RunLibrary::kMaxRuns, "a colour per kept run");
}  // namespace

RunLibrary::RunLibrary(QObject* parent) : QObject(parent) {}

QColor RunLibrary::freeColour() const {
  for (const QColor& c : kPalette)
    if (std::none_of(runs_.begin(), runs_.end(), [&](const KeptRun& r) { return r.colour == c; })) return c;
  return kPalette[0];
}

int RunLibrary::add(mpc::FinishedRun run, const QString& label) {
  if (static_cast<int>(runs_.size()) >= kMaxRuns) runs_.erase(runs_.begin());
  KeptRun kept;
  kept.id = nextId_++;
  kept.label = label;
  kept.colour = freeColour();
  kept.run = std::move(run);
  runs_.push_back(std::move(kept));
  emit changed();
  return runs_.back().id;
}

void RunLibrary::remove(int id) {
  const auto it = std::find_if(runs_.begin(), runs_.end(), [id](const KeptRun& r) { return r.id == id; });
  if (it == runs_.end()) return;
  runs_.erase(it);
  emit changed();
}

void RunLibrary::clear() {
  if (runs_.empty()) return;
  runs_.clear();
  emit changed();
}

void RunLibrary::setVisible(int id, bool visible) {
  for (KeptRun& r : runs_)
    if (r.id == id && r.visible != visible) {
      r.visible = visible;
      emit changed();
    }
}

void RunLibrary::rename(int id, const QString& label) {
  const QString trimmed = label.trimmed();
  for (KeptRun& r : runs_)
    if (r.id == id && !trimmed.isEmpty() && r.label != trimmed) {
      r.label = trimmed;
      emit changed();
    }
}

const KeptRun* RunLibrary::find(int id) const {
  for (const KeptRun& r : runs_)
    if (r.id == id) return &r;
  return nullptr;
}

}  // namespace mpcui
