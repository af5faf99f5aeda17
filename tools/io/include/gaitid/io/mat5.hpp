#pragma once
// A reader for MATLAB 5 (Level 5) MAT-files: the numeric matrices of a file, by name.
//
// Supports: the 128-byte header in either byte order, miMATRIX elements (also inside
// zlib-compressed miCOMPRESSED elements, as MATLAB >= 7 writes them), the small-element format,
// numeric classes double, single and the integer classes (converted to double), real or complex,
// any number of dimensions. Arrays of other classes (char, struct, cell, sparse, object) are
// listed in `Mat5File::skipped` and refused by `get` with a message naming their class.
// Every malformed input is a ReadError naming the file, the byte offset and what is wrong.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gaitid/io/error.hpp"

namespace gaitid::io {

/// One numeric array, column-major, converted to double.
struct MatArray {
  std::string name;
  int mx_class = 0;                 ///< MATLAB array class (6 = double, 7 = single, 8..15 integers)
  bool complex = false;
  std::vector<std::size_t> dims;    ///< as stored (at least 2)
  std::vector<double> real;         ///< prod(dims) values, column-major
  std::vector<double> imag;         ///< empty unless complex

  std::size_t rows() const { return dims.empty() ? 0 : dims[0]; }
  /// Product of all dimensions after the first (the columns of a 2-D matrix).
  std::size_t cols() const;
  std::size_t size() const { return real.size(); }
  /// Element (r, c) of a 2-D array (throws std::out_of_range).
  double at(std::size_t r, std::size_t c) const;
  /// Column c of a 2-D array.
  std::vector<double> column(std::size_t c) const;
};

/// An array the reader does not convert (class other than numeric).
struct MatSkipped {
  std::string name;
  int mx_class = 0;
  std::string class_name;  ///< e.g. "struct", "cell", "char", "sparse"
};

struct Mat5File {
  std::string source;
  std::string header_text;          ///< the 116-byte descriptive text, right-trimmed
  bool big_endian = false;
  std::vector<MatArray> arrays;     ///< numeric arrays in file order
  std::vector<MatSkipped> skipped;  ///< arrays of unsupported classes

  /// nullptr when no numeric array has that name.
  const MatArray* find(const std::string& name) const;
  /// Throws ReadError naming the file and listing the variables (or the unsupported class).
  const MatArray& get(const std::string& name) const;
};

/// Limits that keep a hostile file from exhausting memory.
struct Mat5Options {
  std::size_t max_inflated_bytes = std::size_t(1) << 30;  ///< per compressed element
};

Mat5File read_mat5(const std::string& path, const Mat5Options& options = {});
Mat5File parse_mat5(const std::uint8_t* data, std::size_t size, const std::string& source_name,
                    const Mat5Options& options = {});

/// The name of a MATLAB array class number ("double", "struct", ...; "class N" when unknown).
std::string mat5_class_name(int mx_class);

}  // namespace gaitid::io
