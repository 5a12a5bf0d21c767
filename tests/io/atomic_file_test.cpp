#include "ehs/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(AtomicFile, CommitRenamesOntoTarget) {
  const TempDir tmp;
  const fs::path& d = tmp.path();
  {
    AtomicFile f(d / "out.txt");
    f.write("hello ");
    EXPECT_FALSE(fs::exists(d / "out.txt"));  // nothing visible before commit
    f.write("world\n");
    f.commit();
  }
  EXPECT_EQ(slurp(d / "out.txt"), "hello world\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1);  // no temp left
}

TEST(AtomicFile, AbandonedFileLeavesNothingAndKeepsTheOldTarget) {
  const TempDir tmp;
  const fs::path& d = tmp.path();
  write_file_atomically(d / "out.txt", "old\n");
  {
    AtomicFile f(d / "out.txt");
    f.write("half-writ");
  }  // destroyed without commit, as when a run throws
  EXPECT_EQ(slurp(d / "out.txt"), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, UnwritableDirectoryIsReportedWithItsPath) {
  try {
    AtomicFile f("/nonexistent-ehs-dir/x.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-ehs-dir"), std::string::npos) << e.what();
  }
}

TEST(EnsureWritableDirectory, CreatesAndRejects) {
  const TempDir tmp;
  const fs::path d = tmp.path() / "a" / "b";
  EXPECT_NO_THROW(ensure_writable_directory(d));
  EXPECT_TRUE(fs::is_directory(d));
  std::ofstream(d / "file") << "x";
  EXPECT_THROW(ensure_writable_directory(d / "file"), std::runtime_error);  // a file, not a dir
}

}  // namespace
}  // namespace ehs::io
