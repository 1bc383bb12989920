// The stand-in for batch_mpi.cpp in a cyclik built without MPI: `cyclik batch` runs on threads.

#include <stdexcept>

#include "batch_internal.hpp"

namespace cyclik::tool {

bool builtWithMpi() { return false; }

int runOnRanks(const std::string&, const BatchKind&, const std::vector<std::string>&) {
  throw std::logic_error("cyclik batch: this cyclik was built without MPI");
}

}  // namespace cyclik::tool
