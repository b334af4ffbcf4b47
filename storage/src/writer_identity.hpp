/// @file writer_identity.hpp
/// Who writes a run: the host, the process id and the process's start time (read from
/// /proc, since pids are reused), so a run left `running` by a process that died can be told
/// from one still being written. Private to storage.
#pragma once

#include <cstdint>
#include <string>

namespace afford::storage::detail {

/// Now, UTC ISO-8601 with milliseconds (2024-05-01T12:00:00.123Z).
std::string utcNow();
/// This machine's host name; empty when unreadable.
std::string hostName();
/// Field 22 of /proc/<pid>/stat (start time in clock ticks since boot): with the pid it
/// identifies a process. Empty when unreadable.
std::string processStartTime(std::int64_t pid);
/// Whether the process that began a run on this host still runs.
bool writerAlive(std::int64_t pid, const std::string& processStart);

}  // namespace afford::storage::detail
