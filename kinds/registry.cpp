// The mission kinds this build knows, by the name [campaign] kind gives. A new kind adds
// its one line here. Kinds registered at run time (register_kind: the tests' analytic
// functions) come after the built-in ones.
#include "campaigns/mission_kind.hpp"
#include "kinds/cr3bp/cr3bp_kind.hpp"
#include "kinds/hill/hill_kind.hpp"
#include "kinds/lunar/lunar_kind.hpp"

namespace perilune::campaigns {

namespace {
std::vector<std::pair<std::string, std::function<std::unique_ptr<MissionKind>()>>>& registered() {
  static std::vector<std::pair<std::string, std::function<std::unique_ptr<MissionKind>()>>> r;
  return r;
}
}  // namespace

void register_kind(const std::string& name, std::function<std::unique_ptr<MissionKind>()> make) {
  registered().emplace_back(name, std::move(make));
}

std::unique_ptr<MissionKind> make_kind(const std::string& name) {
  for (const auto& [n, make] : registered())
    if (n == name) return make();
  if (name == "lunar") return std::make_unique<lunar::LunarKind>();
  if (name == "cr3bp") return std::make_unique<cr3bp::Cr3bpKind>();
  if (name == "hill") return std::make_unique<hill::HillKind>();
  return nullptr;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> names = {"lunar", "cr3bp", "hill"};
  for (const auto& [n, make] : registered()) names.push_back(n);
  return names;
}

}  // namespace perilune::campaigns
