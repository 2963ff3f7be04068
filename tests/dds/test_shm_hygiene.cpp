// Stale Fast DDS shared-memory files (a killed process's) are removed; live and young ones stay.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>
#include <utime.h>

#include <filesystem>
#include <fstream>

#include "tadds/dds/shm.hpp"

namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, bool old) {
  std::ofstream(p) << "x";
  if (old) {
    struct utimbuf t {};
    t.actime = t.modtime = ::time(nullptr) - 3600;
    ::utime(p.c_str(), &t);
  }
}

void make_port(const fs::path& dir, int port, bool old) {
  const std::string base = "fastrtps_port" + std::to_string(port);
  touch(dir / base, old);
  touch(dir / ("sem." + base + "_mutex"), old);
  touch(dir / (base + "_el"), old);
}

}  // namespace

TEST(ShmHygiene, RemovesOnlyTheFilesNoLiveProcessHolds) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_shm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  make_port(dir, 7411, true);   // stale: old, nobody holds its lock
  make_port(dir, 7412, true);   // live: locked below
  make_port(dir, 7413, false);  // just created by a starting process, not yet locked
  touch(dir / "fastrtps_0123456789abcdef", true);
  touch(dir / "fastrtps_0123456789abcdef_el", true);  // a stale segment
  touch(dir / "someone_else_el", true);               // not Fast DDS's
  const int held = ::open((dir / "fastrtps_port7412_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);

  // (a port goes only if no process maps it: this process reads its own maps; PID 1 of a container
  // may not be readable, hence the flag)
  const tadds::dds::ShmCleanup c = tadds::dds::clean_stale_shared_memory(std::chrono::seconds(10), dir.string(), true);
  EXPECT_EQ(c.ports, 1);
  EXPECT_EQ(c.segments, 1);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7411"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7411_mutex"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7411_el"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef_el"));
  for (const char* kept : {"fastrtps_port7412", "fastrtps_port7412_el", "sem.fastrtps_port7412_mutex",
                           "fastrtps_port7413", "fastrtps_port7413_el", "someone_else_el"})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  ::close(held);
  fs::remove_all(dir);
}

TEST(ShmHygiene, RemovesPortsLeftWithoutLockOnlyWhenNoProcessMapsThem) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_shm_orphan_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int port : {7421, 7422, 7423}) {
    const std::string base = "fastrtps_port" + std::to_string(port);
    touch(dir / base, port != 7423);  // 7423: just made by a starting process
    touch(dir / ("sem." + base + "_mutex"), port != 7423);
  }
  touch(dir / "sem.fastrtps_port7424_mutex", true);  // a mutex whose port is gone
  // 7422 is mapped by this (live) process, as a sender maps a port it writes to.
  const int fd = ::open((dir / "fastrtps_port7422").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);

  // This process can read its own maps; PID 1 of a container may not be readable, hence the flag.
  const tadds::dds::ShmCleanup c = tadds::dds::clean_stale_shared_memory(std::chrono::seconds(10), dir.string(), true);
  EXPECT_EQ(c.ports, 0);
  EXPECT_EQ(c.orphan_ports, 2);  // 7421 and the lone mutex of 7424
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7421"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7421_mutex"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7424_mutex"));
  for (const char* kept :
       {"fastrtps_port7422", "sem.fastrtps_port7422_mutex", "fastrtps_port7423", "sem.fastrtps_port7423_mutex"})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  ::munmap(map, 1);
  ::close(fd);
  fs::remove_all(dir);
}

TEST(ShmHygiene, AStalePortThatALiveSenderStillMapsIsKept) {
  // A killed listener's port (its lock free) that a live process still maps, as a sender does:
  // removing it would leave that sender writing into a file the next listener of that port never
  // opens.
  const fs::path dir = fs::temp_directory_path() / ("tadds_shm_sender_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  make_port(dir, 7431, true);  // stale lock, mapped below
  make_port(dir, 7432, true);  // stale lock, mapped by nobody: removed
  const int fd = ::open((dir / "fastrtps_port7431").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  const tadds::dds::ShmCleanup c = tadds::dds::clean_stale_shared_memory(std::chrono::seconds(10), dir.string(), true);
  EXPECT_EQ(c.ports, 1);
  for (const char* kept : {"fastrtps_port7431", "sem.fastrtps_port7431_mutex", "fastrtps_port7431_el"})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7432"));
  ::munmap(map, 1);
  ::close(fd);
  fs::remove_all(dir);
}

TEST(ShmHygiene, RemovesDataSharingSegmentsNoProcessMaps) {
  // A killed process's data-sharing segments (zero-copy profiles) have no lock file: a segment
  // goes when it is old and no process maps it; a mapped one (a live writer's) and a young one stay.
  const fs::path dir = fs::temp_directory_path() / ("tadds_shm_ds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string dead = "fast_datasharing_01.0f.78.fd.7d.7e.30.04.00.00.00.00_0.0.1.3";
  const std::string live = "fast_datasharing_01.0f.78.fd.7d.7e.30.04.00.00.00.00_0.0.2.4";
  const std::string young = "fast_datasharing_01.0f.aa.fd.7d.7e.30.04.00.00.00.00_0.0.1.3";
  touch(dir / dead, true);
  touch(dir / live, true);
  touch(dir / young, false);
  touch(dir / "fast_datasharing_notes.txt", true);  // not a segment name
  const int fd = ::open((dir / live).c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  const tadds::dds::ShmCleanup c = tadds::dds::clean_stale_shared_memory(std::chrono::seconds(10), dir.string(), true);
  EXPECT_EQ(c.data_sharing, 1);
  EXPECT_FALSE(fs::exists(dir / dead));
  for (const std::string& kept : {live, young, std::string("fast_datasharing_notes.txt")})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  ::munmap(map, 1);
  ::close(fd);
  fs::remove_all(dir);
}
