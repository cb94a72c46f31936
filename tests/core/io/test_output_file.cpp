// The one write path under faults: a full disk, a read-only disk, a FIFO, a device, a socket, a
// link to a device. Each failure keeps the old file, leaves no temporary behind and names the
// system's reason; a device or FIFO is written in place and never replaced by a regular file.
// Inputs: only regular files are read, a FIFO or a device refused at once.
#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <dirent.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "core/io/comparison_io.hpp"
#include "core/io/mission.hpp"
#include "core/io/output_file.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/run_csv.hpp"
#include "core/sim/run_summary.hpp"
#include "tests/support/small_disk.hpp"

namespace mpc {
namespace {


// Names in a folder but "filler": no temporary file may be left beside the output.
std::vector<std::string> entries(const std::string& folder) {
  std::vector<std::string> names;
  DIR* d = ::opendir(folder.c_str());
  while (d) {
    const dirent* e = ::readdir(d);
    if (!e) break;
    const std::string n = e->d_name;
    if (n != "." && n != ".." && n != "filler") names.push_back(n);
  }
  if (d) ::closedir(d);
  return names;
}

#define NEED_SMALL_DISK(disk)                              \
  mpctest::SmallDisk disk;                                 \
  if (!disk.mounted()) GTEST_SKIP() << disk.why();

const std::string kOld = "the old file, which must survive\n";
const std::string kNew(20000, 'n');  // bigger than what a full 64 KiB disk has left

TEST(OneWritePath, FullDiskKeepsTheOldFileAndSaysWhy) {
  NEED_SMALL_DISK(disk);
  const std::string path = disk.path("out.csv");
  std::string error;
  ASSERT_TRUE(writeFileAtomically(path, kOld, FileSync::Durable, &error)) << error;
  disk.fill();
  for (const FileSync sync : {FileSync::Durable, FileSync::Reproducible}) {
    EXPECT_FALSE(writeFileAtomically(path, kNew, sync, &error));
    EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_EQ(mpctest::readText(path), kOld);
    EXPECT_EQ(entries(disk.path("")), std::vector<std::string>{"out.csv"});
  }
  // A small file that fits in the page the old one frees is still refused: nothing was free.
  EXPECT_FALSE(writeFileAtomically(path, "x\n", FileSync::Durable, &error));
  EXPECT_EQ(mpctest::readText(path), kOld);
}

TEST(OneWritePath, EveryCoreWriterKeepsTheOldFileOnAFullDisk) {
  NEED_SMALL_DISK(disk);
  std::vector<SampleRecord> records(400);
  for (std::size_t i = 0; i < records.size(); ++i) records[i].t = 0.1 * static_cast<double>(i);
  const Scenario scenario = paperScenario();
  const std::string mission = exportPlan(scenario, {Vec3(0, 0, 2), Vec3(5, 0, 2)}, GeoPoint{47.4, 8.5, 488}, 0.05).text;
  struct Writer {
    const char* name;
    std::function<bool(const std::string&, std::string*)> write;
  };
  const std::vector<Writer> writers = {
      {"scenario", [&](const std::string& p, std::string* e) { return saveScenarioFile(scenario, p, e); }},
      {"run CSV", [&](const std::string& p, std::string* e) { return writeRunCsv(records, p, e); }},
      {"summary CSV",
       [&](const std::string& p, std::string* e) { return writeSummaryCsv({"run"}, {{{"a"}, RunSummary{}}}, p, e); }},
      {"mission", [&](const std::string& p, std::string* e) { return writeTextFile(mission + std::string(30000, ' '), p, e); }},
      {"comparison",
       [&](const std::string& p, std::string* e) { return saveComparisonFile({{"a", true, scenario}}, p, e); }},
  };
  for (const Writer& w : writers) {
    disk.empty();
    const std::string path = disk.path("file");
    std::string error;
    ASSERT_TRUE(writeFileAtomically(path, kOld, FileSync::Durable, &error)) << error;
    disk.fill();
    EXPECT_FALSE(w.write(path, &error)) << w.name;
    EXPECT_NE(error.find("No space left on device"), std::string::npos) << w.name << ": " << error;
    EXPECT_EQ(mpctest::readText(path), kOld) << w.name;
    EXPECT_EQ(entries(disk.path("")), std::vector<std::string>{"file"}) << w.name;
  }
}

TEST(OneWritePath, ReadOnlyDiskKeepsTheOldFileAndSaysWhy) {
  NEED_SMALL_DISK(disk);
  const std::string path = disk.path("out.csv");
  std::string error;
  ASSERT_TRUE(writeFileAtomically(path, kOld, FileSync::Durable, &error)) << error;
  if (!disk.makeReadOnly()) GTEST_SKIP() << "cannot remount the small disk read-only";
  EXPECT_FALSE(checkWritable(path, &error));
  EXPECT_NE(error.find("Read-only file system"), std::string::npos) << error;
  EXPECT_FALSE(writeFileAtomically(path, "new\n", FileSync::Durable, &error));
  EXPECT_NE(error.find("Read-only file system"), std::string::npos) << error;
  EXPECT_EQ(mpctest::readText(path), kOld);
  EXPECT_FALSE(saveScenarioFile(paperScenario(), disk.path("new.json"), &error));
  EXPECT_NE(error.find("Read-only file system"), std::string::npos) << error;
}

TEST(OneWritePath, ADeviceIsWrittenInPlaceNeverReplaced) {
  // A null device of our own: a regression replaces it, not the machine's /dev/null.
  const std::string device = testing::TempDir() + "/null-device";
  if (const std::string why = mpctest::makeNullDevice(device); !why.empty()) GTEST_SKIP() << why;
  std::string error;
  EXPECT_TRUE(checkWritable(device, &error)) << error;
  EXPECT_TRUE(writeFileAtomically(device, kNew, FileSync::Durable, &error)) << error;
  struct stat st {};
  ASSERT_EQ(::stat(device.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << device << " was replaced";
  // Through a link too: the link's target is the device, which stays one.
  const std::string link = testing::TempDir() + "/to-null";
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(device.c_str(), link.c_str()), 0);
  EXPECT_TRUE(writeFileAtomically(link, kNew, FileSync::Durable, &error)) << error;
  ASSERT_EQ(::stat(device.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  // A device that fails the write says why.
  const std::string full = testing::TempDir() + "/full-device";
  ASSERT_EQ(mpctest::makeNullDevice(full, true), "");
  EXPECT_FALSE(writeFileAtomically(full, kNew, FileSync::Durable, &error));
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  ASSERT_EQ(::stat(full.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ::unlink(full.c_str());
  ::unlink(link.c_str());
  ::unlink(device.c_str());
}

TEST(OneWritePath, AFifoIsWrittenInPlaceWhenReadAndRefusedAtOnceOtherwise) {
  const std::string fifo = testing::TempDir() + "/out.fifo";
  ASSERT_EQ(mpctest::makeFifo(fifo), "");
  std::string error;
  EXPECT_TRUE(checkWritable(fifo, &error)) << error;  // without opening it: no reader is told "end"
  EXPECT_FALSE(writeFileAtomically(fifo, kNew, FileSync::Durable, &error));  // nobody reads: not waited for
  EXPECT_NE(error.find("FIFO"), std::string::npos) << error;
  std::string got;
  std::thread reader([&] { got = mpctest::readText(fifo); });
  // The reader's open waits for a writer, ours for nothing: retried until the reader is there.
  bool written = false;
  for (int attempt = 0; attempt < 2000 && !written; ++attempt) {
    written = writeFileAtomically(fifo, kNew, FileSync::Durable, &error);
    if (!written) ::usleep(1000);
  }
  reader.join();
  EXPECT_TRUE(written) << error;
  EXPECT_EQ(got, kNew);
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // A reader that leaves early: the write fails with its reason, the program lives on.
  std::thread quitter([&] {
    std::ifstream in(fifo);
    char c;
    in.get(c);
  });
  std::string big(1 << 22, 'b');
  written = true;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    written = writeFileAtomically(fifo, big, FileSync::Durable, &error);
    if (error.find("nobody reads") == std::string::npos) break;
    ::usleep(1000);
  }
  quitter.join();
  EXPECT_FALSE(written);
  EXPECT_NE(error.find("Broken pipe"), std::string::npos) << error;
}

TEST(OneWritePath, ASocketIsRefusedNotReplaced) {
  const std::string path = testing::TempDir() + "/out.sock";
  ::unlink(path.c_str());
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  std::string error;
  EXPECT_FALSE(checkWritable(path, &error));
  EXPECT_NE(error.find("socket"), std::string::npos) << error;
  EXPECT_FALSE(writeFileAtomically(path, kNew, FileSync::Durable, &error));
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  ::close(s);
  ::unlink(path.c_str());
}

TEST(OnlyRegularInputs, AFifoOrADeviceIsRefusedByNameAtOnce) {
  const std::string fifo = testing::TempDir() + "/in.fifo";
  ASSERT_EQ(mpctest::makeFifo(fifo), "");
  for (const std::string& path : {fifo, std::string("/dev/zero")}) {
    const std::string kind = path == fifo ? "FIFO" : "character device";
    const ScenarioLoadResult scenario = loadScenarioFile(path);  // blocked for ever before the fix
    EXPECT_FALSE(scenario.ok);
    EXPECT_NE(scenario.error.find(kind), std::string::npos) << scenario.error;
    EXPECT_NE(scenario.error.find(path), std::string::npos) << scenario.error;
    const MissionImport mission = importMissionFile(path);
    EXPECT_FALSE(mission.ok);
    EXPECT_NE(mission.error.find(kind), std::string::npos) << mission.error;
    EXPECT_FALSE(loadComparisonFile(path).ok);
    std::vector<SampleRecord> records;
    std::string error;
    EXPECT_FALSE(readRunCsv(path, &records, &error));
    EXPECT_NE(error.find(kind), std::string::npos) << error;
  }
  EXPECT_FALSE(looksLikeMissionFile(fifo + ".txt"));
}

}  // namespace
}  // namespace mpc
