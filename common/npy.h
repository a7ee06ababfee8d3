// Reading and writing NumPy .npy arrays (format versions 1-3, C order, little-endian).
// BARN stores its grids, paths and metrics as .npy; this is the one place that parses them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace barn {

// A numeric array read from a .npy file, converted to double (every BARN file holds
// int64 or float64 values, which double represents exactly within their ranges).
struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<double> values;  // row-major

  int64_t size() const;
};

// Parses .npy bytes. `source` names the file in error messages. Throws std::runtime_error
// that names the source and what is wrong (bad magic, unsupported dtype, truncated data).
NpyArray ParseNpy(const std::string& bytes, const std::string& source);
NpyArray ReadNpyFile(const std::string& path);

// Writes an int64 array of the given shape ('<i8', version 1.0), as BARN's files are.
void WriteNpyInt64(const std::string& path, const std::vector<int64_t>& shape,
                   const std::vector<int64_t>& values);
void WriteNpyFloat64(const std::string& path, const std::vector<int64_t>& shape,
                     const std::vector<double>& values);

// Reads a whole file into memory; throws naming the path when it cannot be read.
std::string ReadFileBytes(const std::string& path);

}  // namespace barn
