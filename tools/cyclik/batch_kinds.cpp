// `cyclik batch`: the kinds of job the tool runs (one file each: batch_reach.cpp,
// batch_plan.cpp), on the runner of batch.cpp.

#include "batch.hpp"

namespace cyclik::tool {

int runBatch(const std::vector<std::string>& args) {
  return runBatchKinds("cyclik batch", args,
                       {{"reach", "a reachability map of a robot (HDF5)", reachJobFromArgs},
                        {"plan", "planning problems to results (CSV, paths)", planJobFromArgs}});
}

}  // namespace cyclik::tool
