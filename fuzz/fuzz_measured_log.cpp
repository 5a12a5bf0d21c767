// libFuzzer target: the measured-log reader of `ehsctl identify` (parse_log, then the checks
// against the plant).
//
// The input's first line, when it starts with "#columns ", is a --columns mapping (names and
// units); the rest is the log's text. Properties:
//  - the mapping is applied or refused with std::invalid_argument; the log is read or refused
//    with LogError (an invalid_argument), and the plant checks pass or refuse with LogError;
//    nothing else escapes, nothing crashes (ASan/UBSan);
//  - a log that is read has at least kMinLogRows rows, t strictly increasing, every value
//    finite, u_sat within the spool limits, one line number per row, increasing, and p_L and
//    y_dot either absent or one per row;
//  - a refusal's message names the source.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ehs/fit/measured_log.hpp"

namespace {

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_measured_log: %s\n%.*s\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

void check_read(const ehs::fit::MeasuredLog& log, const ehs::SpoolLimits& spool) {
  const std::size_t n = log.rows();
  if (n < ehs::fit::kMinLogRows) fail("a log of fewer rows than allowed was read", std::to_string(n));
  if (log.u_sat_m.size() != n || log.y_m.size() != n || log.lines.size() != n) fail("columns of unequal length", "");
  if ((!log.p_L_pa.empty() && log.p_L_pa.size() != n) || (!log.y_dot_m_s.empty() && log.y_dot_m_s.size() != n)) {
    fail("an optional column of another length", "");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite = std::isfinite(log.t_s[i]) && std::isfinite(log.u_sat_m[i]) && std::isfinite(log.y_m[i]) &&
                        (log.p_L_pa.empty() || std::isfinite(log.p_L_pa[i])) &&
                        (log.y_dot_m_s.empty() || std::isfinite(log.y_dot_m_s[i]));
    if (!finite) fail("a non-finite value was read", std::to_string(i));
    if (i > 0 && !(log.t_s[i] > log.t_s[i - 1])) fail("t does not strictly increase", std::to_string(i));
    if (i > 0 && !(log.lines[i] > log.lines[i - 1])) fail("line numbers do not increase", std::to_string(i));
    if (log.u_sat_m[i] < spool.lower_m || log.u_sat_m[i] > spool.upper_m) fail("u_sat beyond the spool", "");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  ehs::fit::LogColumns columns;
  if (text.starts_with("#columns ")) {
    const std::size_t nl = text.find('\n');
    const std::string_view mapping = text.substr(9, nl == std::string_view::npos ? text.npos : nl - 9);
    try {
      columns.apply(mapping);
    } catch (const std::invalid_argument&) {
      return 0;
    }
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
  }
  const ehs::SpoolLimits spool{};
  ehs::fit::MeasuredLog log;
  try {
    log = ehs::fit::parse_log(text, "fuzz.csv", columns, spool);
  } catch (const ehs::fit::LogError& e) {
    if (std::string_view(e.what()).find("fuzz.csv") == std::string_view::npos) fail("a refusal without its source", e.what());
    return 0;
  }
  check_read(log, spool);
  try {
    ehs::fit::check_log_against_plant(log, 0.058, 4e6);
  } catch (const ehs::fit::LogError& e) {
    if (std::string_view(e.what()).find("fuzz.csv") == std::string_view::npos) fail("a refusal without its source", e.what());
  }
  (void)ehs::fit::time_unit_hint(log);
  return 0;
}
