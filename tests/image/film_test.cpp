// image/film: where a film's planes live. A plane from 512 KiB up starts on a 2 MiB huge page
// (one fault instead of 4 KiB ones, image/film.cpp), and holds exactly its pixels.
#include "image/film.h"

#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

namespace zs {
namespace {

constexpr uintptr_t huge_page = uintptr_t{2} << 20;

uintptr_t address(const void* p) { return reinterpret_cast<uintptr_t>(p); }

TEST(Film, PlanesFromHalfAMebibyteStartOnAHugePage) {
  // 512² sRGB codes are 768 KiB and its depth plane 1 MiB: both under a huge page, both past
  // the threshold, so both 2 MiB aligned (core/pages aligns only what it offers as huge pages).
  FilmPlanes planes = FilmPlanes::srgb8_only();
  planes.depth = true;
  Film film(512, 512, planes, Film::Fill::unset);
  EXPECT_EQ(address(film.srgb8_bytes()) % huge_page, 0u);
  EXPECT_EQ(address(&film.depth(0, 0)) % huge_page, 0u);
  // Every pixel is there, row-major from the top-left, 3 bytes each.
  film.srgb8(511, 511) = {7, 8, 9};
  film.srgb8(0, 1) = {4, 5, 6};
  EXPECT_EQ(film.srgb8_bytes()[3 * (512 * 512) - 1], 9);
  EXPECT_EQ(film.srgb8_bytes()[3 * 512], 4);
  film.depth(511, 511) = 2.5f;
  EXPECT_EQ(film.depth(511, 511), 2.5f);
}

TEST(Film, AFilledFilmReadsAsMissesEverywhere) {
  Film film(300, 200);  // Fill::missed, every plane
  EXPECT_EQ(film.depth(299, 199), std::numeric_limits<float>::infinity());
  EXPECT_EQ(film.normal(0, 0)[2], 0.0f);
  EXPECT_EQ(film.rgba(150, 100)[3], 0.0f);
  EXPECT_EQ(film.evals(299, 0), 0.0f);
}

}  // namespace
}  // namespace zs
