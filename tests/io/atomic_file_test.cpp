#include "ehs/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("ehs_io_test_" + std::string(name));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(AtomicFile, CommitRenamesOntoTarget) {
  const fs::path d = fresh_dir("commit");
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
  const fs::path d = fresh_dir("abandon");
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
  const fs::path d = fresh_dir("ensure") / "a" / "b";
  EXPECT_NO_THROW(ensure_writable_directory(d));
  EXPECT_TRUE(fs::is_directory(d));
  std::ofstream(d / "file") << "x";
  EXPECT_THROW(ensure_writable_directory(d / "file"), std::runtime_error);  // a file, not a dir
}

}  // namespace
}  // namespace ehs::io
