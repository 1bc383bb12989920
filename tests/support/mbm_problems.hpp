#pragma once

// The MotionBenchMaker problems vendored in models/third_party/mbm_panda (a bz2 tarball), unpacked
// into a scratch directory with tar for the time the object lives. Used by the planners' tests
// and by bench/planners/mbm_bench.

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "support/scratch_dir.hpp"

namespace cyclik::test {

/// The five Panda scenarios, in MBM's order.
inline constexpr std::array<const char*, 5> kMbmScenarios = {
    "table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall"};
inline constexpr int kMbmProblemsPerScenario = 100;

class MbmProblems {
 public:
  /// Unpacks `<mbm_dir>/<robot>_problems.tar.bz2`. @throws std::runtime_error if tar fails.
  explicit MbmProblems(const std::string& mbm_dir, const std::string& robot = "panda")
      : robot_(robot), dir_("mbm_problems") {
    const std::string command = "tar -xjf '" + mbm_dir + "/" + robot + "_problems.tar.bz2' -C '" +
                                dir_.path().string() + "'";
    if (std::system(command.c_str()) != 0) {
      throw std::runtime_error("cannot unpack the MBM problems: '" + command + "' failed");
    }
  }

  /// The scene and request files of problem `index` (1 to 100) of a scenario.
  std::string scene(const std::string& scenario, int index) const { return file(scenario, "scene", index); }
  std::string request(const std::string& scenario, int index) const {
    return file(scenario, "request", index);
  }

 private:
  std::string file(const std::string& scenario, const char* kind, int index) const {
    char name[32];
    std::snprintf(name, sizeof name, "%s%04d.yaml", kind, index);
    return dir_.file("problems/" + scenario + "_" + robot_ + "/" + name);
  }

  std::string robot_;
  ScratchDir dir_;
};

}  // namespace cyclik::test
