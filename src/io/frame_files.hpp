#pragma once
#include <cstddef>
#include <string>

namespace buoy {

// Removes the numbered frames (`prefix`NNNNN`extension`) an earlier run left in `folder`, so
// that they do not pass for part of this run. Errors are ignored: a file that stays is
// overwritten or outnumbered, never read.
// With `from`, only the frames numbered from it on (those after a checkpoint). The pieces of
// a frame (`prefix`NNNNN_pK`extension`) go with it.
void remove_frame_files(const std::string& folder, const std::string& prefix,
                        const std::string& extension, size_t from = 0);

}  // namespace buoy
