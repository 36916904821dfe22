#include "experiments/io/imu_log_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string_view>
#include <utility>

#include "experiments/io/hdf5.h"
#include "experiments/io/message_quote.h"
#include "experiments/io/output_file.h"

namespace vfe {
namespace {

constexpr std::array<const char*, 7> kCsvColumns = {"t", "vx", "vy", "vz", "wx", "wy", "wz"};

std::string FormatLocation(const std::string& file, long line, int column,
                           const std::string& column_name) {
  std::string out = file;
  if (!column_name.empty() &&
      column_name.front() == '/') {  // an HDF5 dataset: line is the sample index
    out += ": " + column_name;
    if (line >= 0) out += "[" + std::to_string(line) + "]";
    if (column > 0) out += "[" + std::to_string(column - 1) + "]";
    return out + ": ";
  }
  if (line >= 0) out += ":" + std::to_string(line);
  out += ": ";
  if (column > 0 || !column_name.empty()) {
    out += "column ";
    if (column > 0) out += std::to_string(column);
    if (!column_name.empty()) out += column > 0 ? " (" + column_name + ")" : column_name;
    out += ": ";
  }
  return out;
}

std::string Quoted(std::string_view s) { return QuoteForMessage(s); }  // binary bytes escaped

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string ShortNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// Collects row errors: throws at the first unless options.skip_bad_rows.
class RowErrorSink {
 public:
  RowErrorSink(const ImuLogReadOptions& options, ImuLogReadReport* report)
      : options_(options), report_(report) {}

  void Add(const ImuLogError& error) {
    if (!options_.skip_bad_rows) throw error;
    ++report_->rows_skipped;
    std::vector<std::pair<long, long>>& ranges = report_->skipped_ranges;
    if (!ranges.empty() && error.line() == ranges.back().second + 1) {
      ranges.back().second = error.line();
    } else {
      ranges.emplace_back(error.line(), error.line());
    }
    if (report_->skip_messages.size() < options_.max_skip_messages) {
      report_->skip_messages.emplace_back(error.what());
    }
  }

 private:
  const ImuLogReadOptions& options_;
  ImuLogReadReport* report_;
};

// Skipping more than options.max_skip_fraction of the rows stops the read (imu_log_io.h).
void CheckSkippedFraction(const std::string& path, const ImuLogReadOptions& options,
                          const ImuLogReadReport& report) {
  if (report.rows_total == 0 ||
      static_cast<double>(report.rows_skipped) <=
          options.max_skip_fraction * static_cast<double>(report.rows_total)) {
    return;
  }
  char fraction[64];
  std::snprintf(fraction, sizeof fraction, "%.1f%% of %zu",
                100.0 * report.rows_skipped / static_cast<double>(report.rows_total),
                report.rows_total);
  throw ImuLogError(
      path, -1, 0, "",
      "--skip-bad-rows would drop " + std::to_string(report.rows_skipped) + " rows (" + fraction +
          " data rows, more than --max-skip-fraction " + ShortNumber(options.max_skip_fraction) +
          "): " + SkippedRangesText(report) +
          " (first: " + (report.skip_messages.empty() ? "?" : report.skip_messages.front()) +
          "); repair the log, or pass --max-skip-fraction 1 to estimate from the "
          "rest anyway");
}

// Splits off the next line from [p, end): returns it without '\n' or a trailing '\r'.
std::string_view NextLine(const char*& p, const char* end) {
  const char* nl = static_cast<const char*>(std::memchr(p, '\n', end - p));
  const char* line_end = nl ? nl : end;
  std::string_view line(p, line_end - p);
  p = nl ? nl + 1 : end;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool IsSkippedLine(std::string_view line) {
  std::string_view t = Trim(line);
  return t.empty() || t.front() == '#';
}

// Parses one numeric field. Returns an empty string on success, else the problem.
std::string ParseField(std::string_view field, double* value) {
  std::string_view s = Trim(field);
  if (s.empty()) return "empty field";
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, *value);
  if (ec == std::errc::result_out_of_range) return "value " + Quoted(s) + " is out of range";
  if (ec != std::errc() || ptr != last) return "non-numeric value " + Quoted(s);
  if (!std::isfinite(*value)) return "value " + Quoted(s) + " is NaN or Inf";
  return {};
}

// Empty if t follows the last accepted sample, else the problem ("line" names where that sample
// came from).
std::string TimeProblem(const ImuLog& log, double t, const char* kind, long where) {
  if (log.empty() || t > log.back().t) return {};
  return "time " + ShortNumber(t) + " s is not after the previous sample's " +
         ShortNumber(log.back().t) + " s (" + kind + " " + std::to_string(where) + ")";
}

// The text of a string attribute, or "" when absent. A present attribute that is not a string is an
// ImuLogError of `path`.
std::string StringAttribute(hid_t object, const char* name, const std::string& path) {
  try {
    return h5::ReadStringAttribute(object, name);
  } catch (const std::runtime_error& e) {
    throw ImuLogError(path, -1, 0, "", e.what());
  }
}

// Reads a float64 dataset of shape (N,) (components == 0) or (N, components).
std::vector<double> ReadDataset(hid_t file, const std::string& path, const char* name,
                                int components, const char* units, std::size_t* rows) {
  std::string dataset_path = std::string("/imu/") + name;
  h5::Handle dataset(H5Dopen2(file, dataset_path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) {
    throw ImuLogError(path, -1, 0, "", "missing dataset " + dataset_path);
  }
  h5::Handle space(H5Dget_space(dataset), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 0};
  const int expected_rank = components == 0 ? 1 : 2;
  if (rank == expected_rank) H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank != expected_rank || (components > 0 && dims[1] != static_cast<hsize_t>(components))) {
    throw ImuLogError(
        path, -1, 0, "",
        "dataset " + dataset_path + " must have shape " +
            (components == 0 ? std::string("(N,)") : "(N," + std::to_string(components) + ")"));
  }
  h5::Handle type(H5Dget_type(dataset), H5Tclose);
  if (H5Tget_class(type) != H5T_FLOAT && H5Tget_class(type) != H5T_INTEGER) {
    throw ImuLogError(path, -1, 0, "", "dataset " + dataset_path + " is not numeric");
  }
  const std::string file_units = StringAttribute(dataset, "units", path);
  if (h5::HasAttribute(dataset, "units") && file_units != units) {
    throw ImuLogError(
        path, -1, 0, "",
        "dataset " + dataset_path + " has units '" + file_units + "', expected '" + units + "'");
  }
  *rows = dims[0];
  std::vector<double> values(dims[0] * (components == 0 ? 1 : components));
  if (!values.empty() &&
      H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw ImuLogError(path, -1, 0, "", "cannot read dataset " + dataset_path);
  }
  return values;
}

void WriteDataset(hid_t group, const char* name, const double* data, hsize_t rows, int components,
                  const char* units) {
  hsize_t dims[2] = {rows, static_cast<hsize_t>(components)};
  h5::Handle space(H5Screate_simple(components == 0 ? 1 : 2, dims, nullptr), H5Sclose);
  h5::Handle dataset(
      H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!dataset.ok() ||
      (rows > 0 && H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) {
    h5::Fail(std::string("cannot write dataset /imu/") + name);
  }
  h5::WriteStringAttribute(dataset, "units", units);
}

}  // namespace

std::string SkippedRangesText(const ImuLogReadReport& report) {
  std::string out = report.format == "hdf5" ? "samples " : "lines ";
  for (std::size_t i = 0; i < report.skipped_ranges.size(); ++i) {
    const auto& [first, last] = report.skipped_ranges[i];
    if (i > 0) out += ", ";
    out += std::to_string(first) + (last > first ? "-" + std::to_string(last) : "");
  }
  return out;
}

ImuLogError::ImuLogError(std::string file, long line, int column, std::string column_name,
                         const std::string& problem)
    : std::runtime_error(FormatLocation(file, line, column, column_name) + problem),
      file_(std::move(file)),
      line_(line),
      column_(column),
      column_name_(std::move(column_name)),
      problem_(problem) {}

bool IsHdf5File(const std::string& path) {
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in.gcount() == 8 && std::memcmp(head, kSignature, 8) == 0;
}

ImuLog ReadImuLog(const std::string& path, const ImuLogReadOptions& options,
                  ImuLogReadReport* report) {
  if (IsHdf5File(path)) return ReadImuLogHdf5(path, options, report);
  return ReadImuLogCsv(path, options, report);
}

ImuLog ReadImuLogCsv(const std::string& path, const ImuLogReadOptions& options,
                     ImuLogReadReport* report) {
  // Map the file into memory: no copy, the parser reads it once (issue 3: 360,000 rows well under a
  // second).
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    throw ImuLogError(path, -1, 0, "", "cannot open: " + std::string(std::strerror(errno)));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw ImuLogError(path, -1, 0, "", "not a regular file");
  }
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return ParseImuLogCsv("", 0, path, options, report);
  }
  void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (mapped == MAP_FAILED)
    throw ImuLogError(path, -1, 0, "", "cannot read: " + std::string(std::strerror(errno)));
  ::madvise(mapped, size, MADV_SEQUENTIAL);
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{mapped, size};
  return ParseImuLogCsv(static_cast<const char*>(mapped), size, path, options, report);
}

ImuLog ParseImuLogCsv(const char* data, std::size_t size, const std::string& path,
                      const ImuLogReadOptions& options, ImuLogReadReport* report) {
  ImuLogReadReport local_report;
  if (!report) report = &local_report;
  *report = ImuLogReadReport{};
  report->path = path;
  report->format = "csv";
  RowErrorSink errors(options, report);

  const char* p = data;
  const char* end = data + size;
  if (size >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;  // UTF-8 byte-order mark

  // Header: the first line that is neither empty nor a comment.
  long line_number = 0;
  std::string_view header;
  bool have_header = false;
  while (p < end) {
    std::string_view line = NextLine(p, end);
    ++line_number;
    if (IsSkippedLine(line)) continue;
    header = line;
    have_header = true;
    break;
  }
  if (!have_header) throw ImuLogError(path, -1, 0, "", "empty file: no header line");
  const long header_line = line_number;

  // slot_of_column[c] = index into kCsvColumns of header column c, or -1 if ignored.
  std::vector<int> slot_of_column;
  std::vector<std::string> column_names;
  std::array<int, 7> column_of_slot;
  column_of_slot.fill(-1);
  {
    std::size_t start = 0;
    while (true) {
      std::size_t comma = header.find(',', start);
      std::string name(Trim(header.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      int slot = -1;
      for (int s = 0; s < 7; ++s) {
        if (name == kCsvColumns[s]) slot = s;
      }
      const int column = static_cast<int>(column_names.size());
      if (slot >= 0 && column_of_slot[slot] >= 0) {
        throw ImuLogError(
            path, header_line, column + 1, name,
            "duplicate column (also column " + std::to_string(column_of_slot[slot] + 1) + ")");
      }
      if (slot >= 0) column_of_slot[slot] = column;
      slot_of_column.push_back(slot);
      column_names.push_back(name);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  std::string missing;
  for (int s = 0; s < 7; ++s) {
    if (column_of_slot[s] < 0) missing += std::string(missing.empty() ? "" : ", ") + kCsvColumns[s];
  }
  if (!missing.empty()) {
    throw ImuLogError(path, header_line, 0, "",
                      "missing column(s) " + missing +
                          " in the header (need t,vx,vy,vz,wx,wy,wz; found " +
                          QuoteForMessage(header, 80) + ")");
  }
  const std::size_t n_columns = column_names.size();

  ImuLog log;
  log.reserve(static_cast<std::size_t>(end - p) / 48 + 1);
  long previous_line = -1;
  std::array<double, 7> values{};
  while (p < end) {
    std::string_view line = NextLine(p, end);
    ++line_number;
    if (IsSkippedLine(line)) continue;
    ++report->rows_total;

    // Split and parse the wanted fields.
    std::size_t column = 0;
    std::size_t start = 0;
    bool bad = false;
    while (true) {
      std::size_t comma = line.find(',', start);
      std::string_view field = line.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
      if (column < n_columns && slot_of_column[column] >= 0) {
        std::string problem = ParseField(field, &values[slot_of_column[column]]);
        if (!problem.empty()) {
          errors.Add(ImuLogError(path, line_number, static_cast<int>(column + 1),
                                 column_names[column], problem));
          bad = true;
          break;
        }
      }
      ++column;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (bad) continue;
    if (column != n_columns) {
      errors.Add(ImuLogError(path, line_number, 0, "",
                             "expected " + std::to_string(n_columns) +
                                 " fields as in the header, found " + std::to_string(column)));
      continue;
    }
    std::string problem = TimeProblem(log, values[0], "line", previous_line);
    if (!problem.empty()) {
      errors.Add(ImuLogError(path, line_number, column_of_slot[0] + 1, "t", problem));
      continue;
    }
    previous_line = line_number;
    ImuSample& sample = log.emplace_back();
    sample.t = values[0];
    sample.v_B = Eigen::Vector3d(values[1], values[2], values[3]);
    sample.w_B = Eigen::Vector3d(values[4], values[5], values[6]);
  }
  if (report->rows_total == 0) {
    throw ImuLogError(path, -1, 0, "",
                      "no data rows after the header (line " + std::to_string(header_line) + ")");
  }
  if (log.empty()) {
    throw ImuLogError(
        path, -1, 0, "",
        "every one of the " + std::to_string(report->rows_total) + " data rows is bad (first: " +
            (report->skip_messages.empty() ? "?" : report->skip_messages.front()) + ")");
  }
  CheckSkippedFraction(path, options, *report);
  return log;
}

ImuLog ReadImuLogHdf5(const std::string& path, const ImuLogReadOptions& options,
                      ImuLogReadReport* report) {
  ImuLogReadReport local_report;
  if (!report) report = &local_report;
  *report = ImuLogReadReport{};
  report->path = path;
  report->format = "hdf5";
  RowErrorSink errors(options, report);

  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw ImuLogError(path, -1, 0, "", "cannot open as HDF5");
  const std::string format = StringAttribute(file, "format", path);
  if (h5::HasAttribute(file, "format") && format != "vfe-imu-log") {
    throw ImuLogError(path, -1, 0, "",
                      "root attribute format is '" + format + "', expected 'vfe-imu-log'");
  }
  if (H5Lexists(file, "/imu", H5P_DEFAULT) <= 0) {
    throw ImuLogError(path, -1, 0, "", "missing group /imu (expected /imu/t, /imu/v_B, /imu/w_B)");
  }
  std::size_t n_t = 0, n_v = 0, n_w = 0;
  std::vector<double> t = ReadDataset(file, path, "t", 0, "s", &n_t);
  std::vector<double> v = ReadDataset(file, path, "v_B", 3, "m/s", &n_v);
  std::vector<double> w = ReadDataset(file, path, "w_B", 3, "rad/s", &n_w);
  if (n_v != n_t || n_w != n_t) {
    throw ImuLogError(path, -1, 0, "",
                      "datasets differ in length: /imu/t " + std::to_string(n_t) + ", /imu/v_B " +
                          std::to_string(n_v) + ", /imu/w_B " + std::to_string(n_w));
  }
  if (n_t == 0) throw ImuLogError(path, -1, 0, "", "empty log: /imu/t has no samples");
  report->rows_total = n_t;

  ImuLog log;
  log.reserve(n_t);
  long previous_index = -1;
  for (std::size_t k = 0; k < n_t; ++k) {
    const long index = static_cast<long>(k);
    auto bad_value = [&](const char* name, int column, double value) {
      errors.Add(
          ImuLogError(path, index, column, name, "value " + ShortNumber(value) + " is NaN or Inf"));
    };
    bool bad = false;
    if (!std::isfinite(t[k])) {
      bad_value("/imu/t", 0, t[k]);
      continue;
    }
    for (int i = 0; i < 3 && !bad; ++i) {
      if (!std::isfinite(v[3 * k + i])) {
        bad_value("/imu/v_B", i + 1, v[3 * k + i]);
        bad = true;
      } else if (!std::isfinite(w[3 * k + i])) {
        bad_value("/imu/w_B", i + 1, w[3 * k + i]);
        bad = true;
      }
    }
    if (bad) continue;
    std::string problem = TimeProblem(log, t[k], "sample", previous_index);
    if (!problem.empty()) {
      errors.Add(ImuLogError(path, index, 0, "/imu/t", problem));
      continue;
    }
    previous_index = index;
    ImuSample& sample = log.emplace_back();
    sample.t = t[k];
    sample.v_B = Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
    sample.w_B = Eigen::Vector3d(w[3 * k], w[3 * k + 1], w[3 * k + 2]);
  }
  if (log.empty()) {
    throw ImuLogError(path, -1, 0, "",
                      "every one of the " + std::to_string(n_t) + " samples is bad");
  }
  CheckSkippedFraction(path, options, *report);
  return log;
}

void WriteImuLogCsv(const std::string& path, const ImuLog& log, int significant_digits) {
  // Atomically (experiments/io/output_file.h): a full disk leaves no truncated log behind.
  WriteFileAtomically(path, [&](std::FILE* file) {
    std::string out = "t,vx,vy,vz,wx,wy,wz\n";
    char buf[64];
    auto append = [&](double x, char separator) {
      std::to_chars_result r = significant_digits > 0
                                   ? std::to_chars(buf, buf + sizeof buf, x,
                                                   std::chars_format::general, significant_digits)
                                   : std::to_chars(buf, buf + sizeof buf, x);
      out.append(buf, r.ptr);
      out.push_back(separator);
    };
    for (const ImuSample& s : log) {
      append(s.t, ',');
      append(s.v_B.x(), ',');
      append(s.v_B.y(), ',');
      append(s.v_B.z(), ',');
      append(s.w_B.x(), ',');
      append(s.w_B.y(), ',');
      append(s.w_B.z(), '\n');
      if (out.size() > (1 << 20)) {
        std::fwrite(out.data(), 1, out.size(), file);
        out.clear();
      }
    }
    std::fwrite(out.data(), 1, out.size(), file);
  });
}

namespace {

void WriteImuLogHdf5File(const std::string& path, const ImuLog& log, const std::string& source) {
  h5::QuietErrors quiet;  // failures are thrown, with the OS reason
  h5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw std::runtime_error(path + ": cannot create HDF5 file");
  h5::WriteStringAttribute(file, "format", "vfe-imu-log");
  const std::int64_t version = 1;
  h5::WriteAttribute(file, "format_version", H5T_STD_I64LE, H5T_NATIVE_INT64, &version);
  if (!source.empty()) h5::WriteStringAttribute(file, "source", source);
  h5::Handle group(H5Gcreate2(file, "/imu", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) throw std::runtime_error(path + ": cannot create group /imu");
  const std::size_t n = log.size();
  std::vector<double> t(n), v(3 * n), w(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = log[k].t;
    for (int i = 0; i < 3; ++i) {
      v[3 * k + i] = log[k].v_B[i];
      w[3 * k + i] = log[k].w_B[i];
    }
  }
  WriteDataset(group, "t", t.data(), n, 0, "s");
  WriteDataset(group, "v_B", v.data(), n, 3, "m/s");
  WriteDataset(group, "w_B", w.data(), n, 3, "rad/s");
  if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) {
    throw std::runtime_error(path + ": cannot write" + h5::SystemErrorSuffix());
  }
}

}  // namespace

// Atomically, as the CSV: into a temporary file beside path, renamed onto it once complete.
void WriteImuLogHdf5(const std::string& path, const ImuLog& log, const std::string& source) {
  const std::string temp = path + ".tmp";
  try {
    WriteImuLogHdf5File(temp, log, source);
  } catch (const std::exception& e) {
    std::remove(temp.c_str());
    throw OutputFileError(std::string(e.what()) + " (" + path + " was not written)");
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temp.c_str());
    throw OutputFileError(path + ": cannot replace it: " + std::strerror(error));
  }
}

}  // namespace vfe
