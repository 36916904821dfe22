#include "experiments/results/results_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "experiments/io/hdf5.h"

namespace vfe::experiments {

using h5::Check;
using h5::Dims;
using h5::Fail;
using h5::Handle;
using h5::ReadNumbers;
using h5::ReadScalarAttribute;
using h5::ReadStringAttribute;
using h5::ReadStrings;
using h5::StringType;
using h5::WriteAttribute;
using h5::WriteDataset;
using h5::WriteStringAttribute;
using h5::WriteStringListAttribute;
using h5::WriteStrings;

static_assert(std::is_same_v<hid_t, std::int64_t>, "ResultsWriter stores hid_t as int64");

namespace {

constexpr hsize_t kChunkRows = 256;
constexpr int kGzipLevel = 4;
constexpr const char* kParameterUnits = "rad,rad,rad,m,m,m";
// The column that marks a slot as written: its fill value is kUnwrittenPoint, and WriteRows writes
// it after every other column of the rows.
const std::string kPresenceColumn = "point_index";
constexpr std::int64_t kUnwrittenPoint = -1;
// The names of vfe::Status in code order, comma separated: StatusName is their one home.
std::string StatusNames() {
  std::string names;
  for (int code = 0; code <= static_cast<int>(Status::kBadInput); ++code)
    names += (code ? "," : "") + std::string(StatusName(static_cast<Status>(code)));
  return names;
}

// The names of vfe::VehicleTermSource in code order, comma separated (VehicleTermSourceName).
std::string VehicleTermSourceNames() {
  std::string names;
  for (int code = 0; code < kVehicleTermSourceCount; ++code)
    names += (code ? "," : "") +
             std::string(VehicleTermSourceName(static_cast<VehicleTermSource>(code)));
  return names;
}
std::string SigmaSourceNames() {
  std::string names;
  for (int i = 0; i < kSigmaSourceCount; ++i)
    names += (i ? "," : "") + std::string(SigmaSourceName(i));
  return names;
}
// (K_y, K_z, x_pc, K_c, K_d, K_r)
constexpr const char* kVehicleTermUnits = "s^2/m,s^2/m,m,s^4/m^2,m,s^2";

// ---- the /trials columns: ONE list for writing and reading ----

enum class Elem { kF64, kI64, kI8 };
hid_t MemType(Elem e) {
  return e == Elem::kF64 ? H5T_NATIVE_DOUBLE : e == Elem::kI64 ? H5T_NATIVE_INT64 : H5T_NATIVE_INT8;
}
hid_t FileType(Elem e) {
  return e == Elem::kF64 ? H5T_IEEE_F64LE : e == Elem::kI64 ? H5T_STD_I64LE : H5T_STD_I8LE;
}
std::size_t ElemSize(Elem e) { return e == Elem::kF64 ? 8 : e == Elem::kI64 ? 8 : 1; }

struct Column {
  const char* name;
  const char* units;
  Elem elem;
  std::vector<hsize_t> shape;  // per row
  std::function<void(const TrialRow&, unsigned char*)> get;
  std::function<void(TrialRow&, const unsigned char*)> set;
  std::size_t count() const {
    std::size_t n = 1;
    for (hsize_t d : shape) n *= d;
    return n;
  }
};

// Element layout of a member: scalars, Eigen vectors, Eigen matrices stored row-major ([i][j] =
// M(i, j)).
template <typename T>
struct Layout;
template <>
struct Layout<double> {
  static constexpr Elem elem = Elem::kF64;
  static std::vector<hsize_t> Shape() { return {}; }
  static void Get(const double& v, unsigned char* out) { std::memcpy(out, &v, 8); }
  static void Set(double& v, const unsigned char* in) { std::memcpy(&v, in, 8); }
};
template <>
struct Layout<std::int64_t> {
  static constexpr Elem elem = Elem::kI64;
  static std::vector<hsize_t> Shape() { return {}; }
  static void Get(const std::int64_t& v, unsigned char* out) { std::memcpy(out, &v, 8); }
  static void Set(std::int64_t& v, const unsigned char* in) { std::memcpy(&v, in, 8); }
};
template <>
struct Layout<std::int8_t> {
  static constexpr Elem elem = Elem::kI8;
  static std::vector<hsize_t> Shape() { return {}; }
  static void Get(const std::int8_t& v, unsigned char* out) { std::memcpy(out, &v, 1); }
  static void Set(std::int8_t& v, const unsigned char* in) { std::memcpy(&v, in, 1); }
};
template <std::size_t N>
struct Layout<std::array<std::int8_t, N>> {
  static constexpr Elem elem = Elem::kI8;
  static std::vector<hsize_t> Shape() { return {N}; }
  static void Get(const std::array<std::int8_t, N>& v, unsigned char* out) {
    std::memcpy(out, v.data(), N);
  }
  static void Set(std::array<std::int8_t, N>& v, const unsigned char* in) {
    std::memcpy(v.data(), in, N);
  }
};
template <int R, int C>
struct Layout<Eigen::Matrix<double, R, C>> {
  static constexpr Elem elem = Elem::kF64;
  static std::vector<hsize_t> Shape() {
    return C == 1 ? std::vector<hsize_t>{R} : std::vector<hsize_t>{R, C};
  }
  static void Get(const Eigen::Matrix<double, R, C>& m, unsigned char* out) {
    for (int i = 0; i < R; ++i) {
      for (int j = 0; j < C; ++j) std::memcpy(out + 8 * (i * C + j), &m(i, j), 8);
    }
  }
  static void Set(Eigen::Matrix<double, R, C>& m, const unsigned char* in) {
    for (int i = 0; i < R; ++i) {
      for (int j = 0; j < C; ++j) std::memcpy(&m(i, j), in + 8 * (i * C + j), 8);
    }
  }
};

template <typename M>
Column Col(const char* name, M TrialRow::*member, const char* units) {
  return Column{name,
                units,
                Layout<M>::elem,
                Layout<M>::Shape(),
                [member](const TrialRow& r, unsigned char* out) { Layout<M>::Get(r.*member, out); },
                [member](TrialRow& r, const unsigned char* in) { Layout<M>::Set(r.*member, in); }};
}

const std::vector<Column>& TrialColumns() {
  static const std::vector<Column> columns = {
      Col("point_index", &TrialRow::point_index, "1"),
      Col("trial_index", &TrialRow::trial_index, "1"),
      Col("drive_index", &TrialRow::drive_index, "1"),
      Col("status", &TrialRow::status, "1"),
      Col("converged", &TrialRow::converged, "1"),
      Col("iterations", &TrialRow::iterations, "1"),
      Col("samples_used", &TrialRow::samples_used, "1"),
      Col("R_VB_true", &TrialRow::R_VB_true, "1"),
      Col("R_VB_nominal", &TrialRow::R_VB_nominal, "1"),
      Col("R_VB_est", &TrialRow::R_VB_est, "1"),
      Col("rpy_true", &TrialRow::rpy_true, "rad"),
      Col("rpy_nominal", &TrialRow::rpy_nominal, "rad"),
      Col("rpy_est", &TrialRow::rpy_est, "rad"),
      Col("l_B_true", &TrialRow::l_B_true, "m"),
      Col("l_B_nominal", &TrialRow::l_B_nominal, "m"),
      Col("l_B_est", &TrialRow::l_B_est, "m"),
      Col("error", &TrialRow::error, kParameterUnits),
      Col("lever_arm_error_V", &TrialRow::lever_arm_error_V, "m"),
      Col("sigma", &TrialRow::sigma, kParameterUnits),
      Col("covariance", &TrialRow::covariance, "rad,rad,rad,m,m,m (row) x (column)"),
      Col("determined", &TrialRow::determined, "1"),
      Col("from_data", &TrialRow::from_data, "1"),
      Col("nees", &TrialRow::nees, "1"),
      Col("nees_dof", &TrialRow::nees_dof, "1"),
      Col("condition_number", &TrialRow::condition_number, "1"),
      Col("info_eigenvalues", &TrialRow::info_eigenvalues, "SI (1/rad^2, 1/m^2)"),
      Col("residual_rms_mps", &TrialRow::residual_rms_mps, "m/s"),
      Col("initial_error", &TrialRow::initial_error, kParameterUnits),
      Col("speed_mean_mps", &TrialRow::speed_mean_mps, "m/s"),
      Col("yaw_rate_rms_radps", &TrialRow::yaw_rate_rms_radps, "rad/s"),
      Col("pitch_rate_rms_radps", &TrialRow::pitch_rate_rms_radps, "rad/s"),
      Col("roll_rate_rms_radps", &TrialRow::roll_rate_rms_radps, "rad/s"),
      Col("nhc_violation_rms_mps", &TrialRow::nhc_violation_rms_mps, "m/s"),
      Col("vehicle_terms", &TrialRow::vehicle_terms, kVehicleTermUnits),
      Col("vehicle_terms_sigma", &TrialRow::vehicle_terms_sigma, kVehicleTermUnits),
      Col("vehicle_terms_source", &TrialRow::vehicle_terms_source, "1"),
      Col("sigma_budget", &TrialRow::sigma_budget,
          "variance by source (rows, names attribute) of rad,rad,rad,m,m,m: squared"),
  };
  return columns;
}

std::vector<std::string> ParameterNames() {
  return std::vector<std::string>(kParameterNames, kParameterNames + 6);
}

void CreateTrials(hid_t file) {
  Handle group(
      Check(H5Gcreate2(file, "trials", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /trials"),
      H5Gclose);
  WriteStringListAttribute(group, "parameters", ParameterNames());
  for (const Column& c : TrialColumns()) {
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{kChunkRows};
    for (hsize_t d : c.shape) {
      dims.push_back(d);
      max.push_back(d);
      chunk.push_back(d);
    }
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()),
                 H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    if (c.name == kPresenceColumn) H5Pset_fill_value(dcpl, H5T_NATIVE_INT64, &kUnwrittenPoint);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, kGzipLevel);
    Handle dataset(
        Check(H5Dcreate2(group, c.name, FileType(c.elem), space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
              std::string("create /trials/") + c.name),
        H5Dclose);
    WriteStringAttribute(dataset, "units", c.units);
    if (std::strcmp(c.name, "status") == 0) WriteStringAttribute(dataset, "names", StatusNames());
    if (std::strcmp(c.name, "vehicle_terms_source") == 0)
      WriteStringAttribute(dataset, "names", VehicleTermSourceNames());
    if (std::strcmp(c.name, "sigma_budget") == 0)
      WriteStringAttribute(dataset, "names", SigmaSourceNames());
  }
}

void WriteHeader(hid_t file, const ResultsHeader& h) {
  WriteStringAttribute(file, "vfe_version", h.vfe_version);
  WriteStringAttribute(file, "git_revision", h.git_revision);
  WriteStringAttribute(file, "created_utc", h.created_utc);
  WriteStringAttribute(file, "experiment_name", h.experiment_name);
  WriteStringAttribute(file, "experiment_toml", h.experiment_toml);
  WriteStringAttribute(file, "resolved_config", h.resolved_config);
  WriteStringAttribute(file, "overrides", h.overrides);
  WriteStringAttribute(file, "shard", h.shard);
  WriteAttribute(file, "master_seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, &h.master_seed);
  WriteAttribute(file, "trials_per_point", H5T_STD_I64LE, H5T_NATIVE_INT64, &h.trials_per_point);
  WriteAttribute(file, "run_time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &h.run_time_s);
  const std::int8_t complete = 0;
  WriteAttribute(file, "complete", H5T_STD_I8LE, H5T_NATIVE_INT8, &complete);

  Handle points(
      Check(H5Gcreate2(file, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /points"),
      H5Gclose);
  WriteStringListAttribute(points, "parameters", ParameterNames());
  WriteStrings(points, "swept_keys", h.swept_keys);
  WriteStrings(points, "label", h.labels);
  Handle values(
      Check(H5Gcreate2(points, "values", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create values"),
      H5Gclose);
  for (std::size_t k = 0; k < h.swept_keys.size(); ++k) {
    if (!h.swept_numbers[k].empty()) {
      const std::string units = k < h.swept_units.size() ? h.swept_units[k] : "";
      WriteDataset(values, h.swept_keys[k], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                   {h.swept_numbers[k].size()}, h.swept_numbers[k].data(), units.c_str());
    } else {
      WriteStrings(values, h.swept_keys[k], h.swept_texts[k]);
    }
  }
}

// /points/NAME of the given types and shape.
void WritePointsDataset(hid_t file, const std::string& name, hid_t file_type, hid_t mem_type,
                        const std::vector<std::size_t>& shape, const void* data,
                        const std::string& units) {
  h5::QuietErrors quiet;
  Handle points(Check(H5Gopen2(file, "points", H5P_DEFAULT), "open /points"), H5Gclose);
  WriteDataset(points, name, file_type, mem_type, std::vector<hsize_t>(shape.begin(), shape.end()),
               data, units.c_str());
}

ResultsHeader ReadHeader(hid_t file) {
  ResultsHeader h;
  h.vfe_version = ReadStringAttribute(file, "vfe_version");
  h.git_revision = ReadStringAttribute(file, "git_revision");
  h.created_utc = ReadStringAttribute(file, "created_utc");
  h.experiment_name = ReadStringAttribute(file, "experiment_name");
  h.experiment_toml = ReadStringAttribute(file, "experiment_toml");
  h.resolved_config = ReadStringAttribute(file, "resolved_config");
  h.overrides = ReadStringAttribute(file, "overrides");
  h.shard = ReadStringAttribute(file, "shard");
  h.master_seed = ReadScalarAttribute<std::uint64_t>(file, "master_seed", H5T_NATIVE_UINT64, 0);
  h.trials_per_point =
      ReadScalarAttribute<std::int64_t>(file, "trials_per_point", H5T_NATIVE_INT64, 0);
  h.run_time_s = ReadScalarAttribute<double>(file, "run_time_s", H5T_NATIVE_DOUBLE, 0.0);
  if (H5Lexists(file, "points", H5P_DEFAULT) <= 0) Fail("no /points group: not a vfe results file");
  Handle points(H5Gopen2(file, "points", H5P_DEFAULT), H5Gclose);
  h.swept_keys = ReadStrings(points, "swept_keys");
  h.labels = ReadStrings(points, "label");
  h.n_points = static_cast<std::int64_t>(h.labels.size());
  Handle values(H5Gopen2(points, "values", H5P_DEFAULT), H5Gclose);
  for (const std::string& key : h.swept_keys) {
    Handle dataset(Check(H5Dopen2(values, key.c_str(), H5P_DEFAULT), "open values/" + key),
                   H5Dclose);
    Handle type(H5Dget_type(dataset), H5Tclose);
    h.swept_units.push_back(ReadStringAttribute(dataset, "units"));
    if (H5Tget_class(type) == H5T_STRING) {
      h.swept_numbers.emplace_back();
      h.swept_texts.push_back(ReadStrings(values, key));
    } else {
      h.swept_numbers.push_back(ReadNumbers<double>(values, key, H5T_NATIVE_DOUBLE, nullptr));
      h.swept_texts.emplace_back();
    }
  }
  return h;
}

}  // namespace

bool ResultsHeader::SameExperimentAs(const ResultsHeader& o, std::string* why) const {
  auto differ = [&](const std::string& what) {
    if (why) *why = what + " differs";
    return false;
  };
  if (resolved_config != o.resolved_config) return differ("the resolved config");
  if (master_seed != o.master_seed)
    return differ("the master seed (" + std::to_string(master_seed) + " vs " +
                  std::to_string(o.master_seed) + ")");
  if (trials_per_point != o.trials_per_point) return differ("trials per point");
  if (n_points != o.n_points) return differ("the number of sweep points");
  return true;
}

ResultsWriter ResultsWriter::Create(const std::string& path, const ResultsHeader& header) {
  h5::QuietErrors quiet;
  ResultsWriter w;
  w.path_ = path;
  w.file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (w.file_ < 0) throw std::runtime_error(path + ": cannot create the results file");
  WriteHeader(w.file_, header);
  CreateTrials(w.file_);
  H5Fflush(w.file_, H5F_SCOPE_GLOBAL);
  return w;
}

ResultsWriter ResultsWriter::OpenForAppend(const std::string& path) {
  h5::QuietErrors quiet;
  ResultsWriter w;
  w.path_ = path;
  w.file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (w.file_ < 0) throw std::runtime_error(path + ": cannot open the results file for appending");
  Handle dataset(Check(H5Dopen2(w.file_, "trials/point_index", H5P_DEFAULT), path + ": no /trials"),
                 H5Dclose);
  w.rows_ = static_cast<std::int64_t>(Dims(dataset)[0]);
  // A run killed between two column writes leaves columns of different lengths: keep the common
  // length.
  for (const Column& c : TrialColumns()) {
    Handle d(
        Check(H5Dopen2(w.file_, (std::string("trials/") + c.name).c_str(), H5P_DEFAULT), c.name),
        H5Dclose);
    w.rows_ = std::min<std::int64_t>(w.rows_, static_cast<std::int64_t>(Dims(d)[0]));
  }
  return w;
}

ResultsWriter::ResultsWriter(ResultsWriter&& o) noexcept
    : file_(o.file_), rows_(o.rows_), path_(o.path_) {
  o.file_ = -1;
}

ResultsWriter& ResultsWriter::operator=(ResultsWriter&& o) noexcept {
  if (this != &o) {
    Close();
    file_ = o.file_;
    rows_ = o.rows_;
    path_ = o.path_;
    o.file_ = -1;
  }
  return *this;
}

ResultsWriter::~ResultsWriter() {
  try {
    Close();
  } catch (...) {
  }
}

void ResultsWriter::Close() {
  h5::QuietErrors quiet;
  if (file_ >= 0) {
    H5Fflush(file_, H5F_SCOPE_GLOBAL);
    H5Fclose(file_);
    file_ = -1;
  }
}

void ResultsWriter::Append(const std::vector<TrialRow>& rows) {
  std::vector<std::int64_t> slots(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) slots[i] = rows_ + static_cast<std::int64_t>(i);
  WriteRows(slots, rows);
}

void ResultsWriter::WriteRows(const std::vector<std::int64_t>& slots,
                              const std::vector<TrialRow>& rows) {
  h5::QuietErrors quiet;
  if (rows.empty()) return;
  // HDF5 walks a selection in ascending slot order: order the rows so, and select the runs of
  // consecutive slots.
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return slots[a] < slots[b]; });
  const hsize_t n = rows.size();
  const std::int64_t extent = std::max(rows_, slots[order.back()] + 1);
  std::vector<const Column*> columns;
  for (const Column& c : TrialColumns()) {
    if (c.name != kPresenceColumn) columns.push_back(&c);
  }
  for (const Column& c : TrialColumns()) {
    if (c.name == kPresenceColumn) columns.push_back(&c);  // last: the rows are complete before it
  }
  std::vector<unsigned char> buffer;
  for (const Column* c : columns) {
    const std::size_t stride = c->count() * ElemSize(c->elem);
    buffer.assign(n * stride, 0);
    for (hsize_t i = 0; i < n; ++i) c->get(rows[order[i]], buffer.data() + i * stride);
    Handle dataset(
        Check(H5Dopen2(file_, (std::string("trials/") + c->name).c_str(), H5P_DEFAULT), c->name),
        H5Dclose);
    std::vector<hsize_t> dims{static_cast<hsize_t>(extent)}, start{0}, count{0}, all{n};
    for (hsize_t d : c->shape) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
      all.push_back(d);
    }
    Check(H5Dset_extent(dataset, dims.data()), "extend", c->name);
    Handle file_space(H5Dget_space(dataset), H5Sclose);
    H5Sselect_none(file_space);
    for (std::size_t i = 0; i < order.size();) {
      std::size_t j = i + 1;
      while (j < order.size() && slots[order[j]] == slots[order[j - 1]] + 1) ++j;
      start[0] = static_cast<hsize_t>(slots[order[i]]);
      count[0] = j - i;
      Check(H5Sselect_hyperslab(file_space, H5S_SELECT_OR, start.data(), nullptr, count.data(),
                                nullptr),
            "select rows of", c->name);
      i = j;
    }
    Handle mem_space(H5Screate_simple(static_cast<int>(all.size()), all.data(), nullptr), H5Sclose);
    Check(H5Dwrite(dataset, MemType(c->elem), mem_space, file_space, H5P_DEFAULT, buffer.data()),
          "write", c->name);
  }
  rows_ = extent;
  Flush();
}

void ResultsWriter::Flush() { Check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush", path_); }

void ResultsWriter::WriteDriveExample(const DriveExample& example) {
  h5::QuietErrors quiet;
  hid_t id = H5Lexists(file_, "drives", H5P_DEFAULT) > 0
                 ? H5Gopen2(file_, "drives", H5P_DEFAULT)
                 : H5Gcreate2(file_, "drives", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  Handle drives(Check(id, "create /drives"), H5Gclose);
  id = H5Lexists(drives, "example", H5P_DEFAULT) > 0
           ? H5Gopen2(drives, "example", H5P_DEFAULT)
           : H5Gcreate2(drives, "example", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  Handle group(Check(id, "create /drives/example"), H5Gclose);
  const hsize_t n = example.t.size();
  std::vector<double> w(3 * n), nhc(2 * n);
  for (hsize_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) w[3 * i + k] = example.w_V[i][k];
    for (int k = 0; k < 2; ++k) nhc[2 * i + k] = example.nhc_violation_mps[i][k];
  }
  WriteDataset(group, "t", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, example.t.data(), "s");
  WriteDataset(group, "speed_mps", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, example.speed_mps.data(),
               "m/s");
  WriteDataset(group, "w_V", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, w.data(), "rad/s");
  WriteDataset(group, "nhc_violation_mps", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 2}, nhc.data(),
               "m/s");
  WriteStringAttribute(group, "description", example.description);
  Check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush", path_);
}

void ResultsWriter::WritePointsColumn(const std::string& name, const std::vector<double>& values,
                                      const std::vector<std::size_t>& shape,
                                      const std::string& units) {
  WritePointsDataset(file_, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, shape, values.data(), units);
  Flush();
}

void ResultsWriter::WritePointsColumn(const std::string& name,
                                      const std::vector<std::int64_t>& values,
                                      const std::vector<std::size_t>& shape,
                                      const std::string& units) {
  WritePointsDataset(file_, name, H5T_STD_I64LE, H5T_NATIVE_INT64, shape, values.data(), units);
  Flush();
}

void ResultsWriter::SetRunTime(double run_time_s) {
  h5::QuietErrors quiet;
  WriteAttribute(file_, "run_time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &run_time_s);
  Flush();
}

void ResultsWriter::SetComplete(bool complete) {
  h5::QuietErrors quiet;
  const std::int8_t value = complete ? 1 : 0;
  WriteAttribute(file_, "complete", H5T_STD_I8LE, H5T_NATIVE_INT8, &value);
  Check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush", path_);
}

ResultsHeader ReadResultsHeader(const std::string& path) {
  h5::QuietErrors quiet;
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(path + ": cannot open (not an HDF5 file?)");
  Handle file(id, H5Fclose);
  try {
    return ReadHeader(file);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

ResultsContents ReadResults(const std::string& path) {
  h5::QuietErrors quiet;
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(path + ": cannot open (not an HDF5 file?)");
  Handle file(id, H5Fclose);
  ResultsContents out;
  try {
    out.header = ReadHeader(file);
    out.complete = ReadScalarAttribute<std::int8_t>(file, "complete", H5T_NATIVE_INT8, 0) == 1;
    Handle trials(Check(H5Gopen2(file, "trials", H5P_DEFAULT), "open /trials"), H5Gclose);
    std::vector<std::vector<unsigned char>> data;
    hsize_t T = std::numeric_limits<hsize_t>::max();
    for (const Column& c : TrialColumns()) {
      Handle dataset(
          Check(H5Dopen2(trials, c.name, H5P_DEFAULT), std::string("open /trials/") + c.name),
          H5Dclose);
      const std::vector<hsize_t> dims = Dims(dataset);
      std::vector<unsigned char> buffer(dims[0] * c.count() * ElemSize(c.elem));
      if (dims[0] > 0) {
        Check(H5Dread(dataset, MemType(c.elem), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()),
              "read", c.name);
      }
      T = std::min(T, dims[0]);
      data.push_back(std::move(buffer));
    }
    std::vector<TrialRow> rows(T);
    for (std::size_t k = 0; k < TrialColumns().size(); ++k) {
      const Column& c = TrialColumns()[k];
      const std::size_t stride = c.count() * ElemSize(c.elem);
      for (hsize_t i = 0; i < T; ++i) c.set(rows[i], data[k].data() + i * stride);
    }
    // Slots never written hold point_index = -1; a virtual index's rows of a missing shard read the
    // same and stay, for the merge to name them (virtual_index.h).
    Handle presence(Check(H5Dopen2(trials, kPresenceColumn.c_str(), H5P_DEFAULT), "open"),
                    H5Dclose);
    Handle dcpl(H5Dget_create_plist(presence), H5Pclose);
    const bool is_virtual = H5Pget_layout(dcpl) == H5D_VIRTUAL;
    out.slots_in_file = static_cast<std::int64_t>(T);
    for (hsize_t i = 0; i < T; ++i) {
      if (rows[i].point_index == kUnwrittenPoint && !is_virtual) continue;
      out.rows.push_back(std::move(rows[i]));
      out.slots.push_back(static_cast<std::int64_t>(i));
    }
    if (H5Lexists(file, "drives", H5P_DEFAULT) > 0 &&
        H5Lexists(file, "drives/example", H5P_DEFAULT) > 0) {
      Handle group(H5Gopen2(file, "drives/example", H5P_DEFAULT), H5Gclose);
      DriveExample ex;
      ex.description = ReadStringAttribute(group, "description");
      ex.t = ReadNumbers<double>(group, "t", H5T_NATIVE_DOUBLE, nullptr);
      ex.speed_mps = ReadNumbers<double>(group, "speed_mps", H5T_NATIVE_DOUBLE, nullptr);
      const std::vector<double> w = ReadNumbers<double>(group, "w_V", H5T_NATIVE_DOUBLE, nullptr);
      const std::vector<double> nhc =
          ReadNumbers<double>(group, "nhc_violation_mps", H5T_NATIVE_DOUBLE, nullptr);
      for (std::size_t i = 0; i < ex.t.size(); ++i) {
        ex.w_V.emplace_back(w[3 * i], w[3 * i + 1], w[3 * i + 2]);
        ex.nhc_violation_mps.emplace_back(nhc[2 * i], nhc[2 * i + 1]);
      }
      out.example = std::move(ex);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return out;
}

}  // namespace vfe::experiments
