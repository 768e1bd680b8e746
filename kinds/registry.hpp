#pragma once
// The built-in mission kinds. Each kind registers itself in its own source file
// (PERILUNE_REGISTER_KIND below, at namespace scope), so adding a kind is its folder plus one
// add_subdirectory line in kinds/CMakeLists.txt; the kinds are an OBJECT library, so every
// registration is linked into each program that links perilune_kinds.
//
// The convenience functions parse with this registry: what the program, the benches and the
// tests call (the engine's own functions, campaigns/campaign.hpp, take any registry).
#include <filesystem>
#include <string>

#include "campaigns/campaign.hpp"
#include "campaigns/kind_registry.hpp"
#include "io/results_file.hpp"

namespace perilune::kinds {

// The registry of the built-in kinds ("lunar" the default); tests may add to it.
campaigns::KindRegistry& registry();

campaigns::Campaign parse_campaign(const std::string& text, const std::filesystem::path& name_for_errors);
campaigns::Campaign load_campaign(const std::filesystem::path& path);
// The campaign a results file was written from (its campaign_toml attribute, parsed).
campaigns::Campaign campaign_of_file(const io::RootAttributes& attrs, const std::filesystem::path& file);

namespace detail {
struct Registration {
  Registration(const char* name, campaigns::KindRegistry::Factory make) { registry().add(name, std::move(make)); }
};
}  // namespace detail

}  // namespace perilune::kinds

// At namespace scope in the kind's .cpp: PERILUNE_REGISTER_KIND(registered_lunar, "lunar", LunarKind);
#define PERILUNE_REGISTER_KIND(tag, name, Type) \
  namespace { const ::perilune::kinds::detail::Registration tag{name, [] { return std::make_unique<Type>(); }}; }
