#pragma once
// What the tests of the plan job share: running every chunk of a job on a worker, assembling
// from kept chunk results, reading the CSV it writes.

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cyclik/batch/job.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::test {

/// Every chunk of `job`, in order, by one worker.
inline std::vector<batch::ChunkBytes> runChunks(const batch::Job& job) {
  std::vector<batch::ChunkBytes> chunks;
  const auto worker = job.makeWorker();
  for (std::int64_t c = 0; c < job.chunkCount(); ++c) chunks.push_back(worker->run(c));
  return chunks;
}

/// job.assemble() at `path` from `chunks`.
inline void assembleFrom(const batch::Job& job, const std::vector<batch::ChunkBytes>& chunks,
                         const std::string& path) {
  job.assemble([&](std::int64_t c) { return chunks.at(static_cast<size_t>(c)); }, path);
}

/// The rows of a CSV file (RFC 4180 quoting), the header first.
inline std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  const std::string text = readTextFile(path);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

}  // namespace cyclik::test
