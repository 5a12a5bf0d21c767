// MAT-file v5 from ehsctl's CSV tables, with matio.
#include "ehs/io/mat_file.hpp"

#include <dlfcn.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>
#include <matio.h>

#include "ehs/io/table.hpp"

namespace ehs::io {
namespace {

bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  if (s == "inf" || s == "-inf" || s == "nan") {
    out = s == "nan" ? std::nan("") : (s[0] == '-' ? -HUGE_VAL : HUGE_VAL);
    return true;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string identifier(const std::string& header, std::size_t index) {
  std::string id;
  for (const char c : header) id += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
  if (id.empty() || std::isalpha(static_cast<unsigned char>(id[0])) == 0) id = fmt::format("c{}_{}", index, id);
  return id.substr(0, 63);  // MATLAB's namelengthmax
}

// matio is opened (dlopen) when a MAT-file is first written, not linked: through HDF5 it
// pulls in about 30 libraries (libcurl, GnuTLS, Kerberos, LDAP, ...), whose loading and
// relocation cost every start of ehsctl about 10 ms, 40 % of `ehsctl --version`, though few
// commands write a MAT-file. The pointers take their types from matio.h, so a mismatch with the
// header does not compile. EHS_MATIO_SONAME is the linked library's soname (CMakeLists.txt).
struct Matio {
  decltype(&::Mat_CreateVer) create_ver = nullptr;
  decltype(&::Mat_Close) close = nullptr;
  decltype(&::Mat_VarCreate) var_create = nullptr;
  decltype(&::Mat_VarFree) var_free = nullptr;
  decltype(&::Mat_VarSetCell) var_set_cell = nullptr;
  decltype(&::Mat_VarWrite) var_write = nullptr;
};

template <typename F>
void bind(void* lib, F& f, const char* name) {
  void* p = ::dlsym(lib, name);
  if (p == nullptr) throw std::runtime_error(fmt::format("MAT-file output: {} has no {}", EHS_MATIO_SONAME, name));
  f = reinterpret_cast<F>(p);
}

// Throws std::runtime_error if matio cannot be opened; the next call tries again.
const Matio& matio() {
  static const Matio m = [] {
    void* lib = ::dlopen(EHS_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* why = ::dlerror();
      throw std::runtime_error(fmt::format("MAT-file output needs matio ({}): {}", EHS_MATIO_SONAME,
                                           why != nullptr ? why : "not found"));
    }
    Matio r;
    bind(lib, r.create_ver, "Mat_CreateVer");
    bind(lib, r.close, "Mat_Close");
    bind(lib, r.var_create, "Mat_VarCreate");
    bind(lib, r.var_free, "Mat_VarFree");
    bind(lib, r.var_set_cell, "Mat_VarSetCell");
    bind(lib, r.var_write, "Mat_VarWrite");
    return r;  // the library stays open for the process's life
  }();
  return m;
}

struct MatCloser {
  void operator()(mat_t* m) const { matio().close(m); }
};

}  // namespace

TableFormat parse_table_format(std::string_view text) {
  if (text == "csv") return TableFormat::csv;
  if (text == "mat") return TableFormat::mat;
  if (text == "both") return TableFormat::both;
  if (text == "npy") return TableFormat::npy;
  throw std::invalid_argument(fmt::format("--format {}: must be csv, mat, both or npy", text));
}

std::string table_file(std::string_view stem, TableFormat format) {
  if (format == TableFormat::npy && stem == "timeseries") return "timeseries.npy";
  return fmt::format("{}.{}", stem, format == TableFormat::mat ? "mat" : "csv");
}

std::string table_files_text(std::string_view stem, TableFormat format) {
  if (format == TableFormat::both) return fmt::format("{0}.csv, {0}.mat", stem);
  return table_file(stem, format);
}

void write_mat_from_csv(const std::filesystem::path& csv, const std::filesystem::path& mat) {
  const Matio& mx = matio();
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", csv.string()));
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(fmt::format("{} is empty", csv.string()));
  const std::vector<std::string> headers = split_csv_line(line);
  std::vector<std::vector<std::string>> text(headers.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells = split_csv_line(line);
    cells.resize(headers.size());
    for (std::size_t j = 0; j < headers.size(); ++j) text[j].push_back(std::move(cells[j]));
  }
  std::unique_ptr<mat_t, MatCloser> file(mx.create_ver(mat.c_str(), nullptr, MAT_FT_MAT5));
  if (!file) throw std::runtime_error(fmt::format("cannot create {}", mat.string()));
  const std::size_t rows = text.empty() ? 0 : text[0].size();
  for (std::size_t j = 0; j < headers.size(); ++j) {
    const std::string name = identifier(headers[j], j);
    std::vector<double> numbers(rows);
    bool numeric = true;
    for (std::size_t i = 0; i < rows && numeric; ++i) numeric = parse_number(text[j][i], numbers[i]);
    std::size_t dims[2] = {rows, 1};
    matvar_t* var = nullptr;
    if (numeric) {
      var = mx.var_create(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, numbers.data(), 0);
    } else {
      var = mx.var_create(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
      for (std::size_t i = 0; var != nullptr && i < rows; ++i) {
        std::string& s = text[j][i];
        std::size_t cdims[2] = {1, s.size()};
        // MAT_F_DONT_COPY_DATA is not given: matio copies the characters.
        matvar_t* cell = mx.var_create(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, cdims, s.data(), 0);
        mx.var_set_cell(var, static_cast<int>(i), cell);
      }
    }
    if (var == nullptr) throw std::runtime_error(fmt::format("{}: cannot make the variable {}", mat.string(), name));
    const int err = mx.var_write(file.get(), var, MAT_COMPRESSION_NONE);
    mx.var_free(var);
    if (err != 0) throw std::runtime_error(fmt::format("cannot write {} to {}", name, mat.string()));
  }
}

void apply_table_format(const std::filesystem::path& dir, TableFormat format) {
  if (format == TableFormat::csv || format == TableFormat::npy) return;  // npy: written as it ran
  std::vector<std::filesystem::path> csvs;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".csv") csvs.push_back(e.path());
  }
  for (const auto& csv : csvs) {
    write_mat_from_csv(csv, std::filesystem::path(csv).replace_extension(".mat"));
    if (format == TableFormat::mat) std::filesystem::remove(csv);
  }
}

void write_mat_variables(const std::filesystem::path& mat, const std::vector<MatMatrix>& matrices,
                         const std::vector<MatStrings>& strings) {
  const Matio& mx = matio();
  std::unique_ptr<mat_t, MatCloser> file(mx.create_ver(mat.c_str(), nullptr, MAT_FT_MAT5));
  if (!file) throw std::runtime_error(fmt::format("cannot create {}", mat.string()));
  const auto write = [&](matvar_t* var, const std::string& name) {
    if (var == nullptr) throw std::runtime_error(fmt::format("{}: cannot make the variable {}", mat.string(), name));
    const int err = mx.var_write(file.get(), var, MAT_COMPRESSION_NONE);
    mx.var_free(var);
    if (err != 0) throw std::runtime_error(fmt::format("cannot write {} to {}", name, mat.string()));
  };
  for (const MatMatrix& m : matrices) {
    std::size_t dims[2] = {m.rows, m.cols};
    std::vector<double> re = m.real, im = m.imag;
    if (m.imag.empty()) {
      write(mx.var_create(m.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, re.data(), 0), m.name);
    } else {
      mat_complex_split_t z{re.data(), im.data()};
      write(mx.var_create(m.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_COMPLEX), m.name);
    }
  }
  for (const MatStrings& s : strings) {
    std::size_t dims[2] = {s.values.size(), 1};
    matvar_t* var = mx.var_create(s.name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
    for (std::size_t i = 0; var != nullptr && i < s.values.size(); ++i) {
      std::string text = s.values[i];
      std::size_t cdims[2] = {1, text.size()};
      mx.var_set_cell(var, static_cast<int>(i), mx.var_create(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, cdims, text.data(), 0));
    }
    write(var, s.name);
  }
}

}  // namespace ehs::io
