/// @file fuzz_tir.cpp
/// The `.tir` reader: parseTirText and MfTyre::fromTir on arbitrary text. Only InputError may
/// leave them; a tyre they accept must pass firstNonFiniteOutput() (fromTir promises it).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const motomu::TirFile tir = motomu::parseTirText(text, "fuzz.tir");
    const motomu::MfTyre tyre = motomu::MfTyre::fromTir(tir);
    if (!tyre.firstNonFiniteOutput().empty()) std::abort();
  } catch (const motomu::InputError&) {
  }
  return 0;
}
