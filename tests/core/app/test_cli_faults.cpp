// mpc-sim's every output under faults (a full disk, a read-only disk, a FIFO nobody reads, a
// device, a link to a device) and its inputs that are not regular files: exit 1 with the
// system's reason and the old file kept, a device never replaced, a FIFO refused at once.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "tests/core/app/cli_support.hpp"
#include "tests/support/small_disk.hpp"

using mpctest::Result;
using mpctest::run;
using mpctest::scenario;

namespace {


std::string windy() { return std::string(MPC_TEST_FIXTURES) + "/windy-paper.json"; }
std::string plan() { return std::string(MPC_TEST_FIXTURES) + "/missions/inclusion-polygon.plan"; }

// Every way mpc-sim writes a file, as the option that names it ("OUT" is replaced by the path).
struct Output {
  const char* what;
  std::string command;
};
std::vector<Output> everyOutput() {
  const std::string paper = scenario("paper-constraints.json");
  return {
      {"run CSV", paper + " --duration 3 --quiet --out OUT"},
      {"--compare", paper + " --duration 2 --quiet --compare none,penalty --out OUT"},
      {"--figure", paper + " --duration 2 --quiet --figure 2 --out OUT"},
      {"--sweep", paper + " --duration 2 --quiet --sweep position_mpc.k1=2:4:2 --out OUT"},
      {"--monte-carlo", windy() + " --duration 2 --quiet --monte-carlo 3 --out OUT"},
      {"--monte-carlo --shard", windy() + " --duration 2 --quiet --monte-carlo 4 --shard 1/2 --out OUT"},
      {"--export-plan", plan() + " --duration 2 --quiet --export-plan OUT"},
      {"--export-waypoints", plan() + " --duration 2 --quiet --export-waypoints OUT"},
  };
}

std::string with(std::string command, const std::string& path) {
  return command.replace(command.find("OUT"), 3, path);
}

const char* const kOld = "old file, kept\n";

}  // namespace

TEST(MpcSimFaults, EveryOutputOnAFullDiskExits1KeepsTheOldFileAndSaysWhy) {
  mpctest::SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  for (const Output& o : everyOutput()) {
    disk.empty();
    const std::string out = disk.path("out");
    std::ofstream(out) << kOld;
    disk.fill();
    const Result r = run(with(o.command, out));
    EXPECT_EQ(r.exitCode, 1) << o.what << ": " << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << o.what << ": " << r.output;
    EXPECT_EQ(mpctest::readText(out), kOld) << o.what;
  }
}

TEST(MpcSimFaults, EveryOutputOnAReadOnlyDiskExits1AndSaysWhy) {
  mpctest::SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const std::string out = disk.path("out");
  std::ofstream(out) << kOld;
  if (!disk.makeReadOnly()) GTEST_SKIP() << "cannot remount the small disk read-only";
  for (const Output& o : everyOutput()) {
    const Result r = run(with(o.command, out));
    EXPECT_EQ(r.exitCode, 1) << o.what << ": " << r.output;
    EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << o.what << ": " << r.output;
    EXPECT_EQ(mpctest::readText(out), kOld) << o.what;
  }
}

TEST(MpcSimFaults, ADeviceOrALinkToOneIsWrittenInPlaceNeverReplaced) {
  // A null device of our own: a regression replaces it, not the machine's /dev/null.
  const std::string device = testing::TempDir() + "/cli-null-device";
  if (const std::string why = mpctest::makeNullDevice(device); !why.empty()) GTEST_SKIP() << why;
  const std::string link = testing::TempDir() + "/cli-null-link";
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(device.c_str(), link.c_str()), 0);
  for (const Output& o : everyOutput()) {
    for (const std::string& out : {device, link}) {
      const Result r = run(with(o.command, out));
      EXPECT_EQ(r.exitCode, 0) << o.what << " to " << out << ": " << r.output;
      struct stat st {};
      ASSERT_EQ(::stat(device.c_str(), &st), 0);
      if (!S_ISCHR(st.st_mode)) mpctest::makeNullDevice(device);
      EXPECT_TRUE(S_ISCHR(st.st_mode)) << o.what << " to " << out << " replaced the device";
      ASSERT_EQ(::lstat(link.c_str(), &st), 0);
      EXPECT_TRUE(S_ISLNK(st.st_mode)) << o.what;
    }
  }
  const std::string fullDevice = testing::TempDir() + "/cli-full-device";
  ASSERT_EQ(mpctest::makeNullDevice(fullDevice, true), "");
  const Result full = run(scenario("paper-constraints.json") + " --duration 1 --quiet --out " + fullDevice);
  EXPECT_EQ(full.exitCode, 1) << full.output;
  EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
  ::unlink(fullDevice.c_str());
  ::unlink(link.c_str());
  ::unlink(device.c_str());
}

TEST(MpcSimFaults, AFifoNobodyReadsIsRefusedNotReplaced) {
  const std::string fifo = testing::TempDir() + "/out.fifo";
  ASSERT_EQ(mpctest::makeFifo(fifo), "");
  for (const Output& o : everyOutput()) {
    const Result r = run(with(o.command, fifo));  // waited for a reader for ever before the fix
    EXPECT_EQ(r.exitCode, 1) << o.what << ": " << r.output;
    EXPECT_NE(r.output.find("FIFO"), std::string::npos) << o.what << ": " << r.output;
    struct stat st {};
    ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
    ASSERT_TRUE(S_ISFIFO(st.st_mode)) << o.what << " replaced the FIFO";
  }
}

TEST(MpcSimFaults, AFifoOrADeviceAsInputIsRefusedByNameAtOnce) {
  const std::string fifo = testing::TempDir() + "/in.fifo";
  ASSERT_EQ(mpctest::makeFifo(fifo), "");
  for (const std::string& in : {fifo, std::string("/dev/zero")}) {
    const std::string kind = in == fifo ? "FIFO" : "character device";
    Result r = run(in + " --duration 1");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find(in + "\": it is a " + kind), std::string::npos) << r.output;
    r = run("--merge " + in + " --out " + testing::TempDir() + "/merged.csv");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find(kind), std::string::npos) << r.output;
  }
}
