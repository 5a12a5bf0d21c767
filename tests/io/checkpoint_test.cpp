// A batch's checkpoint (ehs/io/checkpoint.hpp): a resume goes on from the rows it counts, and
// a batch refused leaves its output directory as it was.
#include "ehs/io/checkpoint.hpp"

#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

const BatchIdentity kIdentity = {{"command", "test"}, {"seed", "5"}};
constexpr const char* kHeader = "run,value\n";

std::string get(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Every path under `dir` with its contents ("" for a directory): what "as it was" compares.
std::map<std::string, std::string> state(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).string();
    out[rel] = e.is_symlink() ? "-> " + fs::read_symlink(e.path()).string() : e.is_regular_file() ? get(e.path()) : "";
  }
  return out;
}

// A batch of `total` rows killed after `done` of them were checkpointed.
void killed_batch(const fs::path& dir, std::size_t done) {
  RowCheckpoint c(dir, "rows.csv", kIdentity, kHeader, false);
  for (std::size_t i = 0; i < done; ++i) c.append(std::to_string(i) + "," + std::to_string(i * i) + "\n");
  c.checkpoint(true);
  c.append("9");  // a row cut short by the kill, past the checkpoint
}

template <class E>
std::string refusal(const fs::path& dir, bool resume, const BatchIdentity& id = kIdentity) {
  try {
    RowCheckpoint c(dir, "rows.csv", id, kHeader, resume);
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "not refused: " << dir;
  return "";
}

TEST(RowCheckpoint, AResumeGoesOnFromTheCheckpointedRows) {
  testing::TempDir tmp;
  killed_batch(tmp.path() / "out", 3);
  RowCheckpoint c(tmp.path() / "out", "rows.csv", kIdentity, kHeader, true);
  EXPECT_EQ(c.resumed_rows(), 3U);
  c.append("3,9\n");
  c.checkpoint(true);
  EXPECT_EQ(get(c.rows_path()), "run,value\n0,0\n1,1\n2,4\n3,9\n");  // the cut row is gone
}

TEST(RowCheckpoint, AFreshStartCreatesTheDirectoryAndThoseAboveIt) {
  testing::TempDir tmp;
  RowCheckpoint c(tmp.path() / "a/b/c", "rows.csv", kIdentity, kHeader, false);
  EXPECT_EQ(get(c.rows_path()), kHeader);
}

TEST(RowCheckpoint, AResumeOfAMissingDirectoryIsRefusedAndCreatesNothing) {
  testing::TempDir tmp;
  const std::string what = refusal<CheckpointMismatch>(tmp.path() / "nx/deep/x", true);
  EXPECT_NE(what.find("no such directory"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(tmp.path() / "nx"));
}

TEST(RowCheckpoint, AnOutputPathThatIsAFileIsRefusedAndLeftAsItWas) {
  testing::TempDir tmp;
  put(tmp.path() / "f", "mine");
  for (const bool resume : {false, true}) {
    const std::string what = refusal<OutputDirUnusable>(tmp.path() / "f", resume);
    EXPECT_NE(what.find("it is a file, not a directory"), std::string::npos) << what;
    EXPECT_EQ(get(tmp.path() / "f"), "mine");
  }
  // Below a file: cannot be created, and nothing is.
  const std::string what = refusal<OutputDirUnusable>(tmp.path() / "f/sub", false);
  EXPECT_NE(what.find("cannot create"), std::string::npos) << what;
  EXPECT_EQ(state(tmp.path()), (std::map<std::string, std::string>{{"f", "mine"}}));
}

TEST(RowCheckpoint, AResumeOfAnotherBatchIsRefusedAndLeavesTheDirectoryAsItWas) {
  testing::TempDir tmp;
  killed_batch(tmp.path() / "out", 2);
  const auto before = state(tmp.path());
  const std::string what = refusal<CheckpointMismatch>(tmp.path() / "out", true, {{"command", "test"}, {"seed", "6"}});
  EXPECT_NE(what.find("seed: the checkpoint's batch has 5, this one 6"), std::string::npos) << what;
  EXPECT_EQ(state(tmp.path()), before);
}

TEST(RowCheckpoint, AResumeWithoutACheckpointIsRefused) {
  testing::TempDir tmp;
  fs::create_directory(tmp.path() / "out");
  const std::string what = refusal<CheckpointMismatch>(tmp.path() / "out", true);
  EXPECT_NE(what.find("no checkpoint"), std::string::npos) << what;
  EXPECT_TRUE(fs::is_empty(tmp.path() / "out"));
}

TEST(DirectoryLock, ASecondBatchInADirectoryBeingWrittenIsRefusedNamingTheFirst) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  killed_batch(dir, 2);
  {
    RowCheckpoint first(dir, "rows.csv", kIdentity, kHeader, true);
    const auto before = state(tmp.path());
    const std::string who = "another ehsctl (pid " + std::to_string(::getpid()) + ") is writing " + dir.string();
    for (const bool resume : {true, false}) {
      const std::string what = refusal<DirectoryLocked>(dir, resume);
      EXPECT_NE(what.find(who), std::string::npos) << what;
      EXPECT_EQ(state(tmp.path()), before);  // the rows and the lock are the first batch's
    }
    first.append("2,4\n");
    first.checkpoint(true);
  }
  EXPECT_FALSE(fs::exists(dir / kLockFileName));  // gone with the batch
  RowCheckpoint again(dir, "rows.csv", kIdentity, kHeader, true);
  EXPECT_EQ(again.resumed_rows(), 3U);
}

TEST(DirectoryLock, ALockFileLeftByAKilledBatchIsTakenAndARefusalLeavesIt) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  killed_batch(dir, 2);
  put(dir / kLockFileName, "999999999 elsewhere\n");  // its holder was killed: nobody holds it
  const auto before = state(tmp.path());
  refusal<CheckpointMismatch>(dir, true, {{"command", "test"}, {"seed", "6"}});
  EXPECT_EQ(state(tmp.path()), before);
  {
    RowCheckpoint c(dir, "rows.csv", kIdentity, kHeader, true);
    EXPECT_EQ(get(dir / kLockFileName).substr(0, std::to_string(::getpid()).size() + 1),
              std::to_string(::getpid()) + " ");
  }
  EXPECT_FALSE(fs::exists(dir / kLockFileName));
}

TEST(DirectoryLock, ALockFileThatIsASymbolicLinkIsRefused) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  fs::create_directory(dir);
  put(tmp.path() / "elsewhere", "mine");
  fs::create_symlink(tmp.path() / "elsewhere", dir / kLockFileName);
  const std::string what = refusal<OutputDirUnusable>(dir, false);
  EXPECT_NE(what.find("it is a symbolic link"), std::string::npos) << what;
  EXPECT_EQ(get(tmp.path() / "elsewhere"), "mine");
  EXPECT_TRUE(fs::is_symlink(dir / kLockFileName));
}

}  // namespace
}  // namespace ehs::io
