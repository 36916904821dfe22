// A small, strict reader of NumPy .npy files holding little-endian float64 arrays (dtype '<f8'), as
// in comma2k19. Format: magic "\x93NUMPY", version 1.0/2.0/3.0, a header length (uint16 for 1.0,
// uint32 after), then a Python dict literal with 'descr', 'fortran_order' and 'shape', then the raw
// data. Anything else (another dtype, object arrays, a truncated file) is an error naming the file.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace vfe {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<double> data;  // always C order (row-major): element (i, j) at i * shape[1] + j

  std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  std::size_t cols() const { return shape.size() < 2 ? 1 : shape[1]; }
  double operator()(std::size_t i, std::size_t j) const { return data[i * cols() + j]; }
};

// Reads a float64 little-endian array of rank 1 or 2; Fortran-order files are transposed into C
// order. Throws std::runtime_error("PATH: ...") on anything else.
NpyArray ReadNpyFloat64(const std::string& path);

// Parses the bytes of a .npy file already in memory (`path` names it in messages).
NpyArray ParseNpyFloat64(const std::string& bytes, const std::string& path);

}  // namespace vfe
