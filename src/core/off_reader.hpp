#pragma once
// A strict reader of ASCII OFF files (Geomview's Object File Format), used by loadMesh in
// place of assimp's: assimp 5.2 reads a truncated OFF file without complaint (zero-filled
// vertices, made-up faces), ignores out-of-range indices, refuses an OFF point set (no
// faces) and reads into float. This reader checks the counts against the data, keeps
// double precision, and names the file and line of what is wrong.
#include <string>
#include <string_view>

#include <cdist/mesh.hpp>

namespace cdist::detail {

/// Parses `text`, the whole of the OFF file `path` (loadMesh reads the file once). Reads
/// `[ST][C][N]OFF` files: the optional keyword line (the counts may follow it on the same
/// line), `V F E`, V vertex lines (x y z, then any normal, colour or texture values,
/// ignored), F face lines (n i1 … in with n ≥ 3, then any colour, ignored), then nothing but
/// blank lines and comments. `#` starts a comment. Polygons are fanned into triangles; F = 0
/// gives a point set. A face of fewer than 3 vertices is an error: it is most often a vertex
/// line read as a face because the counts are too small. Binary OFF and 4-D/n-D variants
/// are refused.
/// @throws Error UnreadableFile, naming `path` and the line.
Mesh readOff(const std::string& path, std::string text);

/// Whether `word` is a keyword readOff accepts: OFF with the optional prefixes ST, C, N in
/// that order (OFF, COFF, NOFF, STOFF, STCNOFF, ...).
bool isOffKeyword(std::string_view word);

}  // namespace cdist::detail
