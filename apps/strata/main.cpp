// strata: the command-line tool. `strata <command> [args]`; `strata help` lists the commands.
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "commands.hpp"

namespace {

int help(FILE* out) {
  std::fputs("usage: strata <command> [args]\n\ncommands:\n", out);
  for (const strata::cli::Command& c : strata::cli::commands()) {
    std::fprintf(out, "  %-14s %.*s\n", std::string(c.name).c_str(), static_cast<int>(c.summary.size()), c.summary.data());
  }
  std::fputs("\n`strata <command> --help` describes one command.\n", out);
  return out == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return help(stderr);
  const std::string_view name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") return help(stdout);
  for (const strata::cli::Command& c : strata::cli::commands()) {
    if (c.name == name) return c.run(argc - 2, argv + 2);
  }
  std::fprintf(stderr, "strata: unknown command '%s'\n\n", argv[1]);
  return help(stderr);
}
