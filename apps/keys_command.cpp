// `perilune keys [--kind K] [--markdown]`: every campaign key from the key reference
// (campaigns/key_reference.hpp); docs/reference/campaign-keys.md is `perilune keys --markdown`.
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "campaigns/key_reference.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {

Subcommand add_keys_command(CLI::App& app, const CommandContext&) {
  struct Args {
    std::string kind;
    bool markdown = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("keys", "print every campaign-file key: type, unit, default, valid values, meaning");
  const campaigns::KindRegistry& kinds = kinds::registry();
  cmd->add_option("--kind", a->kind, "one kind's keys (with the engine's sections)")->check(CLI::IsMember(kinds.names()));
  cmd->add_flag("--markdown", a->markdown, "as the Markdown page docs/reference/campaign-keys.md");
  return {cmd, [a, &kinds] {
            // The default kind first, then the others by name.
            std::vector<std::string> names = {kinds.default_name()};
            for (const std::string& n : kinds.names())
              if (n != kinds.default_name()) names.push_back(n);
            std::vector<std::pair<std::string, std::vector<campaigns::KeyDoc>>> docs;
            for (const std::string& n : names)
              if (a->kind.empty() || n == a->kind) docs.push_back({n, kinds.make(n)->key_docs()});
            campaigns::print_key_reference(docs, a->markdown, std::cout);
            return 0;
          }};
}

}  // namespace perilune::apps
