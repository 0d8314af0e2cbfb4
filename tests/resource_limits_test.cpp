// What a run may take from the machine: files read up to a limit (a device never ends), the
// memory the process's control group leaves (cgroup v1 and v2 trees laid out in a folder),
// and the warning for frames that will not fit on the disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/available_memory.hpp"
#include "base/human_bytes.hpp"
#include "base/read_file.hpp"
#include "io/disk_space.hpp"

namespace buoy {
namespace {

namespace fs = std::filesystem;

// A folder laid out like / for the files available_memory_under reads.
struct FakeRoot {
    fs::path root =
        fs::temp_directory_path() /
        ("buoy_fake_root_" +
         std::to_string(::testing::UnitTest::GetInstance()->current_test_info()->line()));
    FakeRoot() {
        fs::remove_all(root);
        write("proc/meminfo", "MemTotal: 16000000 kB\nMemAvailable: 8000000 kB\n");
    }
    ~FakeRoot() { fs::remove_all(root); }
    void write(const std::string& file, const std::string& text) const {
        fs::create_directories((root / file).parent_path());
        std::ofstream(root / file) << text;
    }
};

TEST(ResourceLimits, MemoryIsTheKernelsEstimateWithoutAGroupLimit) {
    FakeRoot fake;
    fake.write("proc/self/cgroup", "0::/user.slice\n");
    fake.write("sys/fs/cgroup/user.slice/memory.max", "max\n");
    EXPECT_DOUBLE_EQ(available_memory_under(fake.root.string()).value(), 8000000.0 * 1024.0);
    // Nothing readable at all: nothing known.
    EXPECT_FALSE(available_memory_under((fake.root / "nowhere").string()).has_value());
}

TEST(ResourceLimits, MemoryIsCappedByACgroupV2Limit) {
    FakeRoot fake;
    fake.write("proc/self/cgroup", "0::/box/job\n");
    // The job's group has no limit; the box above it allows 2 GiB and uses 1.5 GiB, of which
    // 0.25 GiB is page cache it can drop.
    fake.write("sys/fs/cgroup/box/job/memory.max", "max\n");
    fake.write("sys/fs/cgroup/box/memory.max", "2147483648\n");
    fake.write("sys/fs/cgroup/box/memory.current", "1610612736\n");
    fake.write("sys/fs/cgroup/box/memory.stat", "anon 1342177280\ninactive_file 268435456\n");
    EXPECT_DOUBLE_EQ(available_memory_under(fake.root.string()).value(), 0.75 * 1073741824.0);
}

TEST(ResourceLimits, MemoryIsCappedByACgroupV1Limit) {
    FakeRoot fake;
    // Inside a container the group's path is not under the mount: its root is the group.
    fake.write("proc/self/cgroup", "5:cpu,cpuacct:/docker/abc\n4:memory:/docker/abc\n");
    fake.write("sys/fs/cgroup/memory/memory.limit_in_bytes", "1073741824\n");
    fake.write("sys/fs/cgroup/memory/memory.usage_in_bytes", "536870912\n");
    fake.write("sys/fs/cgroup/memory/memory.stat", "cache 100\ntotal_inactive_file 0\n");
    EXPECT_DOUBLE_EQ(available_memory_under(fake.root.string()).value(), 536870912.0);
    // v1's "unlimited" (2^63 rounded to pages) is no limit.
    fake.write("sys/fs/cgroup/memory/memory.limit_in_bytes", "9223372036854771712\n");
    EXPECT_DOUBLE_EQ(available_memory_under(fake.root.string()).value(), 8000000.0 * 1024.0);
}

TEST(ResourceLimits, FilesAreReadUpToTheirLimit) {
    const fs::path file = fs::temp_directory_path() / "buoy_read_limit.bin";
    std::ofstream(file, std::ios::binary) << std::string(3000000, 'x');
    std::string bytes = "old";
    EXPECT_EQ(read_file(file.string(), bytes, 3000000), ReadFile::ok);
    EXPECT_EQ(bytes.size(), 3000000u);
    EXPECT_EQ(read_file(file.string(), bytes, 2999999), ReadFile::too_large);
    EXPECT_TRUE(bytes.empty());
    fs::remove(file);
    // A device that never ends is cut at the limit.
    EXPECT_EQ(read_file("/dev/zero", bytes, 5000000), ReadFile::too_large);
    EXPECT_EQ(read_file("/no/such/file", bytes, 10), ReadFile::cannot_open);
}

TEST(ResourceLimits, FramesThatDoNotFitOnTheDiskAreWarnedAbout) {
    EXPECT_EQ(disk_space_warning("out", 100, 1e6, 50, 2e8), "");
    EXPECT_EQ(disk_space_warning("out", 100, 1e6, 50, -1.0), "");  // the disk's room unknown
    const std::string warning = disk_space_warning("out", 1000, 1048576.0, 50, 1073741824.0 / 2);
    EXPECT_EQ(warning.rfind("out: the run's frames need about 1000 MiB (1000 more frames of up "
                            "to 1 MiB at output.fps 50), more than the 512 MiB free on its disk",
                            0),
              0u)
        << warning;
    EXPECT_GT(free_disk_bytes(fs::temp_directory_path().string()), 0.0);
    EXPECT_EQ(human_bytes(1.5 * 1073741824.0), "1.5 GiB");
    EXPECT_EQ(human_bytes(512), "512 B");
}

}  // namespace
}  // namespace buoy
