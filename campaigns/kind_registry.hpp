#pragma once
// The mission kinds a campaign file may name ([campaign] kind), by name. The engine never
// names a kind: whoever parses a campaign hands the parser a registry (the program and the
// tests use the built-in one, kinds/registry.hpp, where each kind registers itself; tests add
// analytic kinds to it the same way).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "campaigns/mission_kind.hpp"

namespace perilune::campaigns {

class KindRegistry {
 public:
  using Factory = std::function<std::unique_ptr<MissionKind>()>;
  // Adds a kind (std::logic_error when the name is taken). Not thread-safe: before any parse.
  void add(const std::string& name, Factory make);
  // The kind a campaign file without [campaign] kind flies (must be registered by then).
  void set_default(const std::string& name) { default_ = name; }
  const std::string& default_name() const { return default_; }
  // A fresh kind by name; nullptr when unknown.
  std::unique_ptr<MissionKind> make(const std::string& name) const;
  // The registered names, sorted (registration order across files is unspecified).
  std::vector<std::string> names() const;

 private:
  std::map<std::string, Factory> factories_;
  std::string default_;
};

}  // namespace perilune::campaigns
