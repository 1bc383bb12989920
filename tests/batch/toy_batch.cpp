// cyclik_batch_toy toy ...: the `cyclik batch` runner (threads, or MPI ranks under mpirun) on the
// toy job of toy_job.hpp, for run_batch_test.py and bench/batch/throughput.py.

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "batch.hpp"
#include "batch/toy_job.hpp"

namespace cyclik::tool {
namespace {

std::unique_ptr<batch::Job> toyJobFromArgs(const std::vector<std::string>& args,
                                           BatchRunOptions* options) {
  test::ToyParams p;
  std::uint64_t chunks = 40, items = 50, cost = 1000, fail_at = 0;
  int sleep_ms = 0;
  ArgParser parser("cyclik_batch_toy toy",
                   "A toy job: CHUNKS chunks of 1 .. ITEMS pseudo-random items, each COST rounds\n"
                   "of xorshift; its output the chunks' results in index order.");
  parser.option("--chunks", "N", "chunks", &chunks)
      .option("--items", "N", "items per chunk at most", &items)
      .option("--cost", "N", "xorshift rounds per item", &cost)
      .option("--seed", "N", "seed", &p.seed)
      .option("--sleep-ms", "MS", "sleep per chunk (not in the fingerprint)", &sleep_ms)
      .option("--fail-at", "I", "the worker throws on chunk I (not in the fingerprint)", &fail_at);
  batchRunOptions(parser, options);
  if (!parser.parse(args)) return nullptr;
  if (items < 1) throw parser.error("--items must be at least 1");
  p.chunks = static_cast<std::int64_t>(chunks);
  p.max_items = static_cast<std::int64_t>(items);
  p.cost = static_cast<std::int64_t>(cost);
  p.sleep_ms = sleep_ms;
  p.fail_at = parser.given("--fail-at") ? static_cast<std::int64_t>(fail_at) : -1;
  return std::make_unique<test::ToyJob>(p);
}

}  // namespace
}  // namespace cyclik::tool

int main(int argc, char** argv) {
  using namespace cyclik::tool;
  try {
    return runBatchKinds("cyclik_batch_toy", std::vector<std::string>(argv + 1, argv + argc),
                         {{"toy", "a toy job (toy_job.hpp)", toyJobFromArgs}});
  } catch (const UsageError& e) {
    std::fprintf(stderr, "cyclik_batch_toy: error: %s\n\n%s", e.what(), e.usage().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclik_batch_toy: error: %s\n", e.what());
    return 1;
  }
}
