#pragma once

/// The results of a job's chunks, kept in a directory (OUT.chunks/ beside the job's output
/// OUT) as they arrive, so that a run that is killed resumes where it stopped.
///
/// The directory holds a `manifest` (the job's kind, chunk count and fingerprint) and one file
/// per chunk, `chunk-NNNNNNNNNN.bin` (its index in ten digits), each written atomically: into a
/// temporary file of the same directory (`.tmp-...`), flushed to disk (fsync), then renamed.
/// A killed run leaves at most a temporary file per writing thread; opening for resume removes
/// them. A chunk file is an 80-byte header then the payload (docs/batch.md has the layout):
/// magic "CYCLIKCH", format version, header size, the job's kind, the length and CRC-32 of its
/// fingerprint, the chunk's index and the chunk count, the payload's length and CRC-32, the
/// header's CRC-32 (zlib's crc32, all integers little-endian).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cyclik/batch/job.hpp"

namespace cyclik::batch {

class ChunkStore {
 public:
  /// OUT.chunks: the store of the job whose output is `out`.
  static std::string directoryFor(const std::string& out);

  /// A new, empty store for `job` at `directory` (created, with its parent if need be).
  /// @throws cyclik::Error naming `directory` if it exists already (the chunks of an earlier
  /// run: resume it, or remove it) or cannot be created.
  static ChunkStore create(const std::string& directory, const Job& job);

  /// The store at `directory` for resuming `job`, or a new one if there is none. Removes the
  /// temporary files of a killed run; a chunk file that is truncated or corrupt (bad magic,
  /// length, CRC) is removed, to be recomputed, with a warning naming it in `warnings`.
  /// @throws cyclik::Error naming the directory or file: a store of another job (a different
  /// kind, chunk count or fingerprint, the first difference quoted), a directory with a foreign
  /// file (not a manifest, chunk or temporary file of a store), a chunk file of another job
  /// (intact, but its header names another fingerprint) or a directory that is no store.
  static ChunkStore resume(const std::string& directory, const Job& job,
                           std::vector<std::string>* warnings);

  ChunkStore(ChunkStore&&) noexcept;
  ChunkStore& operator=(ChunkStore&&) noexcept;
  ~ChunkStore();

  const std::string& directory() const;
  std::int64_t chunkCount() const;
  /// Whether chunk `index`'s result is in the store.
  bool has(std::int64_t index) const;
  /// The indices of the chunks not in the store, in increasing order.
  std::vector<std::int64_t> missing() const;
  /// The number of chunks in the store.
  std::int64_t storedCount() const;

  /// Keeps chunk `index`'s result (atomically: a temporary file, fsync, rename). Safe to call
  /// from several threads at once for different chunks.
  /// @throws cyclik::Error naming the file if it cannot be written; std::out_of_range for an
  /// index outside 0 .. chunkCount() - 1.
  void put(std::int64_t index, const ChunkBytes& bytes);

  /// Chunk `index`'s result, its header and CRC checked.
  /// @throws cyclik::Error naming the file when it is missing, truncated or corrupt.
  ChunkBytes get(std::int64_t index) const;

  /// Removes the directory and everything in it (after the output is assembled).
  void remove();

  /// The file of chunk `index` in the store.
  std::string chunkPath(std::int64_t index) const;

 private:
  struct State;
  explicit ChunkStore(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace cyclik::batch
