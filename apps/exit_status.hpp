#pragma once
// What `perilune` exits with (../shared/spec/interface.md): the subcommand's own status, or for
// what it throws: 2 usage, campaign-file or data error (one message; nothing written), 4 a
// failed write (what was computed is kept; the message says how to go on), 130 interrupted
// during a surrogate build, 1 anything else.
#include <functional>

namespace perilune::apps {

// Runs `command` and maps its exceptions to the exit status, printing one message on stderr.
// argc/argv: the command line, repeated in a write failure's "continue with" advice.
int exit_status_of(const std::function<int()>& command, int argc, char** argv);

}  // namespace perilune::apps
