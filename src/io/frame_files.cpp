#include "io/frame_files.hpp"

#include <filesystem>

namespace buoy {

void remove_frame_files(const std::string& folder, const std::string& prefix,
                        const std::string& extension, size_t from) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) != 0 || entry.path().extension() != extension) continue;
        std::string number =
            name.substr(prefix.size(), name.size() - prefix.size() - extension.size());
        // A piece of a frame (frame_piece_name: NNNNN_pK) goes with its frame.
        if (const size_t piece = number.find("_p"); piece != std::string::npos)
            number.resize(piece);
        const bool numbered = !number.empty() && number.size() < 19 &&
                              number.find_first_not_of("0123456789") == std::string::npos;
        if (from > 0 && !(numbered && std::stoull(number) >= from)) continue;
        std::filesystem::remove(entry.path(), ec);
    }
}

}  // namespace buoy
