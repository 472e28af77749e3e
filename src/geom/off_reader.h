// geom/off_reader: our strict reader for Geomview's OFF format (assimp 5.2 silently drops faces
// near '#' lines, docs/architecture.md §11). It fills a TriangleMesh; load_mesh then finishes it.
#pragma once

#include <string>
#include <string_view>

#include "geom/mesh.h"

namespace zs {

/// Parses OFF text. Accepted: the keywords OFF, COFF, NOFF, NCOFF (CNOFF), STOFF and their
/// combinations (a missing keyword means OFF); the counts "V F [E]" on the keyword's line or the
/// next; one vertex "x y z [nx ny nz] [r g b [a]] [s t]" per line; one face "n i0 … i(n−1)
/// [colour]" per line (per-face colours are checked and ignored); '#' comments and blank lines
/// anywhere; CRLF. Polygons are ear-clipped (triangulate_polygon). Every defect throws a
/// zs::Error at `file_name`:line:column. The result has no degenerate-triangle filtering yet.
TriangleMesh parse_off(std::string_view text, const std::string& file_name);

/// Reads the file at `path` and parses it with parse_off.
TriangleMesh read_off(const std::string& path);

}  // namespace zs
