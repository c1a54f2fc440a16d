#pragma once
// The strata CLI's subcommands: each is one function in its own file, listed in commands.cpp.
#include <optional>
#include <string_view>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"

namespace strata::cli {

struct Command {
  std::string_view name;
  std::string_view summary;
  int (*run)(int argc, char** argv);  // arguments after the command name
};

const std::vector<Command>& commands();

// Runs the daemon for `config` in this process under a progress bar, SIGINT and SIGTERM stopping it
// cleanly; prints its warnings, and its error (then returns nothing) as "strata <command>: ...".
std::optional<apps::RunSummary> run_with_progress(const apps::DaemonConfig& config, const char* command);

int cmd_version(int argc, char** argv);
int cmd_config(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_devsim(int argc, char** argv);
int cmd_probe(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_eval_map(int argc, char** argv);  // strata eval map, from cmd_eval
int cmd_experiment(int argc, char** argv);
int cmd_fuse(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_record(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_sim(int argc, char** argv);
int cmd_tum(int argc, char** argv);
int cmd_info(int argc, char** argv);
int cmd_slam2d(int argc, char** argv);
int cmd_vio(int argc, char** argv);
int cmd_survey(int argc, char** argv);

}  // namespace strata::cli
