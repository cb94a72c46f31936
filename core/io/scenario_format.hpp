#pragma once
// Internal to the scenario file code (scenario_io.cpp, scenario_layout*.cpp): the format's layout,
// written once as describe* functions over a Visitor, and the visitor interface that gives the
// layout a meaning (read, check or write). Not part of the core's API.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/json_messages.hpp"
#include "core/io/scenario.hpp"
#include "core/io/settings.hpp"

namespace mpc {
namespace scenario_format {

// Keep a run's memory and one solve's size bounded whatever sample time an operator types.
constexpr double kMaxRunSamples = 1e6;
constexpr double kMaxHorizonSamples = 1000;

const auto formatNumber = formatShortest;

// One step of a field path: an object member, an item of a list (a template's "[i]") or an
// element of a fixed-size vector of numbers.
struct Key {
  Key(const char* memberName) : name(memberName) {}
  Key(std::size_t elementIndex) : index(elementIndex) {}
  static Key item(std::size_t itemIndex) {
    Key k(itemIndex);
    k.isItem = true;
    return k;
  }
  const char* name = nullptr;
  std::size_t index = 0;
  bool isItem = false;
};

inline void appendToPath(std::string& path, const Key& key) {
  if (key.name == nullptr) {
    appendIndex(path, key.index);
  } else {
    appendMember(path, key.name);
  }
}

// The description's template path: list items as "[i]".
inline void appendToTemplate(std::string& path, const Key& key) {
  if (key.isItem) {
    path += "[i]";
  } else {
    appendToPath(path, key);
  }
}

// The format's layout is written once, by describeScenario(); a visitor gives that layout a
// meaning: read a file, check an in-memory scenario, or write a file. The legal range of each
// number is the settings description's (settings.hpp). Members are visited in the order they are
// written, which is also the order they are read (whatever their order in the file) so that a
// rule can rely on the fields visited before it.
class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void header() = 0;
  virtual void object(Key key, const std::function<void()>& members) = 0;
  // `resize` is called before the elements are visited when a file dictates the length.
  virtual void array(Key key, std::size_t size, const std::function<void(std::size_t)>& resize,
                     const std::function<void(std::size_t)>& element) = 0;
  virtual void number(Key key, double& value) = 0;
  // A fixed-length array of numbers.
  virtual void numbers(Key key, double* values, int count) = 0;
  // A setting's number, or the word "auto" in the file, held as `autoValue` in memory.
  virtual void autoNumber(Key key, double& value, double autoValue) = 0;
  // Returns true when it assigned `index` from a file.
  virtual bool choice(Key key, int& index, const std::vector<const char*>& names, const char* noun) = 0;
  // A rule beyond the range of one number; `problem` explains it at `key`.
  virtual void require(bool holds, Key key, const std::string& problem) = 0;
  // Mission data (geo origin, holds, segment speeds, boundaries): numbers that are no setting of
  // the description (not swept, not in the panel), each with its own legal range.
  virtual void dataNumber(Key key, double& value, const LegalRange& range) = 0;
  virtual void dataNumbers(Key key, double* values, int count, const LegalRange& range) = 0;
  // Whether an optional member is there: in the file when reading, in memory otherwise
  // (`inMemory`). An absent optional member is neither read nor written.
  virtual bool present(Key key, bool inMemory) = 0;
};

template <int N>
void numbers(Visitor& v, Key key, Eigen::Matrix<double, N, 1>& value) {
  v.numbers(key, value.data(), N);
}

template <class T, class VisitElement>
void list(Visitor& v, Key key, std::vector<T>& items, VisitElement visitElement) {
  v.array(
      key, items.size(), [&items](std::size_t size) { items.resize(size); },
      [&](std::size_t i) { visitElement(Key::item(i), i, items[i]); });
}

// Hand-written parts of the layout (rules, lists, objects without settings), each run right after
// the turn of the named member of the object (visited or not).
using After = std::vector<std::pair<const char*, std::function<void()>>>;
// Visits every setting of the table (settings.hpp) that is a member of the object at template path
// `object` ("" for the top level, "position_mpc", "obstacles[i]" with its item `item`), in the
// table's order, which is the file's: numbers, vectors of numbers, choices (by the enum's name
// table), "auto" and absent optional members as the record says. Sub-objects and lists are the
// layout's own (describeScenario). A name in `after` that is no member is a programming error.
void settingsOf(Visitor& v, Scenario& s, std::size_t item, const std::string& object, const After& after = {});

// The whole layout, in file order.
void describeScenario(Visitor& v, Scenario& s);
// Parts kept in scenario_layout_world.cpp: the mission additions and the uncertain world.
void describeMissionTiming(Visitor& v, ReferenceSpec& r);
void describeGeoOrigin(Visitor& v, std::optional<GeoPoint>& origin);
void describeBoundaries(Visitor& v, std::vector<Boundary>& boundaries);
// A prism's vertices; the rule that a cylinder's or prism's top is above its bottom.
void describePrismVertices(Visitor& v, Obstacle& o);
void describeEnds(Visitor& v, const Obstacle& o);
// The uncertain world (environment.hpp); every key absent is the ideal world.
void describeUncertainty(Visitor& v, Scenario& s);

}  // namespace scenario_format
}  // namespace mpc
