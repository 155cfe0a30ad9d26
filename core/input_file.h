// Reading an input file whole, safely: every file a user or a student hands
// crashlab (scenarios, vehicles, tracks, cameras, Tracker projects, momentum
// problems) goes through here.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace crashlab::core {

// The largest input file read by default [bytes]: far above any real
// scenario, tracks file or Tracker project, far below what would exhaust
// memory. Video is streamed, never read whole.
inline constexpr std::size_t kMaxInputFileBytes = 64u << 20;

// The file's bytes, with a UTF-8 byte-order mark removed. `what` says what
// the file is for the messages ("scenario file"). Throws InputError naming
// `path` for a missing or unreadable file, a directory, a FIFO, a device or a
// socket (RequireRegularFile), and a file longer than `max_bytes` (read no
// further than that).
std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::size_t max_bytes = kMaxInputFileBytes);

// Throws InputError naming `path` unless it is a regular file (a symbolic
// link to one is fine): missing, a directory, a FIFO (which would block the
// open until a writer comes, forever), a device, a socket. Asks stat only,
// never opens. For inputs another library opens (FFmpeg's clips, OpenCV's
// images); ReadInputFile makes the same check first.
void RequireRegularFile(const std::string& path, const std::string& what);

// The 1-based line of the first byte of `text` that is not valid UTF-8, or of
// a control character other than tab, line feed and carriage return (YAML
// and CSV text hold none); 0 when there is none.
int FirstLineNotText(std::string_view text);

// `text` without a leading UTF-8 byte-order mark.
std::string_view WithoutByteOrderMark(std::string_view text);

}  // namespace crashlab::core
