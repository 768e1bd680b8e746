// perilune tune CAMPAIGN [--out F] [--threads N] [--data-dir D] [--progress MODE]: tune the
// liu2022 weights of a one-orbit campaign, print them and write a campaign with them
// (kinds/lunar/tuned_campaign.hpp).
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "kinds/lunar/tuned_campaign.hpp"

namespace perilune::apps {

Subcommand add_tune_command(CLI::App& app, const CommandContext& ctx) {
  struct Args {
    std::string campaign, out, data_dir, progress = "auto";
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("tune", "tune the liu2022 weights of a one-orbit campaign; print them and write a campaign with them");
  cmd->add_option("campaign", a->campaign, "campaign file with [control] weights = \"optimize\"")->required();
  cmd->add_option("--out", a->out, "campaign file to write (default: <campaign>-tuned.toml)");
  add_threads_option(cmd, a->threads);
  add_data_dir_option(cmd, a->data_dir);
  add_progress_option(cmd, a->progress);
  return {cmd, [a, ctx] {
            report_setup_on_stderr(a->progress, ctx);
            return lunar::tune_campaign_file({a->campaign, a->out, a->threads, data_path(a->data_dir), ctx.stop}, std::cout);
          }};
}

}  // namespace perilune::apps
