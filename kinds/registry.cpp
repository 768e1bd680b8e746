#include "kinds/registry.hpp"

#include "campaigns/campaign_runner.hpp"

namespace perilune::kinds {

campaigns::KindRegistry& registry() {
  static campaigns::KindRegistry r = [] {
    campaigns::KindRegistry k;
    k.set_default("lunar");  // ../shared/spec/interface.md: a campaign without [campaign] kind is lunar
    return k;
  }();
  return r;
}

campaigns::Campaign parse_campaign(const std::string& text, const std::filesystem::path& name_for_errors) {
  return campaigns::parse_campaign(text, name_for_errors, registry());
}

campaigns::Campaign load_campaign(const std::filesystem::path& path) { return campaigns::load_campaign(path, registry()); }

campaigns::Campaign campaign_of_file(const io::RootAttributes& attrs, const std::filesystem::path& file) {
  return campaigns::campaign_of_file(attrs, file, registry());
}

}  // namespace perilune::kinds
