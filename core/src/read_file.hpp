// Reading files that users are sent (internal): regular files only, size-limited before reading.
#pragma once

#include <cstddef>
#include <string>

namespace blocksim {

// Reads a whole regular file, refusing anything else before blocking on it or reading more
// than `limit` bytes. Returns "" on success, else the reason.
std::string read_regular_file(const std::string& path, std::size_t limit, std::string& text);

}  // namespace blocksim
