#pragma once
// Grids as NumPy .npy files (format 1.0, little-endian float64, C order), so anyone can load a
// run's maps with numpy.load and redraw them. Host-side only.
#include <string>
#include <vector>

namespace dfcov::sim {

// `values` holds rows × cols numbers, row-major; the file's shape is (rows, cols). Empty on
// success, else a message that names the file.
std::string write_npy_grid(const std::string& path, const std::vector<double>& values, int rows, int cols);

}  // namespace dfcov::sim
