// cyclik: the command-line tool. `cyclik COMMAND [ARGS]`, `cyclik COMMAND --help`.
//
// A subcommand is one file (ik.cpp, check.cpp, plan.cpp, view.cpp; batch: batch*.cpp) defining
// its run function, and one entry in the table below.

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace cyclik::tool {

int runIk(const std::vector<std::string>& args);
int runCheck(const std::vector<std::string>& args);
int runPlan(const std::vector<std::string>& args);
int runView(const std::vector<std::string>& args);
int runBatch(const std::vector<std::string>& args);

namespace {

const Command kCommands[] = {
    {"ik", "one IK solve for a Cartesian goal (the paper's five methods or the solver)", runIk},
    {"check", "collision check of a configuration, and collision-free IK", runCheck},
    {"plan", "plan a collision-free motion to a Cartesian goal in a scene (OMPL)", runPlan},
    {"view", "write an HTML page showing a path (or a configuration) in the browser", runView},
    {"batch", "a job of many chunks on threads or MPI ranks (reachability map, plan set)",
     runBatch},
};

void listCommands(std::FILE* out) {
  std::fprintf(out,
               "usage: cyclik COMMAND [ARGS]   (cyclik COMMAND --help for its arguments)\n\n"
               "commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-8s %s\n", c.name, c.summary);
}

}  // namespace
}  // namespace cyclik::tool

int main(int argc, char** argv) {
  using namespace cyclik::tool;
  if (argc < 2) {
    listCommands(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h") {
    listCommands(stdout);
    return 0;
  }
  for (const Command& command : kCommands) {
    if (name != command.name) continue;
    try {
      return command.run(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const UsageError& e) {
      std::fprintf(stderr, "cyclik %s: error: %s\n\n%s", command.name, e.what(), e.usage().c_str());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cyclik %s: error: %s\n", command.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "cyclik: error: unknown command '%s'\n\n", name.c_str());
  listCommands(stderr);
  return 2;
}
