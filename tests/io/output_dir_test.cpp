// A command's files land together or not at all, and a new set removes what the previous
// one wrote and this one does not (ehs/io/output_dir.hpp).
#include "ehs/io/output_dir.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ehs/io/gnuplot.hpp"
#include "temp_dir.hpp"

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
std::string get(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(OutputDir, ASetReplacesThePreviousOneAndRemovesWhatItNoLongerWrites) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  {
    OutputDir o(dir);
    put(o.stage() / "summary.json", "1");
    put(o.stage() / "fig1.png", "old figure");
    put(o.stage() / "pid/timeseries.csv", "pid");
    EXPECT_FALSE(fs::exists(dir / "summary.json"));  // nothing is visible before commit()
    o.commit();
  }
  put(dir / "notes.txt", "the user's own file");
  {
    OutputDir o(dir);
    put(o.stage() / "summary.json", "2");
    o.commit();
    EXPECT_EQ(o.files(), std::vector<std::string>{"summary.json"});
  }
  EXPECT_EQ(get(dir / "summary.json"), "2");
  EXPECT_FALSE(fs::exists(dir / "fig1.png"));  // the old figure went with its set
  EXPECT_FALSE(fs::exists(dir / "pid"));       // and so did the emptied controller folder
  EXPECT_EQ(get(dir / "notes.txt"), "the user's own file");
  // Nothing of the staging is left.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().rfind(".ehsctl-stage", 0), std::string::npos) << e.path();
  }
}

TEST(OutputDir, AFailedMovePutsThePreviousSetBack) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  {
    OutputDir o(dir);
    put(o.stage() / "a.csv", "old a");
    put(o.stage() / "b.json", "old b");
    o.commit();
  }
  fs::create_directories(dir / "c.txt");  // a directory where the new set has a file: its move fails
  {
    OutputDir o(dir);
    put(o.stage() / "a.csv", "new a");
    put(o.stage() / "b.json", "new b");
    put(o.stage() / "c.txt", "new c");
    EXPECT_THROW(o.commit(), std::runtime_error);
  }
  EXPECT_EQ(get(dir / "a.csv"), "old a");  // moved in first, then put back
  EXPECT_EQ(get(dir / "b.json"), "old b");
  EXPECT_TRUE(fs::is_directory(dir / "c.txt"));
}

TEST(OutputDir, AnUncommittedSetLeavesNothing) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  {
    OutputDir o(tmp.path() / "made" / "deep" / "out");
    put(o.stage() / "runs.csv", "half a batch");
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "made"));  // the folders it made go with it
  {
    OutputDir o(dir);
    put(o.stage() / "runs.csv", "interrupted");
    (void)abandon_uncommitted_outputs();
  }
  EXPECT_FALSE(fs::exists(dir));
  fs::create_directories(dir);
  {
    OutputDir o(dir);
    put(o.stage() / "runs.csv", "half a batch");
  }
  EXPECT_TRUE(fs::is_empty(dir));  // a folder that was there stays
  {
    OutputDir o(dir);
    put(o.stage() / "runs.csv", "interrupted");
    const auto targets = abandon_uncommitted_outputs();
    ASSERT_EQ(targets.size(), 1u);
    EXPECT_EQ(targets.front(), dir);
    EXPECT_FALSE(fs::exists(o.stage()));
    EXPECT_THROW(o.commit(), std::runtime_error);  // after an interruption nothing commits
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// gnuplot exits 0 on a full disk and leaves figures cut short: they must be seen as such.
TEST(Figures, ACutShortPngOrSvgIsAProblem) {
  testing::TempDir tmp;
  const std::string sig("\x89PNG\r\n\x1a\n", 8);
  const std::string iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  put(tmp.path() / "ok.png", sig + "some chunks" + iend);
  put(tmp.path() / "cut.png", sig + "some chu");
  put(tmp.path() / "empty.png", "");
  put(tmp.path() / ".f.png.part", sig + "x");
  put(tmp.path() / "ok.svg", "<svg>...</svg>\n");
  put(tmp.path() / "cut.svg", "<svg><path d='M 0 0 L");
  EXPECT_EQ(figure_problem(tmp.path() / "ok.png"), "");
  EXPECT_NE(figure_problem(tmp.path() / "cut.png"), "");
  EXPECT_NE(figure_problem(tmp.path() / "empty.png"), "");
  EXPECT_NE(figure_problem(tmp.path() / ".f.png.part"), "");
  EXPECT_NE(figure_problem(tmp.path() / "missing.png"), "");
  EXPECT_EQ(figure_problem(tmp.path() / "ok.svg"), "");
  EXPECT_NE(figure_problem(tmp.path() / "cut.svg"), "");
}

}  // namespace
}  // namespace ehs::io
