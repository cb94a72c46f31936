#pragma once
// The one name table of a choice: each value of an enum with its word in the scenario file, in
// the file's order. That order is also the index a choice has in the settings table
// (core/io/settings.hpp: the panel's combo box, `--sweep`), and `noun` is what the loader calls
// the choice in its messages ("unknown avoidance mode ..."). toString(), the loader, the writer,
// the settings table and mpc-sim's options all read the enum's one table.
#include <array>
#include <cstddef>
#include <string_view>

namespace mpc {

template <class Enum>
struct Named {
  Enum value;
  const char* name;
};

template <class Enum, std::size_t N>
struct ChoiceNames {
  const char* noun;
  std::array<Named<Enum>, N> entries;

  static constexpr std::size_t size() { return N; }
  // Place of `value` in the table (0 for a value it lacks, which an exhaustive table never has).
  constexpr std::size_t index(Enum value) const {
    for (std::size_t k = 0; k < N; ++k)
      if (entries[k].value == value) return k;
    return 0;
  }
  constexpr const char* name(Enum value) const { return entries[index(value)].name; }
  // False when `text` names no value.
  constexpr bool parse(std::string_view text, Enum* value) const {
    for (const Named<Enum>& e : entries) {
      if (text == e.name) {
        *value = e.value;
        return true;
      }
    }
    return false;
  }
};

}  // namespace mpc
