#pragma once
// Shared-memory hygiene. Fast DDS's shared-memory transport keeps its ports and segments as files
// in /dev/shm, each with a lock file its owner holds (flock) while alive. A process killed with
// SIGKILL leaves them behind; they are never reused and fill /dev/shm over many runs. What
// `fastdds shm clean` does, done by every tadds participant at start: files whose lock nobody
// holds are removed. Only files older than `min_age` are touched, so that a participant of
// another process that is being created at this instant (its lock file made, not yet locked)
// is never taken for a dead one. A port left without its lock file (Fast DDS 2.9 leaves these
// after a listener closes) is removed when no process maps it (/proc/PID/maps); if some process's
// maps cannot be read (another user's; in containers often PID 1), such ports are left alone unless
// `ignore_unreadable_processes`; `fastdds shm clean` does not remove them either.
#include <chrono>
#include <string>

namespace tadds::dds {

struct ShmCleanup {
  int ports = 0;         ///< stale ports removed (3 files each)
  int segments = 0;      ///< stale segments removed (2 files each)
  int orphan_ports = 0;  ///< ports without a lock file that no process maps (port file and mutex)
};

ShmCleanup clean_stale_shared_memory(std::chrono::seconds min_age = std::chrono::seconds(2),
                                     const std::string& dir = "/dev/shm", bool ignore_unreadable_processes = false);

}  // namespace tadds::dds
