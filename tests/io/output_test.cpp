// Tests of io/output.h: an output that is an input (or another output) is
// refused before anything is written, however it is spelled; a run's outputs
// appear all together or not at all; symlinks are written through and kept;
// special files (/dev/null, a FIFO) are written in place, not replaced;
// temporaries have short names, so any legal output name works.
#include "tetratree/io/output.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tetratree/error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace tetratree {
namespace {

using test::slurp;

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(OutputSet, RefusesAnInputHoweverSpelled) {
  const std::string dir = test::scratch_dir("output_refuse_input");
  const std::string in = dir + "/in.off";
  std::ofstream(in) << "OFF\n";
  fs::create_symlink(in, dir + "/link.off");
  fs::create_hard_link(in, dir + "/hard.off");
  for (const std::string& out : {in, dir + "/./in.off", dir + "/../" + fs::path(dir).filename().string() + "/in.off",
                                dir + "/link.off", dir + "/hard.off"}) {
    SCOPED_TRACE(out);
    OutputSet set;
    set.add_input(in);
    EXPECT_THROW(set.add_output(out), UsageError);
  }
  EXPECT_EQ(slurp(in), "OFF\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"hard.off", "in.off", "link.off"}));
}

TEST(OutputSet, RefusesTwoOutputsOfOneFile) {
  const std::string dir = test::scratch_dir("output_refuse_twice");
  OutputSet set;
  set.add_output(dir + "/a.ply");
  EXPECT_THROW(set.add_output(dir + "/./a.ply"), UsageError);  // not yet existing, spelled differently
  const std::string cwd = fs::current_path().string();
  fs::current_path(dir);
  EXPECT_THROW(set.add_output("a.ply"), UsageError);  // relative
  fs::current_path(cwd);
  // One character device twice is allowed (nothing of it can be lost).
  OutputSet devices;
  devices.add_output("/dev/null");
  EXPECT_NO_THROW(devices.add_output("/dev/null"));
}

TEST(OutputSet, OutputsAppearAllTogetherOrNotAtAll) {
  const std::string dir = test::scratch_dir("output_all_or_nothing");
  {
    OutputSet set;
    set.add_output(dir + "/a.ply");
    set.add_output(dir + "/b.json");
    write_text_file(set.path(dir + "/a.ply"), "first");
    EXPECT_TRUE(entries(dir).size() == 2);  // the two temporaries, no output yet
    for (const auto& n : entries(dir)) EXPECT_EQ(n.rfind(".tt-", 0), 0u) << n;
    // b.json is never written: the run fails, the set is dropped uncommitted.
  }
  EXPECT_TRUE(entries(dir).empty());
  {
    OutputSet set;
    set.add_output(dir + "/a.ply");
    set.add_output(dir + "/b.json");
    write_text_file(set.path(dir + "/a.ply"), "first");
    write_text_file(set.path(dir + "/b.json"), "second");
    set.commit();
  }
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.ply", "b.json"}));
  EXPECT_EQ(slurp(dir + "/a.ply"), "first");
  EXPECT_EQ(slurp(dir + "/b.json"), "second");
}

TEST(OutputSet, DirectoryTargetRefusedBeforeAnyWork) {
  const std::string dir = test::scratch_dir("output_dir_target");
  fs::create_directory(dir + "/sub");
  OutputSet set;
  set.add_output(dir + "/a.ply");
  EXPECT_THROW(set.add_output(dir + "/sub"), OutputError);
}

TEST(AtomicFile, SymlinkIsWrittenThroughAndKept) {
  const std::string dir = test::scratch_dir("output_symlink");
  fs::create_directory(dir + "/real");
  std::ofstream(dir + "/real/target.txt") << "old";
  fs::create_symlink("real/target.txt", dir + "/link.txt");
  fs::create_symlink("real/new.txt", dir + "/dangling.txt");
  write_text_file(dir + "/link.txt", "new");
  write_text_file(dir + "/dangling.txt", "created");
  EXPECT_TRUE(fs::is_symlink(dir + "/link.txt"));
  EXPECT_TRUE(fs::is_symlink(dir + "/dangling.txt"));
  EXPECT_EQ(slurp(dir + "/real/target.txt"), "new");
  EXPECT_EQ(slurp(dir + "/real/new.txt"), "created");
  EXPECT_EQ(entries(dir + "/real"), (std::vector<std::string>{"new.txt", "target.txt"}));  // temporaries gone
}

TEST(AtomicFile, DevNullStaysACharacterDevice) {
  write_text_file("/dev/null", "nothing");
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(AtomicFile, FifoReaderReceivesTheData) {
  const std::string dir = test::scratch_dir("output_fifo");
  const std::string fifo = dir + "/pipe.ply";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  OutputSet set;
  set.add_output(fifo);
  set.add_output(dir + "/other.txt");
  write_text_file(set.path(fifo), "through the pipe");
  write_text_file(set.path(dir + "/other.txt"), "regular");
  set.commit();
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  struct stat st;
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(AtomicFile, LongestLegalNameWorks) {
  const std::string dir = test::scratch_dir("output_long_name");
  const std::string name(255 - 4, 'n');  // NAME_MAX with the extension
  write_text_file(dir + "/" + name + ".ply", "long");
  EXPECT_EQ(slurp(dir + "/" + name + ".ply"), "long");
}

}  // namespace
}  // namespace tetratree
