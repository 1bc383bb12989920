// The chunk store: chunks kept and read back, resumed, and every kind of bad store refused or
// repaired (a killed run's temporary file, a truncated or corrupt chunk, a foreign file, the
// store of another job).

#include "cyclik/batch/chunk_store.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "batch/toy_job.hpp"
#include "support/error_of.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik::batch {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::ScratchDir;
using test::ToyJob;
using test::ToyParams;

ToyParams params(std::uint64_t seed = 1) {
  ToyParams p;
  p.chunks = 6;
  p.seed = seed;
  return p;
}

ChunkBytes bytesOf(int n, std::uint8_t first) {
  ChunkBytes b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(first + i);
  return b;
}

std::vector<std::string> namesIn(const std::string& directory) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(directory)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ChunkStore, KeepsChunksAndReadsThemBack) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  const std::string path = ChunkStore::directoryFor(dir.file("out.bin"));
  ChunkStore store = ChunkStore::create(path, job);
  EXPECT_EQ(store.missing().size(), 6u);
  store.put(3, bytesOf(100, 7));
  store.put(0, {});  // an empty result is a result
  EXPECT_TRUE(store.has(3));
  EXPECT_TRUE(store.has(0));
  EXPECT_FALSE(store.has(1));
  EXPECT_EQ(store.storedCount(), 2);
  EXPECT_EQ(store.get(3), bytesOf(100, 7));
  EXPECT_TRUE(store.get(0).empty());
  EXPECT_EQ(store.missing(), (std::vector<std::int64_t>{1, 2, 4, 5}));
  // Written atomically: no temporary file stays behind.
  EXPECT_EQ(namesIn(path),
            (std::vector<std::string>{"chunk-0000000000.bin", "chunk-0000000003.bin", "manifest"}));
  EXPECT_THROW(store.put(6, {}), std::out_of_range);
  store.remove();
  EXPECT_FALSE(fs::exists(path));
}

TEST(ChunkStore, CreateRefusesAnExistingStore) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  const std::string path = dir.file("out.bin.chunks");
  ChunkStore::create(path, job);
  const auto error = errorOf([&] { ChunkStore::create(path, job); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), path);
  EXPECT_NE(std::string(error->what()).find("--resume"), std::string::npos) << error->what();
}

TEST(ChunkStore, ResumeKeepsTheChunksAndRemovesTemporaryFiles) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  const std::string path = dir.file("out.bin.chunks");
  {
    ChunkStore store = ChunkStore::create(path, job);
    store.put(1, bytesOf(10, 1));
    store.put(4, bytesOf(20, 2));
  }
  // What a run killed while writing chunk 2 leaves: a temporary file.
  dir.write("out.bin.chunks/.tmp-chunk-0000000002.bin.123.0", "half a chu");
  std::vector<std::string> warnings;
  ChunkStore store = ChunkStore::resume(path, job, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(store.missing(), (std::vector<std::int64_t>{0, 2, 3, 5}));
  EXPECT_EQ(store.get(4), bytesOf(20, 2));
  EXPECT_FALSE(fs::exists(dir.file("out.bin.chunks/.tmp-chunk-0000000002.bin.123.0")));
}

TEST(ChunkStore, ResumeWithoutAStoreStartsOne) {
  ScratchDir dir("chunk_store");
  std::vector<std::string> warnings;
  ChunkStore store = ChunkStore::resume(dir.file("out.bin.chunks"), ToyJob(params()), &warnings);
  EXPECT_EQ(store.storedCount(), 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("nothing to resume"), std::string::npos);
}

TEST(ChunkStore, ResumeRefusesTheStoreOfAnotherJobNamingTheDifference) {
  ScratchDir dir("chunk_store");
  const std::string path = dir.file("out.bin.chunks");
  ChunkStore::create(path, ToyJob(params(1)));
  const auto error = errorOf([&] { ChunkStore::resume(path, ToyJob(params(2)), nullptr); });
  ASSERT_TRUE(error);
  const std::string what = error->what();
  EXPECT_EQ(error->file(), path);
  EXPECT_NE(what.find("another job"), std::string::npos) << what;
  // The differing line of the fingerprint, quoted both ways.
  EXPECT_NE(what.find("'seed 1'"), std::string::npos) << what;
  EXPECT_NE(what.find("'seed 2'"), std::string::npos) << what;
}

TEST(ChunkStore, GetRefusesATruncatedOrCorruptChunkNamingTheFile) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  ChunkStore store = ChunkStore::create(dir.file("out.bin.chunks"), job);
  store.put(0, bytesOf(64, 0));
  store.put(1, bytesOf(64, 1));
  fs::resize_file(store.chunkPath(0), 90);
  {
    std::fstream f(store.chunkPath(1), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x55');  // one byte of the payload
  }
  for (const auto& [index, what] : {std::pair<int, const char*>{0, "truncated"}, {1, "corrupt"}}) {
    const auto error = errorOf([&, i = index] { store.get(i); });
    ASSERT_TRUE(error) << index;
    EXPECT_EQ(error->file(), store.chunkPath(index));
    EXPECT_NE(std::string(error->what()).find(what), std::string::npos) << error->what();
  }
}

TEST(ChunkStore, ResumeWarnsNamingEachBadChunk) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  const std::string path = dir.file("out.bin.chunks");
  std::string truncated, corrupt;
  {
    ChunkStore store = ChunkStore::create(path, job);
    for (int i = 0; i < 3; ++i) store.put(i, bytesOf(64, static_cast<std::uint8_t>(i)));
    truncated = store.chunkPath(0);
    corrupt = store.chunkPath(2);
  }
  fs::resize_file(truncated, 40);
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(120);
    f.put('\x55');
  }
  std::vector<std::string> warnings;
  ChunkStore store = ChunkStore::resume(path, job, &warnings);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find(truncated), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("truncated"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find(corrupt), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[1].find("CRC-32"), std::string::npos) << warnings[1];
  EXPECT_EQ(store.missing(), (std::vector<std::int64_t>{0, 2, 3, 4, 5}));
  EXPECT_EQ(store.get(1), bytesOf(64, 1));
}

TEST(ChunkStore, ResumeRefusesAForeignFile) {
  ScratchDir dir("chunk_store");
  const ToyJob job(params());
  const std::string path = dir.file("out.bin.chunks");
  ChunkStore::create(path, job);
  const std::string foreign = dir.write("out.bin.chunks/notes.txt", "mine");
  const auto error = errorOf([&] { ChunkStore::resume(path, job, nullptr); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), foreign);
  EXPECT_NE(std::string(error->what()).find("foreign"), std::string::npos) << error->what();
  EXPECT_TRUE(fs::exists(foreign));  // refused, not removed
}

TEST(ChunkStore, ResumeRefusesAChunkFileOfAnotherJob) {
  ScratchDir dir("chunk_store");
  const std::string mine = dir.file("a.chunks"), other = dir.file("b.chunks");
  ChunkStore::create(mine, ToyJob(params(1)));
  ChunkStore theirs = ChunkStore::create(other, ToyJob(params(2)));
  theirs.put(2, bytesOf(8, 0));
  fs::copy_file(theirs.chunkPath(2), fs::path(mine) / "chunk-0000000002.bin");
  const auto error = errorOf([&] { ChunkStore::resume(mine, ToyJob(params(1)), nullptr); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), (fs::path(mine) / "chunk-0000000002.bin").string());
  EXPECT_NE(std::string(error->what()).find("another job"), std::string::npos) << error->what();
}

TEST(ChunkStore, ResumeRefusesADirectoryThatIsNoStore) {
  ScratchDir dir("chunk_store");
  const std::string path = dir.file("out.bin.chunks");
  fs::create_directory(path);
  dir.write("out.bin.chunks/manifest", "my shopping list\n");
  const auto error = errorOf([&] { ChunkStore::resume(path, ToyJob(params()), nullptr); });
  ASSERT_TRUE(error);
  EXPECT_NE(std::string(error->what()).find("not the manifest"), std::string::npos) << error->what();
}

}  // namespace
}  // namespace cyclik::batch
