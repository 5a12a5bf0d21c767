// A batch's checkpoint (ehs/io/checkpoint.hpp): a resume goes on from the rows it counts, and
// a batch refused leaves its output directory as it was.
#include "ehs/io/checkpoint.hpp"

#include <unistd.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.hpp"

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

const BatchIdentity kIdentity = {{"command", "test"}, {"seed", "5"}};
constexpr const char* kHeader = "run,value\n";
constexpr std::size_t kTotal = 10;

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

// A batch of kTotal rows killed after `done` of them were checkpointed.
void killed_batch(const fs::path& dir, std::size_t done) {
  RowCheckpoint c(dir, "rows.csv", kIdentity, kHeader, kTotal, false);
  for (std::size_t i = 0; i < done; ++i) {
    std::string row = std::to_string(i);
    row.append(",").append(std::to_string(i * i)).append("\n");
    c.append(row);
  }
  c.checkpoint(true);
  c.append("9");  // a row cut short by the kill, past the checkpoint
}

template <class E>
std::string refusal(const fs::path& dir, bool resume, const BatchIdentity& id = kIdentity) {
  try {
    RowCheckpoint c(dir, "rows.csv", id, kHeader, kTotal, resume);
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "not refused: " << dir;
  return "";
}

TEST(RowCheckpoint, AResumeGoesOnFromTheCheckpointedRows) {
  testing::TempDir tmp;
  killed_batch(tmp.path() / "out", 3);
  RowCheckpoint c(tmp.path() / "out", "rows.csv", kIdentity, kHeader, kTotal, true);
  EXPECT_EQ(c.resumed_rows(), 3U);
  c.append("3,9\n");
  c.checkpoint(true);
  EXPECT_EQ(get(c.rows_path()), "run,value\n0,0\n1,1\n2,4\n3,9\n");  // the cut row is gone
}

TEST(RowCheckpoint, AFreshStartCreatesTheDirectoryAndThoseAboveIt) {
  testing::TempDir tmp;
  RowCheckpoint c(tmp.path() / "a/b/c", "rows.csv", kIdentity, kHeader, kTotal, false);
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

TEST(RowCheckpoint, ABatchKilledAfterItsLastRowResumesWithNothingLeftToRun) {
  testing::TempDir tmp;
  killed_batch(tmp.path() / "out", kTotal);
  RowCheckpoint c(tmp.path() / "out", "rows.csv", kIdentity, kHeader, kTotal, true);
  EXPECT_EQ(c.resumed_rows(), kTotal);
}

// A checkpoint changed after ehsctl wrote it, in each way a resume must refuse: the refusal
// names what is wrong, and the directory (its finished rows) is left as it was.
struct Tampering {
  const char* what;
  std::function<void(const fs::path& partial)> edit;
  const char* says;
};

void edit_json(const fs::path& partial, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(get(partial / "checkpoint.json"));
  edit(j);
  put(partial / "checkpoint.json", j.dump(2));
}

const std::vector<Tampering>& tamperings() {
  static const std::vector<Tampering> t = {
      {"a finished row edited in place",
       [](const fs::path& d) { put(d / "rows.csv", "run,value\n0,0\n1,7\n2,4\n9"); },
       "rows.csv: its first 22 bytes, the finished rows, hash to"},
      {"the header edited", [](const fs::path& d) { put(d / "rows.csv", "run,other\n0,0\n1,1\n2,4\n9"); },
       "rows.csv begins with the header 'run,other', and this batch writes 'run,value'"},
      {"rows_hash edited", [](const fs::path& d) { edit_json(d, [](auto& j) { j["rows_hash"] = "0123456789abcdef"; }); },
       "\"rows_hash\": \"0123456789abcdef\": the rows were changed after ehsctl wrote them"},
      {"rows_hash not hex", [](const fs::path& d) { edit_json(d, [](auto& j) { j["rows_hash"] = "xyz"; }); },
       "\"rows_hash\" is \"xyz\"; expected the hash of the finished rows, 16 hex digits"},
      {"version 3", [](const fs::path& d) { edit_json(d, [](auto& j) { j["version"] = 3; }); },
       "checkpoint.json: \"version\" is 3; expected 2"},
      {"version 1", [](const fs::path& d) { edit_json(d, [](auto& j) { j["version"] = 1; }); },
       "checkpoint.json: \"version\" is 1; expected 2"},
      {"version as text", [](const fs::path& d) { edit_json(d, [](auto& j) { j["version"] = "2"; }); },
       "\"version\" is \"2\"; expected 2"},
      {"no version", [](const fs::path& d) { edit_json(d, [](auto& j) { j.erase("version"); }); },
       "checkpoint.json: \"version\" is missing"},
      {"more rows than the batch has", [](const fs::path& d) { edit_json(d, [](auto& j) { j["rows"] = 4000; }); },
       "\"rows\" is 4000; expected the number of finished rows, a whole number from 0 to the batch's 10"},
      {"negative rows", [](const fs::path& d) { edit_json(d, [](auto& j) { j["rows"] = -1; }); }, "\"rows\" is -1"},
      {"fewer rows than the file holds", [](const fs::path& d) { edit_json(d, [](auto& j) { j["rows"] = 2; }); },
       "its first 22 bytes hold 3 rows after the header, and "},
      {"a count of bytes that ends inside a row",
       [](const fs::path& d) {
         edit_json(d, [](auto& j) {
           j["bytes"] = 20;
           j["rows_hash"] = text_hash(std::string("run,value\n0,0\n1,1\n2,4\n9").substr(0, 20));
         });
       },
       "its first 20 bytes hold 2 rows after the header and the start of another, and "},
      {"more bytes than the file holds", [](const fs::path& d) { edit_json(d, [](auto& j) { j["bytes"] = 1000; }); },
       "rows.csv holds 23 bytes, fewer than the 1000 of finished rows"},
      {"bytes as text", [](const fs::path& d) { edit_json(d, [](auto& j) { j["bytes"] = "22"; }); },
       "\"bytes\" is \"22\"; expected the length of the finished rows"},
      {"identity not an object", [](const fs::path& d) { edit_json(d, [](auto& j) { j["identity"] = 5; }); },
       "\"identity\" is 5; expected an object"},
      {"truncated JSON",
       [](const fs::path& d) {
         const std::string text = get(d / "checkpoint.json");
         put(d / "checkpoint.json", text.substr(0, text.size() / 2));
       },
       "checkpoint.json is not a checkpoint ehsctl wrote: it does not read as JSON"},
      {"an empty checkpoint.json", [](const fs::path& d) { put(d / "checkpoint.json", ""); },
       "it does not read as JSON"},
      {"JSON that is not an object", [](const fs::path& d) { put(d / "checkpoint.json", "[1, 2]"); },
       "it is [1,2], not a JSON object"},
      {"checkpoint.json a directory",
       [](const fs::path& d) {
         fs::remove(d / "checkpoint.json");
         fs::create_directory(d / "checkpoint.json");
       },
       "checkpoint.json is a directory, not the checkpoint ehsctl wrote"},
      {"the rows file cut short", [](const fs::path& d) { fs::resize_file(d / "rows.csv", 15); },
       "rows.csv holds 15 bytes, fewer than the 22 of finished rows that"},
      {"the rows file missing", [](const fs::path& d) { fs::remove(d / "rows.csv"); },
       "rows.csv is missing, and "},
      {"the rows file a directory",
       [](const fs::path& d) {
         fs::remove(d / "rows.csv");
         fs::create_directory(d / "rows.csv");
       },
       "rows.csv is a directory, not the rows file ehsctl wrote"},
      {"the rows file a symbolic link",
       [](const fs::path& d) {
         fs::rename(d / "rows.csv", d.parent_path().parent_path() / "elsewhere.csv");
         fs::create_symlink(d.parent_path().parent_path() / "elsewhere.csv", d / "rows.csv");
       },
       "rows.csv is a symbolic link, not the rows file ehsctl wrote"},
      {"the partial directory a symbolic link",
       [](const fs::path& d) {
         fs::rename(d, d.parent_path().parent_path() / "elsewhere");
         fs::create_directory_symlink(d.parent_path().parent_path() / "elsewhere", d);
       },
       ".ehsctl-partial is a symbolic link, not the directory ehsctl keeps a batch's checkpoint in"},
  };
  return t;
}

TEST(RowCheckpoint, ACheckpointChangedAfterItWasWrittenIsRefusedAndLeftAsItWas) {
  for (const auto& t : tamperings()) {
    SCOPED_TRACE(t.what);
    testing::TempDir tmp;
    const fs::path dir = tmp.path() / "out";
    killed_batch(dir, 3);
    t.edit(dir / kPartialDirName);
    const auto before = state(tmp.path());
    const std::string what = refusal<CheckpointMismatch>(dir, true);
    EXPECT_NE(what.find(t.says), std::string::npos) << what;
    EXPECT_NE(what.find("--resume " + dir.string() + ": "), std::string::npos) << what;
    EXPECT_EQ(state(tmp.path()), before);
  }
}

TEST(RowCheckpoint, AFreshStartReplacesACheckpointThatDoesNotRead) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  killed_batch(dir, 3);
  fs::remove(dir / kPartialDirName / "checkpoint.json");
  fs::create_directory(dir / kPartialDirName / "checkpoint.json");
  RowCheckpoint c(dir, "rows.csv", kIdentity, kHeader, kTotal, false);
  EXPECT_EQ(c.replaced_rows(), 0U);
  EXPECT_EQ(get(c.rows_path()), kHeader);
}

TEST(DirectoryLock, ASecondBatchInADirectoryBeingWrittenIsRefusedNamingTheFirst) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  killed_batch(dir, 2);
  {
    RowCheckpoint first(dir, "rows.csv", kIdentity, kHeader, kTotal, true);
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
  RowCheckpoint again(dir, "rows.csv", kIdentity, kHeader, kTotal, true);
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
    RowCheckpoint c(dir, "rows.csv", kIdentity, kHeader, kTotal, true);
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
