#pragma once
// A kind's numeric keys as one table of (dotted name, unit, member of its typed inputs
// struct), from which the NumericKey list (defaults from a default-constructed struct), the
// typed view of a Scenario and key lookups are derived (each key's valid range with it): the same three functions every kind
// needs, written once.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"

namespace perilune::campaigns {

template <class Inputs>
struct KeyField {
  const char* name;
  const char* unit;
  double Inputs::*field;
  ValidRange range = ValidRange::any();  // checked by the parser for every base and grid value
};

template <class Inputs, std::size_t N>
std::vector<NumericKey> numeric_keys_of(const KeyField<Inputs> (&fields)[N]) {
  std::vector<NumericKey> keys;
  const Inputs defaults{};
  for (const KeyField<Inputs>& f : fields) keys.push_back({f.name, f.unit, defaults.*(f.field), f.range});
  return keys;
}

template <class Inputs, std::size_t N>
Inputs inputs_of(const KeyField<Inputs> (&fields)[N], const Scenario& s) {
  Inputs in{};
  for (std::size_t k = 0; k < N; ++k) in.*(fields[k].field) = s[k];
  return in;
}

template <class Inputs, std::size_t N>
std::size_t key_index_of(const KeyField<Inputs> (&fields)[N], const std::string& dotted) {
  for (std::size_t k = 0; k < N; ++k)
    if (dotted == fields[k].name) return k;
  throw std::out_of_range("no key " + dotted + " in this kind's table");
}

}  // namespace perilune::campaigns
