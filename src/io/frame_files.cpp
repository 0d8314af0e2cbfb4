#include "io/frame_files.hpp"

#include <filesystem>

namespace buoy {

void remove_frame_files(const std::string& folder, const std::string& prefix,
                        const std::string& extension) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) == 0 && entry.path().extension() == extension)
            std::filesystem::remove(entry.path(), ec);
    }
}

}  // namespace buoy
