#pragma once
// The campaign-file key reference: every key a campaign file accepts, with its type, unit,
// default, valid values, whether a grid or a dispersion may vary it, and one line of meaning.
// The engine documents its own sections (generic_key_docs); each kind documents its sections
// (MissionKind::key_docs), its numeric keys taken from its key table so units, defaults and
// ranges are the parser's own. `perilune keys` prints it and docs/reference/campaign-keys.md is
// that output; a test probes the parser section by section (an unknown key makes it list the
// keys it accepts) and holds the list to this reference.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_parser.hpp"

namespace perilune::campaigns {

struct KeyDoc {
  std::string key;      // dotted ("orbit.a_km"); a <placeholder> names a family ("grid.<key>")
  std::string type;     // number, integer, string, boolean, table, array, or a choice of shapes
  std::string unit;     // "" when the value has none
  std::string default_text;  // "" when there is none (required, or absent means "off")
  std::string valid;    // a range, the names accepted, or the shape of the value
  bool varies = false;  // a numeric key: a [grid] axis or a [dispersion] may vary it
  std::string meaning;
};

// The numeric keys of a kind's table as KeyDocs (unit, default, range from the table);
// meanings maps each dotted name to its line (the horizon, campaign.max_days, has the engine's
// unless given). std::logic_error when a key has no meaning
// (the reference must cover the whole table) or a meaning names no key.
std::vector<KeyDoc> numeric_key_docs(const std::vector<NumericKey>& keys, const std::map<std::string, std::string>& meanings);

// "a, b, c": the names a choice key accepts, from the parser's own table.
template <class E>
std::string choice_list(const Choices<E>& options) {
  std::string s;
  for (const auto& o : options) s += (s.empty() ? "" : ", ") + o.first;
  return s;
}

// The engine's sections: [campaign] (name, kind, seed), [output] (trajectory), [grid],
// [dispersion], [statistics], [events], [rare_event].
std::vector<KeyDoc> generic_key_docs();

// The sections a list of docs covers, in first-appearance order ("orbit", "control.weights").
std::vector<std::string> sections_of(const std::vector<KeyDoc>& docs);

// The reference as text (one block per key) or as the Markdown of docs/reference/campaign-keys.md.
// kinds: (kind name, its docs) in the order to print; the engine's sections come first.
void print_key_reference(const std::vector<std::pair<std::string, std::vector<KeyDoc>>>& kinds, bool markdown, std::ostream& out);

}  // namespace perilune::campaigns
