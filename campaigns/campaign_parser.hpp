#pragma once
// The campaign-file reader's helpers, shared by the generic sections and by each mission
// kind's sections, so every error has the same shape: "FILE:LINE: key 'a.b': what is wrong;
// what would be valid" (CampaignError).
#include <toml++/toml.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"

namespace perilune::campaigns {

class CampaignParser {
 public:
  CampaignParser(std::string file, const std::vector<NumericKey>& keys) : file_(std::move(file)), keys_(keys) {}
  // For messages before the kind (and so its keys) is known: no numeric keys to read.
  explicit CampaignParser(std::string file) : CampaignParser(std::move(file), no_keys()) {}

  [[noreturn]] void fail(const toml::source_region& loc, const std::string& key, const std::string& msg) const;
  // Fails at the place `key` was read (or without a line when it was not).
  [[noreturn]] void fail_at(const std::string& key, const std::string& msg) const { fail_at(key, key, msg); }
  // The same at the place `where_key` was read, naming `shown_key` (e.g. "grid.orbit.i_deg").
  [[noreturn]] void fail_at(const std::string& where_key, const std::string& shown_key, const std::string& msg) const;
  void require(bool ok, const std::string& key, const std::string& msg) const {
    if (!ok) fail_at(key, msg);
  }

  void check_keys(const toml::table& t, const std::string& section, const std::set<std::string>& allowed) const;
  double number(const toml::node& n, const std::string& key) const;
  std::string string(const toml::node& n, const std::string& key, const std::set<std::string>& valid = {}) const;
  bool boolean(const toml::node& n, const std::string& key) const;
  // A string key whose values each name an enumerator: the enumerator (an error lists the valid
  // names, as string() does).
  template <class E>
  E choice(const toml::node& n, const std::string& key, const std::vector<std::pair<std::string, E>>& options) const {
    std::set<std::string> names;
    for (const auto& o : options) names.insert(o.first);
    const std::string s = string(n, key, names);
    for (const auto& o : options)
      if (o.first == s) return o.second;
    return options.front().second;  // not reached: string() refused any other value
  }
  const toml::table& table(const toml::node& n, const std::string& key) const;
  // A non-negative integer in [lo, hi].
  long long integer(const toml::node& n, const std::string& key, long long lo, long long hi) const;

  // Reads t[leaf] into the scenario value of the key `section.name` (name defaults to leaf;
  // nested tables such as start_tolerance pass "start_tolerance.a_km").
  void read_numeric(const toml::table& t, const std::string& section, const std::string& leaf, Scenario& s,
                    const std::string& name = "");
  // Every leaf of `leaves` present in t, read as above.
  void read_numerics(const toml::table& t, const std::string& section, const std::vector<std::string>& leaves, Scenario& s);
  bool was_read(const std::string& key) const { return where_.count(key) != 0; }
  void note(const std::string& key, const toml::source_region& r) { where_[key] = r; }
  const std::string& file() const { return file_; }

 private:
  static const std::vector<NumericKey>& no_keys() {
    static const std::vector<NumericKey> none;
    return none;
  }
  std::string file_;
  const std::vector<NumericKey>& keys_;  // the kind's table: lives as long as the kind
  std::map<std::string, toml::source_region> where_;  // dotted key -> location
};

// " (did you mean 'i_deg'?)" naming the valid names closest to `given` by edit distance
// (Levenshtein, case-insensitive; at most three, each within a third of the name's length, at
// least two edits), or "" when none is close.
std::string did_you_mean(const std::string& given, const std::vector<std::string>& valid);
// The closest names themselves, best first.
std::vector<std::string> closest_names(const std::string& given, const std::vector<std::string>& valid);

// The values of a string key with a fixed set of names, and the name of one (for the results
// file's attributes).
template <class E>
using Choices = std::vector<std::pair<std::string, E>>;
template <class E>
const std::string& choice_name(E e, const Choices<E>& options) {
  for (const auto& o : options)
    if (o.second == e) return o.first;
  return options.front().first;
}

}  // namespace perilune::campaigns
