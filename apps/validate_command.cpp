// perilune validate CAMPAIGN [--data-dir D] [--threads N]: parse and check a campaign; print
// warnings, the sample count and the cost estimate (minutes on N CPUs).
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "campaigns/run_pipeline.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {

Subcommand add_validate_command(CLI::App& app, const CommandContext& ctx) {
  struct Args {
    std::string campaign, data_dir;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("validate", "parse and check a campaign; print sample count and cost estimate");
  cmd->add_option("campaign", a->campaign, "campaign file (TOML)")->required();
  add_data_dir_option(cmd, a->data_dir);
  cmd->add_option("--threads", a->threads, "CPUs the minutes estimate assumes (default: every available one)")
      ->check(CLI::Range(1, 4096));
  return {cmd, [a, ctx] {
            report_setup_on_stderr("auto", ctx);
            return campaigns::validate_campaign(a->campaign, kinds::registry(), data_path(a->data_dir), std::cout, a->threads);
          }};
}

}  // namespace perilune::apps
