#include "campaigns/kind_registry.hpp"

#include <stdexcept>

namespace perilune::campaigns {

void KindRegistry::add(const std::string& name, Factory make) {
  if (!factories_.emplace(name, std::move(make)).second) throw std::logic_error("mission kind '" + name + "' registered twice");
}

std::unique_ptr<MissionKind> KindRegistry::make(const std::string& name) const {
  const auto it = factories_.find(name);
  return it == factories_.end() ? nullptr : it->second();
}

std::vector<std::string> KindRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, make] : factories_) out.push_back(name);
  return out;
}

}  // namespace perilune::campaigns
