// Included before toml++ in the fuzz build (clang -include), so that the fuzzed parser behaves
// as the one ehsctl ships: Debian's libtomlplusplus (3.3.0), built by GCC with NDEBUG.
//
// toml++ states its internal preconditions as TOML_ASSERT_ASSUME(...): an assert() in a
// debug build, and TOML_ASSUME in a release build, which is empty under GCC. Two of them do
// not hold on malformed input, and the shipped parser then reports an ordinary parse_error on
// the next line (found by this fuzzer; both inputs are regression cases in
// tests/data/bad_scenarios/fuzz_*):
//   - parse_key(): "is_bare_key_character(*cp) || is_string_delimiter(*cp)", for "[`x]";
//     upstream fixed it in marzer/tomlplusplus PR #301;
//   - parse_time(): "is_decimal_digit(*cp)", for "a = 1979-05-27Tx".
// So the assertions are compiled out here as in the release library. Real undefined behaviour
// (TOML_UNREACHABLE, out-of-bounds reads) is still caught by UBSan and ASan.
#pragma once
#define TOML_ASSERT(expr) static_cast<void>(0)
