#include "cyclik/batch/chunk_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "byte_codec.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'C', 'Y', 'C', 'L', 'I', 'K', 'C', 'H'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::size_t kHeaderSize = 80;
constexpr std::size_t kKindSize = 16;  // the kind, zero-padded
constexpr const char* kManifest = "manifest";
constexpr const char* kManifestTitle = "cyclik batch chunk store";
constexpr const char* kTempPrefix = ".tmp-";

std::string systemReason(int error) { return std::generic_category().message(error); }

/// Writes `size` bytes to a new file `path` (replaced if it exists), flushed to disk.
void writeDurably(const std::string& path, const void* data, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path, {}, "cannot create the file: " + systemReason(errno));
  const auto* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      throw Error(path, {}, "cannot write the file: " + systemReason(error));
    }
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    throw Error(path, {}, "cannot flush the file to disk: " + systemReason(error));
  }
  if (::close(fd) != 0) throw Error(path, {}, "cannot close the file: " + systemReason(errno));
}

std::atomic<std::uint64_t> temp_counter{0};

/// Writes `path` atomically: a temporary file beside it, flushed, renamed over it.
void writeAtomically(const std::string& directory, const std::string& path, const void* data,
                     std::size_t size) {
  const std::string temp = (fs::path(directory) / (kTempPrefix + fs::path(path).filename().string() +
                                                   "." + std::to_string(::getpid()) + "." +
                                                   std::to_string(temp_counter++)))
                               .string();
  try {
    writeDurably(temp, data, size);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    throw Error(path, {}, "cannot rename " + temp + " to it: " + systemReason(error));
  }
}

std::string readBinary(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, {}, "the chunk file is missing");
  return readTextFile(path);
}

/// The manifest's text for a job.
std::string manifestText(const std::string& kind, std::int64_t chunks,
                         const std::string& fingerprint) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", crc32Of(fingerprint.data(), fingerprint.size()));
  return std::string(kManifestTitle) + "\nversion " + std::to_string(kFormatVersion) +
         "\nkind " + kind + "\nchunks " + std::to_string(chunks) + "\nfingerprint " +
         std::to_string(fingerprint.size()) + " " + crc + "\n" + fingerprint;
}

struct Manifest {
  std::string kind;
  std::int64_t chunks = 0;
  std::string fingerprint;
};

/// Reads `line` ("key value") of the manifest: the value. @throws Error naming `path`.
std::string manifestValue(const std::string& path, const std::string& text, std::size_t* at,
                          const std::string& key) {
  const std::size_t end = text.find('\n', *at);
  if (end == std::string::npos) throw Error(path, key, "the manifest ends early");
  const std::string line = text.substr(*at, end - *at);
  *at = end + 1;
  if (line.compare(0, key.size() + 1, key + " ") != 0) {
    throw Error(path, key, "the manifest has '" + line + "' where '" + key + " ...' belongs");
  }
  return line.substr(key.size() + 1);
}

Manifest readManifest(const std::string& path) {
  const std::string text = readTextFile(path);
  const std::string title = std::string(kManifestTitle) + "\n";
  if (text.compare(0, title.size(), title) != 0) {
    throw Error(path, {}, "not the manifest of a cyclik chunk store");
  }
  std::size_t at = title.size();
  Manifest m;
  try {
    const std::string version = manifestValue(path, text, &at, "version");
    if (version != std::to_string(kFormatVersion)) {
      throw Error(path, "version", "format version " + version + ", this cyclik reads " +
                                       std::to_string(kFormatVersion));
    }
    m.kind = manifestValue(path, text, &at, "kind");
    m.chunks = std::stoll(manifestValue(path, text, &at, "chunks"));
    const std::string fp = manifestValue(path, text, &at, "fingerprint");
    const std::size_t length = std::stoull(fp);
    m.fingerprint = text.substr(at);
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x", crc32Of(m.fingerprint.data(), m.fingerprint.size()));
    if (m.fingerprint.size() != length || fp.substr(fp.find(' ') + 1) != crc) {
      throw Error(path, "fingerprint", "the fingerprint is truncated or corrupt");
    }
  } catch (const std::logic_error&) {  // stoll, stoull
    throw Error(path, {}, "the manifest has a number that does not read");
  }
  return m;
}

/// Where `stored` and `current` first differ, quoted: the line (by number) of each.
std::string firstDifference(const std::string& stored, const std::string& current) {
  std::size_t line = 1, start = 0, i = 0;
  while (i < stored.size() && i < current.size() && stored[i] == current[i]) {
    if (stored[i] == '\n') {
      ++line;
      start = i + 1;
    }
    ++i;
  }
  auto lineAt = [&](const std::string& text) {
    std::string l = text.substr(start, text.find('\n', start) - start);
    // A long line (a fingerprint on one line): from a little before the difference.
    const std::size_t column = i - start;
    if (l.size() > 100 && column > 40) l = "..." + l.substr(column - 40);
    if (l.size() > 100) l = l.substr(0, 100) + "...";
    return "'" + l + "'";
  };
  return "line " + std::to_string(line) + ": the store has " +
         lineAt(stored) + ", this job " + lineAt(current);
}

/// chunk-NNNNNNNNNN.bin: the index, or -1 for another name.
std::int64_t chunkIndexOfName(const std::string& name) {
  if (name.size() != 20 || name.compare(0, 6, "chunk-") != 0 ||
      name.compare(16, 4, ".bin") != 0) {
    return -1;
  }
  std::int64_t index = 0;
  for (int i = 6; i < 16; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    index = index * 10 + (name[i] - '0');
  }
  return index;
}

}  // namespace

struct ChunkStore::State {
  std::string directory;
  std::string kind;
  std::string fingerprint;
  std::uint32_t fingerprint_crc = 0;
  std::int64_t chunks = 0;
  mutable std::mutex mutex;  // guards present and stored
  std::vector<char> present;
  std::int64_t stored = 0;

  std::vector<std::uint8_t> header(std::int64_t index, const ChunkBytes& payload) const {
    std::vector<std::uint8_t> h(kHeaderSize, 0);
    std::memcpy(h.data(), kMagic, 8);
    putLe(&h[8], kFormatVersion, 4);
    putLe(&h[12], kHeaderSize, 4);
    std::memcpy(&h[16], kind.data(), kind.size());
    putLe(&h[32], fingerprint.size(), 8);
    putLe(&h[40], fingerprint_crc, 4);
    putLe(&h[44], crc32Of(payload.data(), payload.size()), 4);
    putLe(&h[48], static_cast<std::uint64_t>(index), 8);
    putLe(&h[56], static_cast<std::uint64_t>(chunks), 8);
    putLe(&h[64], payload.size(), 8);
    putLe(&h[72], crc32Of(h.data(), 72), 4);
    return h;
  }

  enum class Check { kOk, kCorrupt, kOtherJob };
  /// Checks the content of chunk `index`'s file; `why` says what is wrong.
  Check check(const std::string& content, std::int64_t index, std::string* why) const {
    const auto* h = reinterpret_cast<const std::uint8_t*>(content.data());
    if (content.size() < kHeaderSize) {
      *why = "truncated: " + std::to_string(content.size()) + " bytes, shorter than its header";
      return Check::kCorrupt;
    }
    if (std::memcmp(h, kMagic, 8) != 0) {
      *why = "not a chunk file (no CYCLIKCH magic)";
      return Check::kCorrupt;
    }
    if (getLe(&h[72], 4) != crc32Of(h, 72)) {
      *why = "its header is corrupt (CRC-32 mismatch)";
      return Check::kCorrupt;
    }
    if (getLe(&h[8], 4) != kFormatVersion || getLe(&h[12], 4) != kHeaderSize) {
      *why = "chunk format version " + std::to_string(getLe(&h[8], 4)) + ", this cyclik reads " +
             std::to_string(kFormatVersion);
      return Check::kOtherJob;
    }
    const std::string file_kind(reinterpret_cast<const char*>(&h[16]),
                                strnlen(reinterpret_cast<const char*>(&h[16]), kKindSize));
    if (file_kind != kind || getLe(&h[32], 8) != fingerprint.size() ||
        getLe(&h[40], 4) != fingerprint_crc || getLe(&h[56], 8) != static_cast<std::uint64_t>(chunks)) {
      *why = "it holds a chunk of another job (a " + file_kind + " job of " +
             std::to_string(getLe(&h[56], 8)) + " chunks, another fingerprint)";
      return Check::kOtherJob;
    }
    if (getLe(&h[48], 8) != static_cast<std::uint64_t>(index)) {
      *why = "it holds chunk " + std::to_string(getLe(&h[48], 8)) + ", not chunk " +
             std::to_string(index);
      return Check::kOtherJob;
    }
    const std::uint64_t length = getLe(&h[64], 8);
    if (content.size() - kHeaderSize != length) {
      *why = "truncated or overlong: a payload of " + std::to_string(content.size() - kHeaderSize) +
             " bytes where the header says " + std::to_string(length);
      return Check::kCorrupt;
    }
    if (getLe(&h[44], 4) != crc32Of(&h[kHeaderSize], length)) {
      *why = "its payload is corrupt (CRC-32 mismatch)";
      return Check::kCorrupt;
    }
    return Check::kOk;
  }

  static std::unique_ptr<State> make(const std::string& directory, const Job& job) {
    auto state = std::make_unique<State>();
    state->directory = directory;
    state->kind = job.kind();
    state->fingerprint = job.fingerprint();
    state->fingerprint_crc = crc32Of(state->fingerprint.data(), state->fingerprint.size());
    state->chunks = job.chunkCount();
    if (state->kind.empty() || state->kind.size() > kKindSize ||
        state->kind.find_first_of(" \n") != std::string::npos) {
      throw std::invalid_argument("the job's kind '" + state->kind +
                                  "' is not a word of 1 to 16 characters");
    }
    if (state->chunks < 0 || state->chunks > 9999999999LL) {
      throw std::invalid_argument("the job has " + std::to_string(state->chunks) +
                                  " chunks, outside 0 .. 9999999999");
    }
    state->present.assign(static_cast<std::size_t>(state->chunks), 0);
    return state;
  }

  void writeManifest() const {
    const State& s = *this;
    const std::string text = manifestText(s.kind, s.chunks, s.fingerprint);
    writeAtomically(s.directory, (fs::path(s.directory) / kManifest).string(), text.data(),
                    text.size());
  }
};

std::string ChunkStore::directoryFor(const std::string& out) { return out + ".chunks"; }

ChunkStore::ChunkStore(std::unique_ptr<State> state) : state_(std::move(state)) {}
ChunkStore::ChunkStore(ChunkStore&&) noexcept = default;
ChunkStore& ChunkStore::operator=(ChunkStore&&) noexcept = default;
ChunkStore::~ChunkStore() = default;

ChunkStore ChunkStore::create(const std::string& directory, const Job& job) {
  auto state = State::make(directory, job);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(directory, ec))) {
    throw Error(directory, {},
                "the chunk results of an earlier run are there",
                "add --resume to continue that run, or remove the directory");
  }
  const fs::path parent = fs::path(directory).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (!fs::create_directory(directory, ec) || ec) {
    throw Error(directory, {},
                "cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
  }
  state->writeManifest();
  return ChunkStore(std::move(state));
}

ChunkStore ChunkStore::resume(const std::string& directory, const Job& job,
                              std::vector<std::string>* warnings) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(directory, ec))) {
    if (warnings) warnings->push_back(directory + ": no chunk store: nothing to resume");
    return create(directory, job);
  }
  if (!fs::is_directory(directory, ec)) throw Error(directory, {}, "not a directory");
  auto state = State::make(directory, job);
  const std::string manifest = (fs::path(directory) / kManifest).string();

  // Temporary files first (a killed run's), then the rest: foreign files are refused.
  std::vector<std::pair<std::int64_t, std::string>> chunk_files;
  bool has_manifest = false;
  fs::directory_iterator listing(directory, ec);
  if (ec) throw Error(directory, {}, "cannot list the store: " + ec.message());
  for (const fs::directory_entry& entry : listing) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, std::strlen(kTempPrefix), kTempPrefix) == 0) {
      fs::remove(entry.path(), ec);
    } else if (name == kManifest) {
      has_manifest = true;
    } else if (const std::int64_t index = chunkIndexOfName(name); index >= 0) {
      chunk_files.emplace_back(index, entry.path().string());
    } else {
      throw Error(entry.path().string(), {},
                  "a foreign file in the chunk store " + directory +
                      " (it holds only a manifest and chunk-NNNNNNNNNN.bin files)",
                  "is the output's name right? move the file away");
    }
  }
  if (!has_manifest) {
    if (!chunk_files.empty()) {
      throw Error(directory, {}, "chunk files without a manifest: not a cyclik chunk store");
    }
    // Killed between creating the directory and writing the manifest.
    state->writeManifest();
    return ChunkStore(std::move(state));
  }
  const Manifest m = readManifest(manifest);
  if (m.kind != state->kind || m.chunks != state->chunks || m.fingerprint != state->fingerprint) {
    std::string what;
    if (m.kind != state->kind) {
      what = "it holds a " + m.kind + " job, this is a " + state->kind + " job";
    } else if (m.fingerprint != state->fingerprint) {
      what = "the fingerprint differs at " + firstDifference(m.fingerprint, state->fingerprint);
    } else {
      what = "it holds " + std::to_string(m.chunks) + " chunks, this job has " +
             std::to_string(state->chunks);
    }
    throw Error(directory, {}, "the chunk store is of another job: " + what,
                "the inputs or parameters changed since that run; remove the directory to start "
                "afresh, or resume with the same arguments");
  }
  std::sort(chunk_files.begin(), chunk_files.end());
  for (const auto& [index, path] : chunk_files) {
    if (index >= state->chunks) {
      throw Error(path, {}, "a chunk file beyond the job's " + std::to_string(state->chunks) +
                                " chunks: the file of another job");
    }
    std::string why;
    switch (state->check(readTextFile(path), index, &why)) {
      case State::Check::kOk:
        state->present[static_cast<std::size_t>(index)] = 1;
        ++state->stored;
        break;
      case State::Check::kCorrupt:
        if (warnings) warnings->push_back(path + ": " + why + ": removed, to be recomputed");
        fs::remove(path, ec);
        break;
      case State::Check::kOtherJob:
        throw Error(path, {}, why, "move the file away or remove the store");
    }
  }
  return ChunkStore(std::move(state));
}

const std::string& ChunkStore::directory() const { return state_->directory; }
std::int64_t ChunkStore::chunkCount() const { return state_->chunks; }

bool ChunkStore::has(std::int64_t index) const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return index >= 0 && index < state_->chunks && state_->present[static_cast<std::size_t>(index)];
}

std::vector<std::int64_t> ChunkStore::missing() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  std::vector<std::int64_t> out;
  for (std::int64_t i = 0; i < state_->chunks; ++i) {
    if (!state_->present[static_cast<std::size_t>(i)]) out.push_back(i);
  }
  return out;
}

std::int64_t ChunkStore::storedCount() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->stored;
}

std::string ChunkStore::chunkPath(std::int64_t index) const {
  char name[32];
  std::snprintf(name, sizeof name, "chunk-%010lld.bin", static_cast<long long>(index));
  return (fs::path(state_->directory) / name).string();
}

void ChunkStore::put(std::int64_t index, const ChunkBytes& bytes) {
  if (index < 0 || index >= state_->chunks) {
    throw std::out_of_range("chunk " + std::to_string(index) + " of a job of " +
                            std::to_string(state_->chunks) + " chunks");
  }
  std::vector<std::uint8_t> file = state_->header(index, bytes);
  file.insert(file.end(), bytes.begin(), bytes.end());
  writeAtomically(state_->directory, chunkPath(index), file.data(), file.size());
  std::lock_guard<std::mutex> lock(state_->mutex);
  char& present = state_->present[static_cast<std::size_t>(index)];
  if (!present) ++state_->stored;
  present = 1;
}

ChunkBytes ChunkStore::get(std::int64_t index) const {
  const std::string path = chunkPath(index);
  if (index < 0 || index >= state_->chunks) {
    throw std::out_of_range("chunk " + std::to_string(index) + " of a job of " +
                            std::to_string(state_->chunks) + " chunks");
  }
  const std::string content = readBinary(path);
  std::string why;
  if (state_->check(content, index, &why) != State::Check::kOk) throw Error(path, {}, why);
  return ChunkBytes(content.begin() + kHeaderSize, content.end());
}

void ChunkStore::remove() {
  std::error_code ec;
  fs::remove_all(state_->directory, ec);
  if (ec) throw Error(state_->directory, {}, "cannot remove the chunk store: " + ec.message());
}

}  // namespace cyclik::batch
