#pragma once
#include <cstdio>
#include <string>
#include <vector>

namespace buoy {

// A CSV file written row by row and flushed after each row, so it is complete up to the last
// frame whatever stops the run.
class CsvWriter {
  public:
    CsvWriter(const std::string& path, const std::vector<std::string>& header);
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
