#include "experiments/import/log_import_npy.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace vfe {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the .npy reader assumes a little-endian host");

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error(path + ": not a float64 .npy array: " + problem);
}

// The text after "'key':" in the header dict, with leading spaces removed.
std::string ValueOf(const std::string& header, const std::string& key, const std::string& path) {
  const std::string quoted = "'" + key + "':";
  std::size_t at = header.find(quoted);
  if (at == std::string::npos) Fail(path, "header has no '" + key + "' (header: " + header + ")");
  at += quoted.size();
  while (at < header.size() && header[at] == ' ') ++at;
  return header.substr(at);
}

}  // namespace

NpyArray ParseNpyFloat64(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) {
    Fail(path, "missing the \\x93NUMPY magic");
  }
  const unsigned major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_length = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) |
                    (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) Fail(path, "truncated header");
    for (int i = 0; i < 4; ++i) {
      header_length |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i]))
                       << (8 * i);
    }
    offset = 12;
  } else {
    Fail(path, "unsupported format version " + std::to_string(major));
  }
  if (bytes.size() < offset + header_length) Fail(path, "truncated header");
  const std::string header = bytes.substr(offset, header_length);
  offset += header_length;

  const std::string descr = ValueOf(header, "descr", path);
  if (descr.compare(0, 6, "'<f8',") != 0 && descr.compare(0, 5, "'<f8'") != 0) {
    Fail(path, "dtype must be '<f8' (little-endian float64), header: " + header);
  }
  const std::string order = ValueOf(header, "fortran_order", path);
  bool fortran_order;
  if (order.compare(0, 4, "True") == 0) {
    fortran_order = true;
  } else if (order.compare(0, 5, "False") == 0) {
    fortran_order = false;
  } else {
    Fail(path, "bad fortran_order in header: " + header);
  }
  const std::string shape_text = ValueOf(header, "shape", path);
  if (shape_text.empty() || shape_text[0] != '(') Fail(path, "bad shape in header: " + header);
  const std::size_t close = shape_text.find(')');
  if (close == std::string::npos) Fail(path, "bad shape in header: " + header);
  NpyArray array;
  {
    std::string inner = shape_text.substr(1, close - 1);
    std::stringstream in(inner);
    std::string item;
    while (std::getline(in, item, ',')) {
      std::size_t first = item.find_first_not_of(' ');
      if (first == std::string::npos) continue;  // the trailing comma of "(1200,)"
      std::size_t used = 0;
      unsigned long long n = 0;
      try {
        n = std::stoull(item.substr(first), &used);
      } catch (const std::exception&) {
        Fail(path, "bad shape in header: " + header);
      }
      if (item.find_first_not_of(' ', first + used) != std::string::npos) {
        Fail(path, "bad shape in header: " + header);
      }
      array.shape.push_back(static_cast<std::size_t>(n));
    }
  }
  if (array.shape.size() != 1 && array.shape.size() != 2) {
    Fail(path, "rank must be 1 or 2, header: " + header);
  }
  const std::size_t count = array.rows() * array.cols();
  if (bytes.size() - offset != count * sizeof(double)) {
    Fail(path, "data size " + std::to_string(bytes.size() - offset) +
                   " bytes does not match shape (" + std::to_string(count * sizeof(double)) +
                   " bytes expected)");
  }
  array.data.resize(count);
  if (!fortran_order || array.shape.size() == 1) {
    std::memcpy(array.data.data(), bytes.data() + offset, count * sizeof(double));
  } else {
    const std::size_t rows = array.rows(), cols = array.cols();
    const char* src = bytes.data() + offset;
    for (std::size_t j = 0; j < cols; ++j) {
      for (std::size_t i = 0; i < rows; ++i) {
        std::memcpy(&array.data[i * cols + j], src + (j * rows + i) * sizeof(double),
                    sizeof(double));
      }
    }
  }
  return array;
}

NpyArray ReadNpyFloat64(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseNpyFloat64(bytes, path);
}

}  // namespace vfe
