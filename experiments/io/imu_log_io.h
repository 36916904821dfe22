// Reading and writing an ImuLog (estimator/imu_sample.h): the input of `vfe estimate`.
//
// CSV format
//   A header line naming the columns, then one sample per line, comma separated. The columns
//     t   time, s (strictly increasing)
//     vx, vy, vz   v_B = v_WBo_B, the IMU point's velocity in W expressed in the IMU frame B, m/s
//     wx, wy, wz   w_B = w_WB_B, the gyro rate of B in W expressed in B, rad/s
//   must all be present (names exact, case-sensitive); their order is free and other columns are
//   ignored. Fields may carry surrounding spaces; lines may end in CRLF; empty lines and lines
//   starting with '#' are skipped. Every row must have as many fields as the header.
//
// HDF5 format (written by vfe: WriteImuLogHdf5)
//   /imu/t    (N,)   float64, attribute units = "s"
//   /imu/v_B  (N,3)  float64, attribute units = "m/s"    (v_WBo_B, as the CSV's vx, vy, vz)
//   /imu/w_B  (N,3)  float64, attribute units = "rad/s"  (w_WB_B, as the CSV's wx, wy, wz)
//   root attributes format = "vfe-imu-log", format_version = 1 (int64), and optionally source
//   (string). A reader checks the shapes and, when present, the units attributes.
//
// Both readers check every value: NaN/Inf and non-increasing time are errors. By default the first
// bad row stops the read with an ImuLogError that names the file, line (CSV) or dataset index
// (HDF5) and column; with skip_bad_rows the row is dropped and counted in the ImuLogReadReport
// instead (a bad header, a missing column or an empty file always stop the read).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "estimator/imu_sample.h"

namespace vfe {

// Bad user input in a log file. what() reads "FILE:LINE: column C (NAME): problem" (the parts
// known).
class ImuLogError : public std::runtime_error {
 public:
  ImuLogError(std::string file, long line, int column, std::string column_name,
              const std::string& problem);

  const std::string& file() const { return file_; }
  // 1-based CSV line, or 0-based HDF5 sample index; -1 if none
  long line() const { return line_; }
  // 1-based column (CSV field, or HDF5 component + 1); 0 if none
  int column() const { return column_; }
  const std::string& column_name() const { return column_name_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  long line_;
  int column_;
  std::string column_name_;
  std::string problem_;
};

struct ImuLogReadOptions {
  // drop rows with bad values instead of failing; they are counted in the report
  bool skip_bad_rows = false;
  std::size_t max_skip_messages = 10;  // how many skipped-row messages the report keeps
  // With skip_bad_rows: skipping more than this fraction of the data rows stops the read with an
  // ImuLogError naming the skipped line ranges (a log that broken, e.g. by a clock reset, needs a
  // look, not an estimate); 1 (the library's default) accepts any number, `vfe estimate` uses 0.1.
  double max_skip_fraction = 1.0;
};

struct ImuLogReadReport {
  std::string path;
  std::string format;            // "csv" or "hdf5"
  std::size_t rows_total = 0;    // data rows in the file
  std::size_t rows_skipped = 0;  // rows dropped under skip_bad_rows
  // the first max_skip_messages reasons, "FILE:LINE: column ...: ..."
  std::vector<std::string> skip_messages;
  // Every run of consecutive skipped rows: first and last CSV line (1-based) or HDF5 sample index
  // (0-based), in file order.
  std::vector<std::pair<long, long>> skipped_ranges;
};

// "lines 1200-2399, 3001" (CSV) or "samples 5-9" (HDF5): the skipped ranges of a report.
std::string SkippedRangesText(const ImuLogReadReport& report);

// Reads a CSV or HDF5 log, told apart by the HDF5 file signature. Throws ImuLogError on bad input.
ImuLog ReadImuLog(const std::string& path, const ImuLogReadOptions& options = {},
                  ImuLogReadReport* report = nullptr);

ImuLog ReadImuLogCsv(const std::string& path, const ImuLogReadOptions& options = {},
                     ImuLogReadReport* report = nullptr);
// Parses CSV text already in memory; `path` only names it in messages.
ImuLog ParseImuLogCsv(const char* data, std::size_t size, const std::string& path,
                      const ImuLogReadOptions& options = {}, ImuLogReadReport* report = nullptr);

ImuLog ReadImuLogHdf5(const std::string& path, const ImuLogReadOptions& options = {},
                      ImuLogReadReport* report = nullptr);

// Writes the CSV header `t,vx,vy,vz,wx,wy,wz` and one line per sample. significant_digits = 0
// writes the shortest text that reads back to the identical double; otherwise that many significant
// digits (%.Ng).
void WriteImuLogCsv(const std::string& path, const ImuLog& log, int significant_digits = 0);

// Writes the HDF5 layout above (overwrites the file). `source` is stored as the root attribute
// `source` if non-empty.
void WriteImuLogHdf5(const std::string& path, const ImuLog& log, const std::string& source = "");

// True if the file starts with the HDF5 signature.
bool IsHdf5File(const std::string& path);

}  // namespace vfe
