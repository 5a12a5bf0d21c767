#pragma once
/// \file MAT-file output for MATLAB users: the CSV tables ehsctl writes (timeseries.csv,
/// table.csv) as MAT-file v5, one variable per column (matio).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ehs::io {

/// `--format` of run, reproduce and compare.
enum class TableFormat {
  csv,   ///< CSV only (the default; what the output contract names)
  mat,   ///< MAT-file v5 instead of the CSV (summary.json names the .mat)
  both,  ///< both, side by side
  npy,   ///< `ehsctl run` only: the time series as timeseries.npy, written as the run goes
         ///< (csv_writer.hpp), instead of the CSV; no conversion afterwards
};
/// "csv", "mat", "both" or "npy"; throws std::invalid_argument naming the allowed values.
[[nodiscard]] TableFormat parse_table_format(std::string_view text);
/// The file name a table `stem` ("timeseries") gets in summary.json under `format`.
[[nodiscard]] std::string table_file(std::string_view stem, TableFormat format);
/// The files of `stem` that `format` writes, as a message names them: "timeseries.csv", or
/// "timeseries.csv, timeseries.mat" for both.
[[nodiscard]] std::string table_files_text(std::string_view stem, TableFormat format);

/// Writes the columns of `csv` (a header row, then rows) to `mat`: a column whose every cell
/// is a number becomes a double column vector, any other a cell array of strings; each is
/// named by its header, made a MATLAB identifier (letters, digits and '_', a letter first).
/// Throws std::runtime_error naming the file.
void write_mat_from_csv(const std::filesystem::path& csv, const std::filesystem::path& mat);

/// Applies `format` to every *.csv under `dir` (recursively): writes X.mat beside X.csv
/// (mat, both), then removes X.csv (mat).
void apply_table_format(const std::filesystem::path& dir, TableFormat format);

/// A named matrix for write_mat_variables: rows × cols in column-major order (MATLAB's), real
/// or, when `imag` is not empty, complex.
struct MatMatrix {
  std::string name;
  std::size_t rows = 0, cols = 0;
  std::vector<double> real, imag;
};
/// A named column cell array of strings (state names, units).
struct MatStrings {
  std::string name;
  std::vector<std::string> values;
};
/// Writes the matrices and string lists to `mat` as MAT-file v5 variables (linearization.mat:
/// A, B, C, D, state_names, ... for MATLAB's ss(A,B,C,D)). Throws std::runtime_error naming the
/// file.
void write_mat_variables(const std::filesystem::path& mat, const std::vector<MatMatrix>& matrices,
                         const std::vector<MatStrings>& strings);

}  // namespace ehs::io
