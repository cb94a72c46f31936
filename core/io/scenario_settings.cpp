// The scenario file's members that are settings, visited from the settings table: each object's
// settings in the table's order (scenario_format.hpp, settingsOf).
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/scenario_format.hpp"

namespace mpc {
namespace scenario_format {
namespace {

// One member of an object in the file: a setting, or a vector's components in order.
struct Member {
  std::string name;
  std::vector<const Setting*> parts;
  bool vector = false;
  std::vector<const char*> names;  // a choice's, for the visitor
};

// "position_mpc.Q[3]" -> object "position_mpc", member "Q", a component. False for a list item
// itself ("reference.waypoints[i][0]": the list is the layout's).
bool split(std::string path, std::string* object, std::string* member, bool* component) {
  *component = false;
  if (!path.empty() && path.back() == ']') {
    const std::size_t open = path.rfind('[');
    const std::string digits = path.substr(open + 1, path.size() - open - 2);
    if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos) {
      path.resize(open);
      *component = true;
    }
  }
  const std::size_t dot = path.rfind('.');
  *object = dot == std::string::npos ? "" : path.substr(0, dot);
  *member = dot == std::string::npos ? path : path.substr(dot + 1);
  return member->find('[') == std::string::npos;
}

const std::map<std::string, std::vector<Member>>& membersByObject() {
  static const std::map<std::string, std::vector<Member>> table = [] {
    std::map<std::string, std::vector<Member>> m;
    for (const Setting& s : settings()) {
      std::string object, name;
      bool component = false;
      if (!split(s.path, &object, &name, &component)) continue;
      std::vector<Member>& members = m[object];
      if (component && !members.empty() && members.back().vector && members.back().name == name) {
        members.back().parts.push_back(&s);
        continue;
      }
      Member member{name, {&s}, component, {}};
      for (const std::string& c : s.choices) member.names.push_back(c.c_str());
      members.push_back(std::move(member));
    }
    for (auto& [object, members] : m) {
      for (std::size_t k = 0; k < members.size(); ++k) {
        const std::string before = members[k].parts.front()->fileBefore;
        if (before.empty()) continue;
        const auto to = std::find_if(members.begin(), members.end(), [&](const Member& o) { return o.name == before; });
        if (to == members.end()) throw std::logic_error(members[k].parts.front()->path + ": no member " + before);
        if (to - members.begin() > static_cast<std::ptrdiff_t>(k)) throw std::logic_error(before + ": fileBefore names a member earlier in the table");
        Member moved = std::move(members[k]);
        members.erase(members.begin() + static_cast<std::ptrdiff_t>(k));
        members.insert(to, std::move(moved));
      }
    }
    return m;
  }();
  return table;
}

void visitMember(Visitor& v, Scenario& s, std::size_t item, const Member& m) {
  const Setting& first = *m.parts.front();
  if (first.inItem && !first.inItem(s, item)) return;
  const Key key(m.name.c_str());
  if (first.kind == SettingKind::Choice) {
    int index = static_cast<int>(first.get(s, item));
    if (v.choice(key, index, m.names, first.noun.c_str())) (first.load ? first.load : first.set)(s, item, index);
    return;
  }
  if (m.vector) {
    std::vector<double> values;
    for (const Setting* part : m.parts) values.push_back(part->get(s, item));
    v.numbers(key, values.data(), static_cast<int>(values.size()));
    for (std::size_t k = 0; k < values.size(); ++k) m.parts[k]->set(s, item, values[k]);
    return;
  }
  double value = first.get(s, item);
  if (first.optional && !v.present(key, std::isfinite(value))) return;
  if (std::isnan(first.autoValue)) {
    v.number(key, value);
  } else {
    v.autoNumber(key, value, first.autoValue);
  }
  first.set(s, item, value);
}

}  // namespace

void settingsOf(Visitor& v, Scenario& s, std::size_t item, const std::string& object, const After& after) {
  const auto& all = membersByObject();
  const auto it = all.find(object);
  if (it == all.end()) throw std::logic_error("scenario object \"" + object + "\" has no settings");
  std::size_t hooksRun = 0;
  for (const Member& m : it->second) {
    visitMember(v, s, item, m);
    for (const auto& [name, part] : after) {
      if (m.name != name) continue;
      part();
      ++hooksRun;
    }
  }
  if (hooksRun != after.size()) throw std::logic_error("a part of \"" + object + "\" follows no member of it");
}

}  // namespace scenario_format
}  // namespace mpc
