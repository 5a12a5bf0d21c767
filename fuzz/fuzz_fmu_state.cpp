// libFuzzer target: the FMUs' saved states (fmi2DeSerializeFMUstate, then fmi2SetFMUstate,
// fmi2DoStep and every output), for the three FMUs at once: ehs/fmi/fmu.cpp is compiled once
// per kind with its fmi2 functions renamed k0_, k1_, k2_ (fuzz/fmi2_rename.hpp).
//
// Input: byte 0 picks the FMU (mod 3); bit 0 of byte 1 asks for the header to be made valid
// (magic, version, kind, size and interface hash set, the checksum recomputed), so that the
// fields behind the checksum are fuzzed too; the rest is the state's bytes. Properties checked
// on every input:
//  - nothing crashes, nothing leaks, no undefined behaviour (ASan + UBSan);
//  - a state fmi2DeSerializeFMUstate accepts, fmi2SetFMUstate accepts too, and
//    fmi2SerializeFMUstate gives back the same bytes;
//  - no value is returned with fmi2OK unless it is finite, before or after a step;
//  - a refused state changes nothing: the instance's outputs are what they were.
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ehs/fmi/fmi2/fmi2FunctionTypes.h"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/fmi/fmu_state.hpp"
#include "ehs/io/scenario_file.hpp"

#define EHS_DECLARE(prefix)                                                                            \
  extern "C" fmi2InstantiateTYPE prefix##fmi2Instantiate;                                              \
  extern "C" fmi2FreeInstanceTYPE prefix##fmi2FreeInstance;                                            \
  extern "C" fmi2SetupExperimentTYPE prefix##fmi2SetupExperiment;                                      \
  extern "C" fmi2EnterInitializationModeTYPE prefix##fmi2EnterInitializationMode;                      \
  extern "C" fmi2ExitInitializationModeTYPE prefix##fmi2ExitInitializationMode;                        \
  extern "C" fmi2GetRealTYPE prefix##fmi2GetReal;                                                      \
  extern "C" fmi2GetIntegerTYPE prefix##fmi2GetInteger;                                                \
  extern "C" fmi2GetBooleanTYPE prefix##fmi2GetBoolean;                                                \
  extern "C" fmi2DoStepTYPE prefix##fmi2DoStep;                                                        \
  extern "C" fmi2GetFMUstateTYPE prefix##fmi2GetFMUstate;                                              \
  extern "C" fmi2SetFMUstateTYPE prefix##fmi2SetFMUstate;                                              \
  extern "C" fmi2FreeFMUstateTYPE prefix##fmi2FreeFMUstate;                                            \
  extern "C" fmi2SerializedFMUstateSizeTYPE prefix##fmi2SerializedFMUstateSize;                        \
  extern "C" fmi2SerializeFMUstateTYPE prefix##fmi2SerializeFMUstate;                                  \
  extern "C" fmi2DeSerializeFMUstateTYPE prefix##fmi2DeSerializeFMUstate;                              \
  extern "C" fmi2GetRealStatusTYPE prefix##fmi2GetRealStatus;
EHS_DECLARE(k0_)
EHS_DECLARE(k1_)
EHS_DECLARE(k2_)

namespace {

struct Api {
  fmi2InstantiateTYPE* instantiate;
  fmi2FreeInstanceTYPE* free_instance;
  fmi2SetupExperimentTYPE* setup;
  fmi2EnterInitializationModeTYPE* enter;
  fmi2ExitInitializationModeTYPE* exit;
  fmi2GetRealTYPE* get_real;
  fmi2GetIntegerTYPE* get_integer;
  fmi2GetBooleanTYPE* get_boolean;
  fmi2DoStepTYPE* do_step;
  fmi2GetFMUstateTYPE* get_state;
  fmi2SetFMUstateTYPE* set_state;
  fmi2FreeFMUstateTYPE* free_state;
  fmi2SerializedFMUstateSizeTYPE* size;
  fmi2SerializeFMUstateTYPE* serialize;
  fmi2DeSerializeFMUstateTYPE* deserialize;
  fmi2GetRealStatusTYPE* real_status;
};
#define EHS_API_OF(prefix)                                                                                       \
  Api {                                                                                                          \
    prefix##fmi2Instantiate, prefix##fmi2FreeInstance, prefix##fmi2SetupExperiment,                              \
        prefix##fmi2EnterInitializationMode, prefix##fmi2ExitInitializationMode, prefix##fmi2GetReal,           \
        prefix##fmi2GetInteger, prefix##fmi2GetBoolean, prefix##fmi2DoStep, prefix##fmi2GetFMUstate,             \
        prefix##fmi2SetFMUstate, prefix##fmi2FreeFMUstate, prefix##fmi2SerializedFMUstateSize,                  \
        prefix##fmi2SerializeFMUstate, prefix##fmi2DeSerializeFMUstate, prefix##fmi2GetRealStatus                \
  }
const Api kApis[3] = {EHS_API_OF(k0_), EHS_API_OF(k1_), EHS_API_OF(k2_)};

char g_last_message[4096] = "";  // what the FMU logged last, for the report of a failure

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_fmu_state: %s\n  the FMU's last message: %s\n", what, g_last_message);
  std::abort();
}

void quiet_logger(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String message, ...) {
  va_list args;
  va_start(args, message);
  std::vsnprintf(g_last_message, sizeof g_last_message, message, args);
  va_end(args);
}
const fmi2CallbackFunctions kCallbacks{quiet_logger, nullptr, nullptr, nullptr, nullptr};

struct Kind {
  std::string guid;
  std::uint64_t interface_hash = 0;
  std::vector<fmi2ValueReference> reals, integers, booleans;
};
Kind g_kinds[3];
std::string g_uri;

std::uint64_t hash_text(const std::string& s) {  // fmu.cpp's interface hash of the GUID
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

/// Every value an importer can read, with fmi2OK only if each is finite.
void check_outputs(const Api& api, fmi2Component c, const Kind& k) {
  std::vector<double> r(k.reals.size());
  if (api.get_real(c, k.reals.data(), r.size(), r.data()) == fmi2OK) {
    for (const double x : r) {
      if (!std::isfinite(x)) fail("fmi2GetReal returned fmi2OK with a value that is not finite");
    }
  }
  std::vector<fmi2Integer> i(k.integers.size() + 1);
  (void)api.get_integer(c, k.integers.data(), k.integers.size(), i.data());
  std::vector<fmi2Boolean> b(k.booleans.size() + 1);
  (void)api.get_boolean(c, k.booleans.data(), k.booleans.size(), b.data());
  double t = 0.0;
  if (api.real_status(c, fmi2LastSuccessfulTime, &t) == fmi2OK && !std::isfinite(t)) {
    fail("fmi2GetRealStatus returned a time that is not finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ehs_fuzz_fmu_state_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const ehs::Scenario s = ehs::io::builtin_scenario();  // no table reference or load: as an FMU carries it
  std::ofstream(dir / "scenario.toml") << ehs::io::to_toml(s);
  g_uri = "file://" + dir.string();
  for (int k = 0; k < 3; ++k) {
    const ehs::fmi::ModelInfo info = ehs::fmi::model_info(ehs::fmi::kAllFmuKinds[k], s);
    g_kinds[k].guid = info.guid;
    g_kinds[k].interface_hash = hash_text(info.guid);
    for (const auto& v : info.variables) {
      auto& list = v.type == ehs::fmi::VarType::real ? g_kinds[k].reals
                   : v.type == ehs::fmi::VarType::integer ? g_kinds[k].integers
                                                          : g_kinds[k].booleans;
      list.push_back(v.vr);
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const int k = data[0] % 3;
  const bool fix_header = (data[1] & 1) != 0;
  const Api& api = kApis[k];
  const Kind& kind = g_kinds[k];
  std::vector<unsigned char> bytes(data + 2, data + size);
  if (fix_header && bytes.size() >= ehs::fmi::state::kHeaderSize) {
    namespace st = ehs::fmi::state;
    st::store_u64(bytes.data(), st::kMagic);
    for (int i = 0; i < 4; ++i) bytes[8 + i] = static_cast<unsigned char>((st::kFormatVersion >> (8 * i)) & 0xFF);
    for (int i = 0; i < 4; ++i) bytes[12 + i] = static_cast<unsigned char>((static_cast<unsigned>(k) >> (8 * i)) & 0xFF);
    st::store_u64(bytes.data() + 16, bytes.size());
    st::store_u64(bytes.data() + 24, kind.interface_hash);
    st::store_u64(bytes.data() + st::kChecksumOffset, st::checksum(bytes.data(), bytes.size()));
  }

  fmi2Component c = api.instantiate("fuzz", fmi2CoSimulation, kind.guid.c_str(), g_uri.c_str(), &kCallbacks,
                                    fmi2False, fmi2False);
  if (c == nullptr) fail("fmi2Instantiate refused the built-in scenario");
  if (api.setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK || api.enter(c) != fmi2OK || api.exit(c) != fmi2OK) {
    fail("initialization failed");
  }
  if (api.do_step(c, 0.0, 1e-4, fmi2True) != fmi2OK) fail("a first step failed");
  std::vector<double> before(kind.reals.size());
  if (api.get_real(c, kind.reals.data(), before.size(), before.data()) != fmi2OK) fail("fmi2GetReal failed");

  fmi2FMUstate state = nullptr;
  const fmi2Status st =
      api.deserialize(c, reinterpret_cast<const fmi2Byte*>(bytes.data()), bytes.size(), &state);
  if (st == fmi2OK) {
    if (state == nullptr) fail("fmi2DeSerializeFMUstate gave fmi2OK and no state");
    std::size_t n = 0;
    if (api.size(c, state, &n) != fmi2OK || n != bytes.size()) fail("the state's size is not the bytes'");
    std::vector<fmi2Byte> again(n);
    if (api.serialize(c, state, again.data(), n) != fmi2OK || std::memcmp(again.data(), bytes.data(), n) != 0) {
      fail("fmi2SerializeFMUstate did not give back the bytes");
    }
    if (api.set_state(c, state) != fmi2OK) fail("fmi2SetFMUstate refused a state fmi2DeSerializeFMUstate accepted");
    check_outputs(api, c, kind);
    double t = 0.0;
    if (api.real_status(c, fmi2LastSuccessfulTime, &t) != fmi2OK) fail("no time");
    for (const double h : {1e-4, 0.05}) {
      const fmi2Status s = api.do_step(c, t, h, fmi2True);
      if (s != fmi2OK && s != fmi2Warning && s != fmi2Error) fail("fmi2DoStep returned a status it never should");
      check_outputs(api, c, kind);
      if (s != fmi2OK) break;
      t += h;
    }
    // A state of the instance now can be saved and restored.
    fmi2FMUstate now = nullptr;
    if (api.get_state(c, &now) == fmi2OK) {
      if (api.set_state(c, now) != fmi2OK) fail("fmi2SetFMUstate refused a state fmi2GetFMUstate made");
      (void)api.free_state(c, &now);
    }
    (void)api.free_state(c, &state);
  } else {
    if (state != nullptr) fail("fmi2DeSerializeFMUstate refused the bytes but gave a state");
    std::vector<double> after(kind.reals.size());
    if (api.get_real(c, kind.reals.data(), after.size(), after.data()) != fmi2OK) fail("fmi2GetReal failed after a refusal");
    if (std::memcmp(after.data(), before.data(), after.size() * sizeof(double)) != 0) {
      fail("a refused state changed the instance's values");
    }
  }
  api.free_instance(c);
  return 0;
}
