// AtomicFile: a file appears whole or not at all, whatever happens to its writer; a killed
// writer's temporary is told from a live one's and removed by the next start.
#include "sim/io/text_io.hpp"

#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

namespace armtwin::sim::io {
namespace {

namespace fs = std::filesystem;
using test::read_test_file;
using test::test_dir;

bool exists(const std::string& p) {
  return fs::exists(fs::symlink_status(p));
}

// A writer killed mid-file: a child process opens an AtomicFile on `path`, writes `text`, flushes
// it and tells the parent, which kills it with SIGKILL (no destructor, no atexit).
void write_and_get_killed(const std::string& path, const std::string& text) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    AtomicFile f(path);
    f.write(text);
    std::fflush(f.get());
    const char ok = 1;
    (void)!::write(ready[1], &ok, 1);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);
  ::close(ready[0]);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
}

TEST(AtomicFile, GivenAWriterDestroyedWithoutCommitThenNeitherTheFileNorItsTemporaryExists) {
  // GIVEN a writer of a file that did not exist, with bytes written
  const std::string path = (test_dir("io", true) / "metrics.json").string();
  {
    AtomicFile f(path);
    f.write("{\"half\": ");
    // THEN while it writes only the temporary exists
    EXPECT_TRUE(exists(temporary_path(path)));
    EXPECT_FALSE(exists(path));
  }  // WHEN it is destroyed without commit (an exception unwound the run)
  // THEN nothing is left
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(temporary_path(path)));
  EXPECT_TRUE(fs::is_empty(test_dir("io")));
}

TEST(AtomicFile, GivenAnEarlierFileWhenAWriterIsDestroyedWithoutCommitThenTheEarlierFileStays) {
  const std::string path = (test_dir("io", true) / "series.csv").string();
  { std::ofstream(path) << "earlier output\n"; }
  {
    AtomicFile f(path);
    f.write("t_s,new");
  }
  EXPECT_EQ(read_test_file(path), "earlier output\n");
  EXPECT_FALSE(exists(temporary_path(path)));
}

TEST(AtomicFile, GivenALongerEarlierFileWhenCommittedThenTheNewBytesReplaceItWhole) {
  // GIVEN an earlier file longer than the new one, and a reader that opened it before
  const std::string path = (test_dir("io", true) / "truth.csv").string();
  const std::string earlier(10000, 'o');
  { std::ofstream(path) << earlier; }
  std::ifstream reader(path, std::ios::binary);
  // WHEN a writer writes a shorter file, binary bytes included
  const std::string text = std::string("k,t_ns\n0,0\n") + '\0' + "\xff\r\n";
  AtomicFile f(path);
  f.write(text);
  // THEN until the commit the path still holds the earlier file, whole
  EXPECT_EQ(read_test_file(path), earlier);
  f.commit();
  // THEN after it exactly the new bytes (nothing of the earlier tail), no temporary
  EXPECT_EQ(read_test_file(path), text);
  EXPECT_FALSE(exists(temporary_path(path)));
  // THEN the reader that opened the earlier file still reads it whole (the rename replaced the
  // name, not the bytes)
  std::string seen((std::istreambuf_iterator<char>(reader)), std::istreambuf_iterator<char>());
  EXPECT_EQ(seen, earlier);
  // THEN a second commit changes nothing and a write after it is refused
  f.commit();
  EXPECT_EQ(read_test_file(path), text);
  EXPECT_THROW(f.write("more"), std::logic_error);
}

TEST(AtomicFile, GivenAStreamedFileThroughItsFileHandleWhenCommittedThenAllRowsArrive) {
  const std::string path = (test_dir("io", true) / "sub" / "dir" / "rows.csv").string();
  std::string expected;
  {
    AtomicFile f(path);  // creates the parent directories
    for (int k = 0; k < 100000; ++k) {
      std::fprintf(f.get(), "%d,%d\n", k, 3 * k);
      expected += std::to_string(k) + "," + std::to_string(3 * k) + "\n";
    }
    f.commit();
  }
  EXPECT_EQ(read_test_file(path), expected);
}

TEST(AtomicFile, GivenAnotherProcessWritingTheTemporaryWhenCommittedThenItsBytesAreTheFile) {
  // GIVEN an AtomicFile whose bytes another process writes (as ffmpeg writes a video), by name
  const std::string path = (test_dir("io", true) / "render.mp4").string();
  AtomicFile f(path);
  const std::string cmd = "printf 'frames' > '" + f.tmp_path() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(exists(path));
  // WHEN committed THEN the file holds what that process wrote
  f.commit();
  EXPECT_EQ(read_test_file(path), "frames");
  EXPECT_FALSE(exists(temporary_path(path)));
}

TEST(AtomicFile, GivenAKilledWritersTemporaryWhenTheNextRunStartsThenItIsRemoved) {
  // GIVEN an output directory where a run was killed while writing series.csv, beside an
  // earlier metrics.json and a file of the user's that is no temporary
  const fs::path dir = test_dir("io", true);
  const std::string series = (dir / "series.csv").string();
  write_and_get_killed(series, "t_s,ua_true_roll_deg\n0.000,1.0\n");
  ASSERT_TRUE(exists(temporary_path(series)));
  { std::ofstream(dir / "metrics.json") << "{}\n"; }
  { std::ofstream(dir / "notes.txt") << "mine\n"; }
  // ... and a temporary one level down (not this directory's)
  fs::create_directories(dir / "render");
  { std::ofstream(dir / "render" / "render.mp4.tmp") << "x"; }
  // WHEN the next run prepares the directory
  prepare_output_dir(dir.string());
  // THEN the killed writer's temporary is gone, everything else stays
  EXPECT_FALSE(exists(temporary_path(series)));
  EXPECT_EQ(read_test_file((dir / "metrics.json").string()), "{}\n");
  EXPECT_EQ(read_test_file((dir / "notes.txt").string()), "mine\n");
  EXPECT_TRUE(exists((dir / "render" / "render.mp4.tmp").string()));
}

TEST(AtomicFile, GivenALiveWritersTemporaryWhenAnotherStartCleansTheDirectoryThenItStays) {
  // GIVEN a live writer in the directory and a stale temporary beside it
  const fs::path dir = test_dir("io", true);
  const std::string live = (dir / "truth.csv").string();
  AtomicFile writer(live);
  writer.write("k,t_ns\n");
  { std::ofstream(dir / "stale.csv.tmp") << "left by an older run"; }
  // WHEN the stale temporaries are removed
  const int removed = remove_stale_temporaries(dir.string());
  // THEN only the stale one goes; the live writer still commits its file
  EXPECT_EQ(removed, 1);
  EXPECT_FALSE(exists((dir / "stale.csv.tmp").string()));
  EXPECT_TRUE(exists(writer.tmp_path()));
  writer.write("0,0\n");
  writer.commit();
  EXPECT_EQ(read_test_file(live), "k,t_ns\n0,0\n");
}

TEST(AtomicFile, GivenADirectoryThatDoesNotExistWhenCleanedThenNothingHappens) {
  const fs::path dir = test_dir("io", true) / "never_made";
  EXPECT_EQ(remove_stale_temporaries(dir.string()), 0);
  EXPECT_FALSE(exists(dir.string()));
}

TEST(AtomicFile, GivenTwoWritersOfOneOutputAtOnceThenTheSecondIsRefusedAndTheFirstCommits) {
  // GIVEN a writer of a file
  const std::string path = (test_dir("io", true) / "series.csv").string();
  AtomicFile first(path);
  first.write("first\n");
  // WHEN a second writer of the same file starts while the first is live
  // THEN it is refused with the file's name (instead of both writing one temporary)
  try {
    AtomicFile second(path);
    ADD_FAILURE() << "a second writer of a live output was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(temporary_path(path)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another process is writing"), std::string::npos);
  }
  // THEN the first still commits its bytes, and a writer after it writes the file again
  first.commit();
  EXPECT_EQ(read_test_file(path), "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read_test_file(path), "second\n");
}

TEST(AtomicFile, GivenACopyWhenTheSourceIsBinaryThenTheBytesAreTheSame) {
  const fs::path dir = test_dir("io", true);
  const std::string from = (dir / "a.bin").string(), to = (dir / "b.bin").string();
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  { std::ofstream(from, std::ios::binary) << bytes; }
  copy_file_atomically(from, to);
  EXPECT_EQ(read_test_file(to), bytes);
}

TEST(ReadWholeFile, GivenABinaryFileWhenReadThenEveryByteComesBackAndAMissingFileReadsAsNothing) {
  // GIVEN every byte value, a NUL and a "\r\n" among them, in a file
  const fs::path dir = test_dir("io", true);
  const std::string path = (dir / "all.bin").string();
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  bytes += "\r\n";
  { std::ofstream(path, std::ios::binary) << bytes; }
  // WHEN it is read whole, and a file that does not exist is read
  const std::optional<std::string> read = read_whole_file(path);
  const std::optional<std::string> missing = read_whole_file((dir / "none.bin").string());
  // THEN the first gives the 258 bytes unchanged, the second nothing (not an empty text)
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->size(), 258u);
  EXPECT_EQ(*read, bytes);
  EXPECT_FALSE(missing.has_value());
}

}  // namespace
}  // namespace armtwin::sim::io
