#pragma once
// Shared-memory hygiene. Fast DDS's shared-memory transport keeps its ports and segments as files
// in /dev/shm, each with a lock file its owner holds (flock) while alive. A process killed with
// SIGKILL leaves them behind; they are never reused and fill /dev/shm over many runs. What
// `fastdds shm clean` does, done by every tadds participant at start: files whose lock nobody
// holds are removed. Only files older than `min_age` are touched, so that a participant of
// another process that is being created at this instant (its lock file made, not yet locked)
// is never taken for a dead one. A port (with or without its lock file: Fast DDS 2.9 leaves ports
// without one after a listener closes) is removed only when no process maps it (/proc/PID/maps):
// a live sender keeps a dead listener's port mapped, and the next listener of that port number
// must open the same file (Fast DDS resets a zombie port in place), else the sender writes where
// nobody reads and the two never match. If some process's maps cannot be read (another user's; in
// containers often PID 1), ports are left alone unless `ignore_unreadable_processes` (they are
// reused by port number, so they do not pile up; the segments, named per participant, are removed).
// Data-sharing segments (one per writer and reader of a data-sharing profile, no lock file) are
// removed when no process maps them.
#include <chrono>
#include <string>

namespace tadds::dds {

struct ShmCleanup {
  int ports = 0;         ///< stale ports removed (3 files each)
  int segments = 0;      ///< stale segments removed (2 files each)
  int orphan_ports = 0;  ///< ports without a lock file that no process maps (port file and mutex)
  int data_sharing = 0;  ///< data-sharing segments (fast_datasharing_<GUID>) that no process maps
};

ShmCleanup clean_stale_shared_memory(std::chrono::seconds min_age = std::chrono::seconds(2),
                                     const std::string& dir = "/dev/shm", bool ignore_unreadable_processes = false);

}  // namespace tadds::dds
