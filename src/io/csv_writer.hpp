#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace buoy {

// A CSV file written row by row and flushed after each row, so it is complete up to the last
// frame whatever stops the run.
class CsvWriter {
  public:
    CsvWriter(const std::string& path, const std::vector<std::string>& header);
    // Continues the file an earlier run wrote: cut back to its first `bytes` (the rows up to
    // a checkpoint), then appends. Throws std::runtime_error when it is shorter than that.
    CsvWriter(const std::string& path, uint64_t bytes);
    // Bytes in the file so far.
    uint64_t bytes() const;
    ~CsvWriter();
    CsvWriter(const CsvWriter&) = delete;
    CsvWriter& operator=(const CsvWriter&) = delete;

    void row(double time, const std::vector<double>& values);
    // time, then a label (no commas or quotes), then the values.
    void row(double time, const std::string& label, const std::vector<double>& values);

  private:
    std::string path_;
    std::FILE* file_ = nullptr;
};

}  // namespace buoy
