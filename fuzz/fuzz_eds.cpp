/// \file fuzz_eds.cpp
/// libFuzzer target: CiA 306 EDS/DCF files (can::EdsFile::parse, what
/// EdsFile::load runs on a file's text; docs/canopen.md §EDS/DCF import), and
/// the checks a bus description runs against a parsed file (check_pdo_entry,
/// check_sdo_write, default_integer) on every object it holds.
///
/// A normal outcome is a parsed file or the reader's documented error,
/// can::EdsError. What it promises about a parsed file — objects sorted by
/// (index, sub) without duplicates, find() returns each of them — is checked;
/// anything else escaping is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "pkm/can/eds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const pkm::can::EdsFile eds = pkm::can::EdsFile::parse(text, "fuzz.eds");
    const auto& objects = eds.objects();
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const pkm::can::EdsObject& o = objects[k];
      if (k > 0) {
        const pkm::can::EdsObject& p = objects[k - 1];
        if (!(p.index < o.index || (p.index == o.index && p.sub < o.sub))) __builtin_trap();
      }
      if (eds.find(o.index, o.sub) != &o) __builtin_trap();
      (void)eds.default_integer(o.index, o.sub, 11);
      const int bits = pkm::can::bit_size(o.type);
      (void)pkm::can::check_pdo_entry(eds, o.index, o.sub, static_cast<std::uint8_t>(bits), pkm::can::PdoDirection::kRpdo);
      (void)pkm::can::check_pdo_entry(eds, o.index, o.sub, static_cast<std::uint8_t>(bits), pkm::can::PdoDirection::kTpdo);
      (void)pkm::can::check_sdo_write(eds, o.index, o.sub, static_cast<std::uint8_t>(bits / 8));
    }
    (void)eds.product_name();
    (void)eds.vendor_name();
  } catch (const pkm::can::EdsError&) {
  }
  return 0;
}
