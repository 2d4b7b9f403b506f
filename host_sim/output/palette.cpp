#include <array>

#include "output/colour.hpp"

namespace dfcov::sim::plot_detail {

namespace {
constexpr Rgb from_hex(unsigned hex) {
  return Rgb{static_cast<double>((hex >> 16U) & 0xFFU) / 255.0,
             static_cast<double>((hex >> 8U) & 0xFFU) / 255.0,
             static_cast<double>(hex & 0xFFU) / 255.0};
}

constexpr std::array<Rgb, kPaletteSize> kTab10 = {
    from_hex(0x1f77b4), from_hex(0xff7f0e), from_hex(0x2ca02c), from_hex(0xd62728),
    from_hex(0x9467bd), from_hex(0x8c564b), from_hex(0xe377c2), from_hex(0x7f7f7f),
    from_hex(0xbcbd22), from_hex(0x17becf),
};
}  // namespace

Rgb palette_colour(std::size_t index) { return kTab10[index % kPaletteSize]; }

}  // namespace dfcov::sim::plot_detail
