// The key reference (campaigns/key_reference.hpp) against the parser itself: for every kind and
// every section the reference lists, a campaign with an unknown key in that section makes the
// parser refuse it and list the keys it accepts there ("valid keys: ..."); that list must be
// exactly the reference's keys of the section (a <placeholder> leaf matches a family such as
// function.u1 ... u<n>). The top-level sections likewise ("valid sections: ..."). So a key the
// parser accepts and the reference omits, or a documented key the parser refuses, fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "campaigns/key_reference.hpp"
#include "campaigns/mission_kind.hpp"
#include "kinds/registry.hpp"

namespace {

using perilune::campaigns::KeyDoc;

std::vector<KeyDoc> docs_of(const std::string& kind) {
  std::vector<KeyDoc> docs = perilune::campaigns::generic_key_docs();
  const std::vector<KeyDoc> own = perilune::kinds::registry().make(kind)->key_docs();
  docs.insert(docs.end(), own.begin(), own.end());
  return docs;
}

// The names directly under `section` ("" for the top level): leaves and sub-tables.
std::set<std::string> children(const std::vector<KeyDoc>& docs, const std::string& section) {
  std::set<std::string> out;
  const std::string prefix = section.empty() ? "" : section + ".";
  for (const KeyDoc& d : docs) {
    if (d.key.rfind(prefix, 0) != 0) continue;
    const std::string rest = d.key.substr(prefix.size());
    out.insert(rest.substr(0, rest.find('.')));
  }
  return out;
}

bool has_family(const std::set<std::string>& names) {
  return std::any_of(names.begin(), names.end(), [](const std::string& n) { return n.find('<') != std::string::npos; });
}

// The parser's list of accepted names, from its refusal of `unknown` in the probe.
std::set<std::string> accepted(const std::string& text, const std::string& where) {
  try {
    perilune::kinds::parse_campaign(text, "probe.toml");
  } catch (const perilune::campaigns::CampaignError& e) {
    const std::string msg = e.what();
    for (const char* marker : {"valid keys: ", "valid sections: "}) {
      const std::size_t at = msg.rfind(marker);
      if (at == std::string::npos) continue;
      std::set<std::string> out;
      std::string list = msg.substr(at + std::string(marker).size());
      std::size_t pos = 0;
      while (pos <= list.size()) {
        const std::size_t comma = list.find(", ", pos);
        out.insert(list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
        if (comma == std::string::npos) break;
        pos = comma + 2;
      }
      return out;
    }
    ADD_FAILURE() << where << ": refused without a list of valid names: " << msg;
    return {};
  }
  ADD_FAILURE() << where << ": the parser accepted an unknown key";
  return {};
}

// Documented names against accepted ones; a documented "u<i>" matches every accepted "u<digits>".
void expect_same(const std::set<std::string>& documented, const std::set<std::string>& parsed, const std::string& where) {
  std::set<std::string> unmatched = parsed;
  for (const std::string& d : documented) {
    if (d.find('<') == std::string::npos) {
      EXPECT_TRUE(parsed.count(d)) << where << ": documented key '" << d << "' is not accepted by the parser";
      unmatched.erase(d);
      continue;
    }
    // The family "u<i>": the prefix, then digits only.
    const std::string prefix = d.substr(0, d.find('<'));
    for (const std::string& p : parsed)
      if (p.size() > prefix.size() && p.rfind(prefix, 0) == 0 &&
          std::all_of(p.begin() + static_cast<std::ptrdiff_t>(prefix.size()), p.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; }))
        unmatched.erase(p);
  }
  for (const std::string& p : unmatched) ADD_FAILURE() << where << ": the parser accepts '" << p << "', which the key reference omits";
}

TEST(KeyReference, EverySectionOfEveryKindMatchesTheParser) {
  for (const std::string& kind : perilune::kinds::registry().names()) {
    const std::vector<KeyDoc> docs = docs_of(kind);
    const std::string head = "[campaign]\nkind = \"" + kind + "\"\n";
    expect_same(children(docs, ""), accepted(head + "[zzz_unknown]\n", kind + " top level"), kind + " top level");
    int probed = 0;
    for (const std::string& section : perilune::campaigns::sections_of(docs)) {
      const std::set<std::string> documented = children(docs, section);
      // [grid], [dispersion] and [events] take any numeric key or name: no list to compare.
      if (has_family(documented) && (section == "grid" || section == "dispersion" || section == "events")) continue;
      bool array_of_tables = false;
      for (const KeyDoc& d : docs) array_of_tables |= d.key == section && d.type == "array of tables";
      const std::string probe = section == "campaign" ? head + "zzz_unknown = 1\n"
                                                      : head + (array_of_tables ? "[[" + section + "]]\n" : "[" + section + "]\n") +
                                                            "zzz_unknown = 1\n";
      expect_same(documented, accepted(probe, kind + " [" + section + "]"), kind + " [" + section + "]");
      ++probed;
    }
    EXPECT_GT(probed, 3) << kind;
  }
}

TEST(KeyReference, EveryNumericKeyIsDocumentedWithItsTableRange) {
  for (const std::string& kind : perilune::kinds::registry().names()) {
    const auto k = perilune::kinds::registry().make(kind);
    const std::vector<KeyDoc> docs = k->key_docs();
    for (const perilune::campaigns::NumericKey& key : k->keys()) {
      auto it = std::find_if(docs.begin(), docs.end(), [&](const KeyDoc& d) {
        return d.key == key.name || (d.key.find('<') != std::string::npos && key.name.rfind(d.key.substr(0, d.key.find('<')), 0) == 0);
      });
      ASSERT_NE(it, docs.end()) << kind << ": " << key.name;
      EXPECT_TRUE(it->varies) << key.name;
      EXPECT_FALSE(it->meaning.empty()) << key.name;
      if (it->key == key.name) {
        EXPECT_EQ(it->valid, key.range.describe()) << key.name;
      }
    }
  }
}

TEST(KeyReference, AMeaningForAKeyNotInTheTableIsRefused) {
  const std::vector<perilune::campaigns::NumericKey> keys = {{"orbit.a_km", "km", 1788.0}};
  EXPECT_THROW(perilune::campaigns::numeric_key_docs(keys, {}), std::logic_error);
  EXPECT_THROW(perilune::campaigns::numeric_key_docs(keys, {{"orbit.a_km", "a"}, {"orbit.b_km", "b"}}), std::logic_error);
  EXPECT_EQ(perilune::campaigns::numeric_key_docs(keys, {{"orbit.a_km", "a"}}).front().unit, "km");
}

}  // namespace
