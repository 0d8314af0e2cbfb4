#include "io/csv_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace buoy {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    for (size_t i = 0; i < header.size(); ++i)
        std::fprintf(file_, "%s%s", i ? "," : "", header[i].c_str());
    std::fprintf(file_, "\n");
    std::fflush(file_);
}

CsvWriter::CsvWriter(const std::string& path, uint64_t bytes)
    : path_(path), file_(std::fopen(path.c_str(), "r+")) {
    if (!file_) throw std::runtime_error(path + ": cannot continue it: " + std::strerror(errno));
    std::fseek(file_, 0, SEEK_END);
    if (uint64_t(std::ftell(file_)) < bytes)
        throw std::runtime_error(path + ": shorter than at the checkpoint (" +
                                 std::to_string(bytes) + " bytes)");
    if (::truncate(path.c_str(), off_t(bytes)) != 0 || std::fseek(file_, long(bytes), SEEK_SET))
        throw std::runtime_error(path +
                                 ": cannot cut it back to the checkpoint: " + std::strerror(errno));
}

uint64_t CsvWriter::bytes() const {
    return uint64_t(std::ftell(file_));
}

CsvWriter::~CsvWriter() {
    if (file_) std::fclose(file_);
}

void CsvWriter::row(double time, const std::vector<double>& values) {
    row(time, "", values);
}

void CsvWriter::row(double time, const std::string& label, const std::vector<double>& values) {
    std::fprintf(file_, "%.9g", time);
    if (!label.empty()) std::fprintf(file_, ",%s", label.c_str());
    for (double v : values) std::fprintf(file_, ",%.9g", v);
    std::fprintf(file_, "\n");
    if (std::fflush(file_) != 0)
        throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
}

}  // namespace buoy
