// SPDX-License-Identifier: GPL-2.0-or-later
// The memory a run may use. Readers and commands estimate what an input or a parameter will
// allocate before allocating it and refuse, with a message that states the limit, what would
// exceed it: a wrong parameter gets an error in a millisecond instead of swapping the machine
// or dying in the allocator. The program sets the limit from --max-memory.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace sift::io {

/// The default limit: 4 GiB, a few times what the largest documented run needs.
inline constexpr std::uint64_t kDefaultMemoryLimit = std::uint64_t{4} << 30;

/// The current limit in bytes (kDefaultMemoryLimit until set).
[[nodiscard]] std::uint64_t memory_limit() noexcept;
/// Sets the limit (bytes, > 0). Process-wide; the program calls it once, before any work.
void set_memory_limit(std::uint64_t bytes) noexcept;

/// Throws Error when `bytes` (an estimate; a double so that products of sizes cannot wrap)
/// exceeds memory_limit(): "WHAT needs about 3.2 GB, more than the 4 GB memory limit
/// (--max-memory); HINT". `what` names the input or the option ("--frame 100000000").
void check_memory(double bytes, std::string_view what, std::string_view hint = {});

/// "512 B", "3.2 kB", "4.0 MB", "1.5 GB" (powers of 1000, one decimal).
[[nodiscard]] std::string format_bytes(double bytes);

}  // namespace sift::io
