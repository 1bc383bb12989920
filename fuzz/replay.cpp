// Runs input files through a fuzz target's entry point in an ordinary build, as ctest does
// with the seed corpus and the regression inputs (fuzz/CMakeLists.txt):
//
//   cyclik_fuzz_replay TARGET FILE...
//
// Exit status 0 when every input ended in success or cyclik::Error; 1 with the file named when
// an input made the loader throw anything else; a crash or a hang fails the test by itself (the
// address space is limited to 4 GiB outside sanitizer builds, so that a runaway allocation
// ends as std::bad_alloc instead of taking the machine's memory).

#include <sys/resource.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "entry_points.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define CYCLIK_REPLAY_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CYCLIK_REPLAY_SANITIZED 1
#endif

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: cyclik_fuzz_replay TARGET FILE...\n");
    return 2;
  }
  const cyclik::fuzz::EntryPoint run = cyclik::fuzz::entryPoint(argv[1]);
  if (run == nullptr) {
    std::fprintf(stderr,
                 "unknown fuzz target '%s' (urdf_model, urdf_geometry, scene, mesh, "
                 "moveit_scene, motion_plan_request)\n",
                 argv[1]);
    return 2;
  }
#ifndef CYCLIK_REPLAY_SANITIZED
  const rlim_t limit = rlim_t{4} << 30;
  const rlimit address_space{limit, limit};
  setrlimit(RLIMIT_AS, &address_space);
#endif
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s: %s (%zu bytes)\n", argv[1], argv[i], bytes.size());
    try {
      run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: not a cyclik::Error: %s\n", argv[i], e.what());
      return 1;
    }
  }
  return 0;
}
