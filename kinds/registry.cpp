// The mission kinds this build knows, by the name [campaign] kind gives. A new kind adds
// its one line here.
#include "campaigns/mission_kind.hpp"
#include "kinds/cr3bp/cr3bp_kind.hpp"
#include "kinds/hill/hill_kind.hpp"
#include "kinds/lunar/lunar_kind.hpp"

namespace perilune::campaigns {

std::unique_ptr<MissionKind> make_kind(const std::string& name) {
  if (name == "lunar") return std::make_unique<lunar::LunarKind>();
  if (name == "cr3bp") return std::make_unique<cr3bp::Cr3bpKind>();
  if (name == "hill") return std::make_unique<hill::HillKind>();
  return nullptr;
}

std::vector<std::string> kind_names() { return {"lunar", "cr3bp", "hill"}; }

}  // namespace perilune::campaigns
