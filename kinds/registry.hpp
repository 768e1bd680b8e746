#pragma once
// The built-in mission kinds. Each kind registers itself in its own source file
// (PERILUNE_REGISTER_KIND below, at namespace scope), so adding a kind is its folder plus one
// add_subdirectory line in kinds/CMakeLists.txt; the kinds are an OBJECT library, so every
// registration is linked into each program that links perilune_kinds.
//
// The convenience functions parse with this registry: what the program, the benches and the
// tests call (the engine's own functions, campaigns/campaign.hpp, take any registry).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/kind_registry.hpp"
#include "io/results_file.hpp"

namespace perilune::kinds {

// The registry of the built-in kinds ("lunar" the default); tests may add to it.
campaigns::KindRegistry& registry();

campaigns::Campaign parse_campaign(const std::string& text, const std::filesystem::path& name_for_errors);
campaigns::Campaign load_campaign(const std::filesystem::path& path);
// The campaign a results file was written from (its campaign_toml attribute, parsed).
campaigns::Campaign campaign_of_file(const io::RootAttributes& attrs, const std::filesystem::path& file);

// A campaign parsed as one kind, with that kind kept typed: for code that needs the kind's
// own settings but holds no models of it (perilune tune, perilune periodic, tests and benches
// building models themselves). The parse runs with a registry of `Kind` alone, so a campaign
// of another kind is refused at [campaign] kind naming the one valid value, and the typed
// kind is the very object the campaign owns (no lookup, no downcast).
template <class Kind>
class CampaignOf : public campaigns::Campaign {
 public:
  CampaignOf(campaigns::Campaign c, const Kind& k) : campaigns::Campaign(std::move(c)), typed_(&k) {}
  const Kind& typed_kind() const { return *typed_; }
  const auto& settings() const { return typed_->settings(); }

 private:
  const Kind* typed_;  // owned by Campaign::kind, shared by every copy
};

// parse(registry) -> campaigns::Campaign, run with a registry of `Kind` alone.
template <class Kind, class Parse>
CampaignOf<Kind> parse_as(Parse&& parse) {
  const Kind* made = nullptr;
  campaigns::KindRegistry only;
  only.add(Kind().name(), [&made] {
    auto k = std::make_unique<Kind>();
    made = k.get();
    return k;
  });
  only.set_default(registry().default_name());
  campaigns::Campaign c = parse(only);
  // The parser makes one kind per campaign and keeps it; anything else would leave `made` dangling.
  if (!made || c.kind.get() != made) throw std::logic_error("parse_as: the campaign does not own the kind the parser made");
  return CampaignOf<Kind>(std::move(c), *made);
}

template <class Kind>
CampaignOf<Kind> parse_campaign_as(const std::string& text, const std::filesystem::path& name_for_errors) {
  return parse_as<Kind>([&](const campaigns::KindRegistry& r) { return campaigns::parse_campaign(text, name_for_errors, r); });
}
template <class Kind>
CampaignOf<Kind> load_campaign_as(const std::filesystem::path& path) {
  return parse_as<Kind>([&](const campaigns::KindRegistry& r) { return campaigns::load_campaign(path, r); });
}
template <class Kind>
CampaignOf<Kind> campaign_of_file_as(const io::RootAttributes& attrs, const std::filesystem::path& file) {
  return parse_as<Kind>([&](const campaigns::KindRegistry& r) { return campaigns::campaign_of_file(attrs, file, r); });
}

namespace detail {
struct Registration {
  Registration(const char* name, campaigns::KindRegistry::Factory make) { registry().add(name, std::move(make)); }
};
}  // namespace detail

}  // namespace perilune::kinds

// At namespace scope in the kind's .cpp: PERILUNE_REGISTER_KIND(registered_lunar, "lunar", LunarKind);
#define PERILUNE_REGISTER_KIND(tag, name, Type) \
  namespace { const ::perilune::kinds::detail::Registration tag{name, [] { return std::make_unique<Type>(); }}; }
